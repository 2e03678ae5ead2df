"""The CPC experiment (seed paper, Sec. IV.A, Table I) run twice from Python: with the C++
ObserverClosedLoopController (scenes/paper/cpc.xml) and with Eq. 18 written in Python
(examples/python/cpc.xml, cpc_law.py), the two runs in two threads. Prints both Table I rows
(average, final and largest measured error, saturated samples) and their difference.

    PYTHONPATH=build/python python3 examples/python/cpc.py [--duration 9.5] [--output soro-out/cpc-python]
"""
import argparse
import pathlib
import threading

import numpy as np

import soro

HERE = pathlib.Path(__file__).resolve().parent
SCENES = {"C++ law": HERE.parents[1] / "scenes" / "paper" / "cpc.xml", "Python law": HERE / "cpc.xml"}


def table1_row(csv):
    data = np.genfromtxt(csv, delimiter=",", names=True)
    return {"average_error_mm": data["error_norm"].mean(), "final_error_mm": data["error_norm"][-1],
            "max_error_mm": data["error_norm"].max(), "saturated_samples": int(data["saturated"].sum())}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=9.5, help="simulated time (s): 1.5 s settling, then control")
    parser.add_argument("--output", default="soro-out/cpc-python")
    args = parser.parse_args()
    rows, errors = {}, []

    def run(name, scene):
        try:
            output = pathlib.Path(args.output) / ("cpp" if name.startswith("C++") else "python")
            soro.Simulation(soro.load(str(scene))).run(duration=args.duration, output=str(output))
            rows[name] = table1_row(output / "cpc.csv")
        except Exception as e:  # reported after both threads end
            errors.append(f"{name}: {e}")

    threads = [threading.Thread(target=run, args=item) for item in SCENES.items()]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if errors:
        raise SystemExit("\n".join(errors))
    print(f"{'CPC, Table I':14} {'average':>22} {'final':>22} {'largest':>22} {'saturated':>10}")
    for name, row in rows.items():
        print(f"{name:14} {row['average_error_mm']:22.15f} {row['final_error_mm']:22.15f} {row['max_error_mm']:22.15f} "
              f"{row['saturated_samples']:10d}")
    difference = max(abs(rows["C++ law"][k] - rows["Python law"][k]) for k in rows["C++ law"])
    print(f"largest difference between the rows: {difference:.3g} mm")
    return 0 if difference <= 1e-9 else 1


if __name__ == "__main__":
    raise SystemExit(main())
