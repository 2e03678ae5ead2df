"""A design sweep in a few lines of Python: how the soro Diamond's cables are routed (the distance r
of their pull points from the axis, under the base at z = -35 mm), ranked by the distance to
singularity of J = W_ea W_aa^+ (its smallest singular value: mm of the top per mm of cable in the
weakest direction) at the equilibrium where every cable is shortened by 8 mm (gravity alone shortens them by about 5 mm). Variants run two at a time in threads (soro releases the
GIL). scenes/diamond/diamond_env.xml is the robot; `soro sweep` does the same from a sweep file.

    PYTHONPATH=build/python python3 examples/python/sweep.py
"""
import concurrent.futures
import pathlib
import tempfile

import numpy as np

import soro

SCENE = pathlib.Path(__file__).resolve().parents[2] / "scenes" / "diamond" / "diamond_env.xml"
CABLES = {"North": (0, 1), "West": (-1, 0), "South": (0, -1), "East": (1, 0)}  # the direction of each cable from the axis


def evaluate(r, output):
    scene = soro.load(str(SCENE), set={f"Diamond/{name}/{name.lower()}.pullPoint": [r * x, r * y, -35] for name, (x, y) in CABLES.items()})
    sim = soro.Simulation(scene)
    for name in CABLES:
        sim.set_command(f"Diamond/{name}/{name.lower()}", displacement=8.0)
    sim.run(samples=5, output=output)  # 2 mm per sample at most: 8 mm at the 4th sample, settled at the 5th
    space = sim.constraint_space("Diamond/constraints")
    singular = space["singular_values_J"]
    return {"r": r, "min_singular_J": singular.min(), "max_singular_J": singular.max(), "tension_mN": space["lambda"].mean()}


with tempfile.TemporaryDirectory() as scratch, concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
    radii = np.arange(5.0, 31.0, 5.0)
    results = list(pool.map(evaluate, radii, [f"{scratch}/{r:g}" for r in radii]))

print(f"{'pull r (mm)':>12} {'min sigma(J)':>13} {'max sigma(J)':>13} {'tension (mN)':>13}")
for r in sorted(results, key=lambda r: -r["min_singular_J"]):  # farthest from singular first
    print(f"{r['r']:12.0f} {r['min_singular_J']:13.4f} {r['max_singular_J']:13.4f} {r['tension_mN']:13.1f}")
