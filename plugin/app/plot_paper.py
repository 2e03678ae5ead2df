#!/usr/bin/env python3
"""Figures 3-5 of the seed paper from `soro experiment paper` output: the closed-loop (red) and
open-loop (green) error norm against the control time, for each pair of experiments whose CSVs
are in DIR. Usage: plot_paper.py DIR"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FIGURES = [
    ("fig3_positioning.png", "cpc", "opc", "Positioning (Fig. 3)"),
    ("fig4_positioning_disturbance.png", "cpcd", "opcd", "Positioning with the ball (Fig. 4)"),
    ("fig5_tracking.png", "ctc", "otc", "Tracking (Fig. 5)"),
]


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return [float(r["control_time"]) for r in rows], [float(r["error_norm"]) for r in rows]


def main(directory):
    made = 0
    for filename, closed, opened, title in FIGURES:
        paths = [os.path.join(directory, name + ".csv") for name in (closed, opened)]
        if not all(os.path.exists(p) for p in paths):
            continue
        fig, ax = plt.subplots(figsize=(7, 4))
        for path, name, colour in zip(paths, (closed, opened), ("red", "green")):
            t, e = read(path)
            ax.plot(t, e, color=colour, linewidth=1.2, label=name.upper())
        ax.set_xlabel("time since control started (s)")
        ax.set_ylabel("position error (mm)")
        ax.set_title(title)
        ax.grid(True, alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(directory, filename), dpi=120)
        plt.close(fig)
        made += 1
    print(f"plot_paper.py: {made} figure(s) in {directory}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
