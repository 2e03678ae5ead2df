#!/usr/bin/env python3
"""Figures of a design sweep from its results CSV.

Usage: plot_sweep.py RESULTS_CSV OUTPUT_DIR --parameters p1,p2 --metrics m1,m2,...
                     [--volume workspace_volume] [--condition cond_J]

RESULTS_CSV has a header row and the columns variant (integer), the parameter columns, the metric
columns, status ("ok" or "failed"), message and seconds. Rows whose status is not "ok" are left out
(counted in the figure titles and in a printed note); an empty, "nan" or infinite value is a value
that was not computed, and its point is skipped.

Writes to OUTPUT_DIR (created if needed):
  metric_<metric>.png           the metric against each parameter, one scatter subplot per
                                parameter; for a full grid over 2 parameters the points are
                                coloured by the other parameter. Characters other than letters,
                                digits, '_', '-' and '.' in <metric> become '_'.
  pareto_volume_condition.png   the workspace volume (y) against the condition number (x), with the
                                Pareto front: the variants that no other variant dominates (none has
                                a larger-or-equal volume and a smaller-or-equal condition number,
                                one of them strictly) as larger markers joined by a line in order of
                                condition number, each labelled with its variant number. The x axis
                                is logarithmic when the condition numbers span more than 100x.
Prints one line per Pareto variant, in order of condition number:
  pareto: variant N volume V condition C
Exit code 0 on success, 2 (with a message on stderr) for a missing or unreadable file, a missing
column, a value that is not a number, or no "ok" row.
"""
import argparse
import csv
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PROGRAM = "plot_sweep.py"


class SweepError(Exception):
    """An input problem reported with exit code 2."""


def parse_number(text, path, line, column):
    """The float in a cell, or None for a value that was not computed (empty, nan, inf)."""
    text = text.strip()
    if text == "":
        return None
    try:
        value = float(text)
    except ValueError:
        raise SweepError(f"{path}:{line}: column '{column}': '{text}' is not a number") from None
    return value if math.isfinite(value) else None


def read_sweep(path, parameters, metrics):
    """The ok rows as dicts {variant, column: float or None}, the variants of the rows left out, and
    the parameter values of every row (the design, failed rows included)."""
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            columns = reader.fieldnames or []
            needed = ["variant"] + parameters + metrics + ["status"]
            for column in dict.fromkeys(needed):
                if column not in columns:
                    present = ", ".join(columns) if columns else "none: the file is empty"
                    raise SweepError(f"{path}: no column '{column}' (columns: {present})")
            rows, left_out, design = [], [], []
            for record in reader:
                line = reader.line_num
                try:
                    variant = int(record["variant"])
                except (TypeError, ValueError):
                    raise SweepError(f"{path}:{line}: column 'variant': '{record['variant']}' is not an integer") \
                        from None
                design.append(tuple(parse_number(record[p] or "", path, line, p) for p in parameters))
                if (record["status"] or "").strip() != "ok":
                    left_out.append(variant)
                    continue
                row = {"variant": variant}
                for column in dict.fromkeys(parameters + metrics):
                    row[column] = parse_number(record[column] or "", path, line, column)
                rows.append(row)
    except OSError as e:
        raise SweepError(f"{path}: cannot read the file: {e.strerror}") from None
    return rows, left_out, design


def is_full_grid(design):
    """True if the design is over 2 parameters and has every combination of their values."""
    if not design or len(design[0]) != 2:
        return False
    pairs = set(design)
    if any(None in pair for pair in pairs):
        return False
    first = {a for a, _ in pairs}
    second = {b for _, b in pairs}
    return len(first) > 1 and len(second) > 1 and len(pairs) == len(first) * len(second)


def pareto_front(points):
    """The (condition, volume, variant) points no other point dominates, by increasing condition.

    Sorted by condition, then by decreasing volume, a point is on the front if its volume is the
    largest at its condition number and larger than every volume at a smaller condition number.
    """
    ordered = sorted(points, key=lambda p: (p[0], -p[1]))
    front, best_before = [], -math.inf
    i = 0
    while i < len(ordered):
        j = i
        while j < len(ordered) and ordered[j][0] == ordered[i][0]:
            j += 1
        top = ordered[i][1]  # the largest volume at this condition number
        if top > best_before:
            front.extend(p for p in ordered[i:j] if p[1] == top)
        best_before = max(best_before, top)
        i = j
    return front


def file_name(metric):
    return "metric_" + re.sub(r"[^A-Za-z0-9_.-]", "_", metric) + ".png"


def counts_title(ok, left_out):
    text = f"{ok} ok variant(s)"
    if left_out:
        text += f", {len(left_out)} failed left out"
    return text


def plot_metric(rows, left_out, metric, parameters, grid, path):
    """One scatter subplot per parameter; a full 2-parameter grid is coloured by the other parameter."""
    fig, axes = plt.subplots(1, len(parameters), figsize=(4.5 * len(parameters) + (1 if grid else 0), 4),
                             squeeze=False)
    plotted = 0
    for k, parameter in enumerate(parameters):
        ax = axes[0][k]
        shown = [r for r in rows if r[parameter] is not None and r[metric] is not None]
        x = [r[parameter] for r in shown]
        y = [r[metric] for r in shown]
        if grid:
            other = parameters[1 - k]
            points = ax.scatter(x, y, c=[r[other] for r in shown], cmap="viridis", s=30)
            fig.colorbar(points, ax=ax).set_label(other)
        else:
            ax.scatter(x, y, s=30)
        if not shown:
            ax.text(0.5, 0.5, "no computed value", ha="center", va="center", transform=ax.transAxes)
        ax.set_xlabel(parameter)
        ax.set_ylabel(metric)
        ax.grid(True, alpha=0.3)
        plotted = max(plotted, len(shown))
    fig.suptitle(f"{metric}\n({counts_title(len(rows), left_out)}; {plotted} with a value)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return plotted


def plot_pareto(points, front, ok, left_out, volume, condition, path):
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.scatter([p[0] for p in points], [p[1] for p in points], s=20, color="tab:blue", label="variants")
    if front:
        ax.plot([p[0] for p in front], [p[1] for p in front], "-o", color="tab:red", markersize=9,
                label="Pareto front")
        for c, v, variant in front:
            ax.annotate(str(variant), (c, v), textcoords="offset points", xytext=(6, 6), color="tab:red")
        ax.legend()
    else:
        ax.text(0.5, 0.5, "no variant with both values", ha="center", va="center", transform=ax.transAxes)
    conditions = [p[0] for p in points]
    if conditions and min(conditions) > 0 and max(conditions) > 100 * min(conditions):
        ax.set_xscale("log")
    ax.set_xlabel(condition)
    ax.set_ylabel(volume)
    ax.set_title(f"{volume} against {condition}\n({counts_title(ok, left_out)}; {len(points)} with both values)")
    ax.margins(0.1)  # room for the variant labels
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def names(text):
    return [name.strip() for name in text.split(",") if name.strip()]


def main(argv):
    parser = argparse.ArgumentParser(prog=PROGRAM, description="Figures of a design sweep from its results CSV.")
    parser.add_argument("results", metavar="RESULTS_CSV")
    parser.add_argument("output", metavar="OUTPUT_DIR")
    parser.add_argument("--parameters", required=True, help="comma-separated parameter columns")
    parser.add_argument("--metrics", required=True, help="comma-separated metric columns")
    parser.add_argument("--volume", default="workspace_volume", help="workspace volume column (Pareto y)")
    parser.add_argument("--condition", default="cond_J", help="condition number column (Pareto x)")
    args = parser.parse_args(argv)  # exits with code 2 on a usage error
    parameters, metrics = names(args.parameters), names(args.metrics)
    if not parameters or not metrics:
        parser.error("--parameters and --metrics need at least one column each")

    # The ok rows; the failed ones are counted
    if not os.path.exists(args.results):
        raise SweepError(f"{args.results}: no such file")
    rows, left_out, design = read_sweep(args.results, parameters, metrics + [args.volume, args.condition])
    if left_out:
        print(f"{PROGRAM}: left out {len(left_out)} row(s) whose status is not ok: variant(s) "
              + " ".join(str(v) for v in left_out))
    if not rows:
        raise SweepError(f"{args.results}: no row with status ok ({len(left_out)} row(s) left out)")
    try:
        os.makedirs(args.output, exist_ok=True)
    except OSError as e:
        raise SweepError(f"{args.output}: cannot create the directory: {e.strerror}") from None

    # One figure per metric
    grid = is_full_grid(design)
    for metric in metrics:
        if plot_metric(rows, left_out, metric, parameters, grid, os.path.join(args.output, file_name(metric))) == 0:
            print(f"{PROGRAM}: metric '{metric}' has no computed value in the ok rows")

    # The volume against the condition number, with the Pareto front
    points = [(r[args.condition], r[args.volume], r["variant"]) for r in rows
              if r[args.condition] is not None and r[args.volume] is not None]
    if len(points) < len(rows):
        print(f"{PROGRAM}: {len(rows) - len(points)} ok row(s) without both {args.volume} and {args.condition} "
              "left out of the Pareto front")
    front = pareto_front(points)
    plot_pareto(points, front, len(rows), left_out, args.volume, args.condition,
                os.path.join(args.output, "pareto_volume_condition.png"))
    for c, v, variant in front:
        print(f"pareto: variant {variant} volume {v:.6g} condition {c:.6g}")
    print(f"{PROGRAM}: {len(metrics) + 1} figure(s) in {args.output}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except SweepError as e:
        print(f"{PROGRAM}: error: {e}", file=sys.stderr)
        sys.exit(2)
