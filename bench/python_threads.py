"""Two soro runs in two Python threads against the same two runs one after the other (issue 17):
soro releases the GIL while it loads and runs a scene, so the threads run in parallel.

    PYTHONPATH=build/python OPENBLAS_NUM_THREADS=1 OMP_THREAD_LIMIT=1 /usr/bin/python3 bench/python_threads.py [--samples N] [--repeat R]

Prints the wall time of both ways and the speed-up (on an otherwise idle machine with two or more
cores; docs/python.md). Scenes: scenes/diamond/diamond_effector.xml twice, each into its own output
directory.
"""
import argparse
import pathlib
import tempfile
import threading
import time

import soro

ROOT = pathlib.Path(__file__).resolve().parent.parent
SCENE = ROOT / "scenes" / "diamond" / "diamond_effector.xml"


def run_one(samples, output):
    sim = soro.Simulation(soro.load(str(SCENE)))
    sim.run(samples=samples, output=output)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=200)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        outputs = [str(pathlib.Path(scratch) / name) for name in ("a", "b")]
        run_one(5, outputs[0])  # warm-up: the library, the mesh file in the page cache
        for r in range(args.repeat):
            start = time.perf_counter()
            for out in outputs:
                run_one(args.samples, out)
            sequential = time.perf_counter() - start
            threads = [threading.Thread(target=run_one, args=(args.samples, out)) for out in outputs]
            start = time.perf_counter()
            for t in threads:
                t.start()
            for t in threads:
                t.join()
            parallel = time.perf_counter() - start
            print(f"run {r + 1}: two runs of {args.samples} samples one after the other {sequential:.3f} s, "
                  f"in two threads {parallel:.3f} s: speed-up {sequential / parallel:.2f}x")


if __name__ == "__main__":
    main()
