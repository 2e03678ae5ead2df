#!/usr/bin/env python3
"""plot_sweep.py on small synthetic sweeps: the figures are non-empty PNG files, the printed Pareto
front equals the one known by hand and the one found here by brute force (every pair compared), and
the input errors exit with code 2 and a message that names the problem.

Usage: test_plot_sweep.py PATH/TO/plot_sweep.py"""
import csv
import os
import random
import subprocess
import sys
import tempfile
import unittest

SCRIPT = None  # set from the command line
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
HEADER = ["variant", "wall", "angle", "workspace_volume", "cond_J", "max_stress", "status", "message", "seconds"]

# A 3 x 2 grid over wall (mm) and angle (deg). Variant 5 failed; variant 2 has no max_stress (nan).
# (cond_J, workspace_volume): 0 (5, 100), 1 (8, 150), 2 (4, 120), 3 (3, 90), 4 (9, 150).
# By hand: 3 has the smallest condition number; 2 has more volume than 3; 0 is dominated by 2
# (smaller condition number, more volume); 1 has more volume than 2; 4 is dominated by 1 (the same
# volume, a smaller condition number). Front: 3, 2, 1 in order of condition number.
GRID = [
    [0, 1, 10, 100, 5, 1.0, "ok", "", 1.5],
    [1, 1, 20, 150, 8, 1.2, "ok", "", 1.6],
    [2, 2, 10, 120, 4, "nan", "ok", "", 1.4],
    [3, 2, 20, 90, 3, 0.8, "ok", "", 1.7],
    [4, 3, 10, 150, 9, 1.1, "ok", "", 1.5],
    [5, 3, 20, "", "", "", "failed", "solver diverged at t = 0.2 s", 0.3],
]
GRID_FRONT = [3, 2, 1]


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(header)
        writer.writerows(rows)


def brute_force_front(rows, volume_index, condition_index, status_index=HEADER.index("status")):
    """Variants of the ok rows with both values that no other such row dominates."""
    points = []
    for row in rows:
        try:
            v, c = float(row[volume_index]), float(row[condition_index])
        except ValueError:
            continue
        if row[status_index] == "ok" and v == v and c == c:
            points.append((row[0], v, c))
    front = []
    for variant, v, c in points:
        dominated = any(v2 >= v and c2 <= c and (v2 > v or c2 < c) for _, v2, c2 in points)
        if not dominated:
            front.append(variant)
    return sorted(front)


def run(*args):
    env = dict(os.environ, MPLCONFIGDIR=tempfile.gettempdir())
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True, env=env, timeout=120)


def printed_front(stdout):
    """The variants of the 'pareto: variant N volume V condition C' lines, in printed order."""
    front = []
    for line in stdout.splitlines():
        if line.startswith("pareto: "):
            words = line.split()
            assert words[1] == "variant" and words[3] == "volume" and words[5] == "condition", line
            front.append((int(words[2]), float(words[4]), float(words[6])))
    return front


class PlotSweepTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        self.results = os.path.join(self.dir, "results.csv")

    def tearDown(self):
        self.tmp.cleanup()

    def assert_png(self, path):
        self.assertTrue(os.path.isfile(path), path)
        with open(path, "rb") as f:
            data = f.read()
        self.assertGreater(len(data), len(PNG_SIGNATURE), path)
        self.assertEqual(data[: len(PNG_SIGNATURE)], PNG_SIGNATURE, path)

    def test_grid_sweep_figures_and_pareto_front(self):
        write_csv(self.results, HEADER, GRID)
        out = os.path.join(self.dir, "figures")
        result = run(self.results, out, "--parameters", "wall,angle",
                     "--metrics", "workspace_volume,cond_J,max_stress")
        self.assertEqual(result.returncode, 0, result.stderr)
        for name in ("metric_workspace_volume.png", "metric_cond_J.png", "metric_max_stress.png",
                     "pareto_volume_condition.png"):
            self.assert_png(os.path.join(out, name))
        self.assertIn("left out 1 row(s) whose status is not ok: variant(s) 5", result.stdout)

        # The printed front: the hand-made one, the brute-force one, the values of the CSV
        front = printed_front(result.stdout)
        self.assertEqual([variant for variant, _, _ in front], GRID_FRONT)
        self.assertEqual(sorted(GRID_FRONT), brute_force_front(GRID, 3, 4))
        for variant, volume, condition in front:
            self.assertEqual((volume, condition), (GRID[variant][3], GRID[variant][4]))

    def test_missing_values_are_skipped_in_the_pareto_front(self):
        # One parameter, not a grid. Variant 2 would dominate every other one but has no volume
        # (nan); variant 4 has no condition number (empty). Front by hand: 0 (2, 10), 3 (5, 30).
        header = ["variant", "length", "workspace_volume", "cond_J", "status", "message", "seconds"]
        rows = [
            [0, 40, 10, 2, "ok", "", 1],
            [1, 50, 20, 6, "ok", "", 1],
            [2, 60, "nan", 1, "ok", "", 1],
            [3, 70, 30, 5, "ok", "", 1],
            [4, 80, 99, "", "ok", "", 1],
        ]
        write_csv(self.results, header, rows)
        result = run(self.results, self.dir, "--parameters", "length", "--metrics", "workspace_volume,cond_J")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual([variant for variant, _, _ in printed_front(result.stdout)], [0, 3])
        self.assertIn("2 ok row(s) without both workspace_volume and cond_J", result.stdout)
        self.assert_png(os.path.join(self.dir, "metric_workspace_volume.png"))
        self.assert_png(os.path.join(self.dir, "pareto_volume_condition.png"))

    def test_random_sweep_with_ties_matches_brute_force(self):
        # 200 variants with small integer values: many equal volumes, condition numbers and pairs
        rng = random.Random(3)
        rows = [[i, rng.uniform(0, 1), rng.randint(1, 12), rng.randint(1, 12), "ok", "", 1] for i in range(200)]
        header = ["variant", "length", "workspace_volume", "cond_J", "status", "message", "seconds"]
        write_csv(self.results, header, rows)
        result = run(self.results, self.dir, "--parameters", "length", "--metrics", "workspace_volume")
        self.assertEqual(result.returncode, 0, result.stderr)
        front = printed_front(result.stdout)
        self.assertEqual(sorted(variant for variant, _, _ in front), brute_force_front(rows, 2, 3, status_index=4))
        conditions = [condition for _, _, condition in front]
        self.assertEqual(conditions, sorted(conditions))

    def test_missing_file_exits_2(self):
        missing = os.path.join(self.dir, "nothing.csv")
        result = run(missing, self.dir, "--parameters", "wall", "--metrics", "cond_J")
        self.assertEqual(result.returncode, 2)
        self.assertIn(f"{missing}: no such file", result.stderr)

    def test_missing_column_is_named_with_the_columns_present(self):
        write_csv(self.results, HEADER, GRID)
        result = run(self.results, self.dir, "--parameters", "wall,height", "--metrics", "cond_J")
        self.assertEqual(result.returncode, 2)
        self.assertIn("no column 'height' (columns: " + ", ".join(HEADER) + ")", result.stderr)
        result = run(self.results, self.dir, "--parameters", "wall", "--metrics", "cond_J", "--volume", "reach")
        self.assertEqual(result.returncode, 2)
        self.assertIn("no column 'reach'", result.stderr)

    def test_no_ok_row_exits_2(self):
        write_csv(self.results, HEADER, [row for row in GRID if row[6] == "failed"])
        result = run(self.results, self.dir, "--parameters", "wall,angle", "--metrics", "cond_J")
        self.assertEqual(result.returncode, 2)
        self.assertIn("no row with status ok (1 row(s) left out)", result.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.dir, "pareto_volume_condition.png")))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    SCRIPT = sys.argv.pop(1)
    unittest.main(verbosity=2)
