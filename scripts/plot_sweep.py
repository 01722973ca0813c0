#!/usr/bin/python3
"""Plots of a sweep from its sweep.json (written by quadsim sweep).

Usage: /usr/bin/python3 scripts/plot_sweep.py SWEEP_DIR [--title TITLE]

Writes into SWEEP_DIR, each as .png and .svg:
  one axis:  sweep_<metric>       each numeric metric against the axis: mean over
                                  seeds with the min-max spread, every point as a dot
             sweep_success        success rate against the axis
  two axes (or more: the first two; the rest and the seeds are pooled):
             sweep_success_map    heat map of the success rate
             sweep_<metric>_map   heat map of the plot metric's mean (sweep file's
                                  plots.metric, else the first metric)
             sweep_<metric>       the plot metric against the first axis, a line per
                                  value of the second
Points that are not done are left out. Metric plots draw only the points that
ran to the end (status ok): a run that fell has no figure for the part it did
not run. The success plots count every done point.
Exits 3 when matplotlib is missing (Debian: python3-matplotlib).
"""
import argparse
import json
import math
import pathlib
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError:
    sys.exit(3)


def label(v):
    if isinstance(v, float):
        return f"{v:g}"
    if isinstance(v, list):
        return "[" + ", ".join(label(x) for x in v) + "]"
    if isinstance(v, dict):  # a whole section (e.g. terrain): its type first, then key=value
        head = [label(v["type"])] if "type" in v else []
        return " ".join(head + [f"{k}={label(x)}" for k, x in v.items() if k != "type"])
    if isinstance(v, str) and "/" in v:
        return pathlib.Path(v).stem  # a gait file: its name
    return str(v)


def numeric(values):
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)


def ordered(values):
    """The distinct values of an axis in sweep order (numbers sorted)."""
    seen = []
    for v in values:
        if v not in seen:
            seen.append(v)
    return sorted(seen) if numeric(seen) else seen


def number(v):
    if isinstance(v, bool):
        return float(v)
    if isinstance(v, (int, float)):
        return float(v)
    return math.nan


def category_ticks(ax, xp, xs):
    """Category names under an axis, slanted when they would not fit side by side."""
    names = [label(x) for x in xs]
    slant = sum(len(n) for n in names) > 60
    ax.set_xticks(xp, names, rotation=30 if slant else 0, ha="right" if slant else "center")


def save(fig, out_dir, stem):
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(out_dir / f"{stem}.{ext}", dpi=120, bbox_inches="tight")
    plt.close(fig)


def safe(name):
    return "".join(c if c.isalnum() or c in "_-" else "_" for c in name)


def one_axis(sweep, done, out_dir, title):
    points = [p for p in done if p["status"] == "ok"]
    axis = sweep["axes"][0]
    xs = ordered([p["values"][axis] for p in points])
    pos = {label(x): i for i, x in enumerate(xs)}
    xnum = numeric(xs)
    xval = (lambda v: float(v)) if xnum else (lambda v: pos[label(v)])
    for metric in sweep["metrics"]:
        if all(isinstance(p["metrics"].get(metric), bool) for p in done):
            continue  # a flag (fell): the success plot shows it; over runs that ended it is constant
        ys = [number(p["metrics"].get(metric)) for p in points]
        if all(math.isnan(y) for y in ys):
            continue
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
        ax.plot([xval(p["values"][axis]) for p in points], ys, ".", color="0.6", label="points (every seed)")
        mean, lo, hi = [], [], []
        for x in xs:
            group = [y for p, y in zip(points, ys) if label(p["values"][axis]) == label(x) and not math.isnan(y)]
            mean.append(np.mean(group) if group else math.nan)
            lo.append(np.min(group) if group else math.nan)
            hi.append(np.max(group) if group else math.nan)
        xp = [float(x) for x in xs] if xnum else list(range(len(xs)))
        ax.plot(xp, mean, "o-", color="C0", label="mean over seeds")
        ax.fill_between(xp, lo, hi, color="C0", alpha=0.2, label="min-max over seeds")
        if not xnum:
            category_ticks(ax, xp, xs)
        ax.set_xlabel(axis)
        ax.set_ylabel(metric)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
        ax.set_title(f"{metric} vs {axis}\n{title}", fontsize=9)
        save(fig, out_dir, f"sweep_{safe(metric)}")
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    xs = ordered([p["values"][axis] for p in done])
    xnum = numeric(xs)
    rate = []
    for x in xs:
        group = [p["success"] for p in done if label(p["values"][axis]) == label(x)]
        rate.append(100.0 * sum(group) / len(group) if group else math.nan)
    xp = [float(x) for x in xs] if xnum else list(range(len(xs)))
    if xnum:
        ax.plot(xp, rate, "o-", color="C2")
    else:
        ax.bar(xp, rate, color="C2")
        category_ticks(ax, xp, xs)
    ax.set_ylim(-5, 105)
    ax.set_xlabel(axis)
    ax.set_ylabel("success rate [%]")
    ax.grid(True, alpha=0.3)
    crit = sweep.get("success_criterion") or "the run exited 0"
    ax.set_title(f"success: {crit}\n{title}", fontsize=9)
    save(fig, out_dir, "sweep_success")


def heat_map(grid, xs, ys, xlabel, ylabel, cbar, ctitle, out_dir, stem, fmt, cmap, vmin=None, vmax=None):
    fig, ax = plt.subplots(figsize=(max(5.0, 0.7 * len(xs) + 2.5), max(3.5, 0.45 * len(ys) + 2.0)))
    im = ax.imshow(grid, origin="lower", aspect="auto", cmap=cmap, vmin=vmin, vmax=vmax)
    ax.set_xticks(range(len(xs)), [label(x) for x in xs], rotation=45 if len(xs) > 8 else 0)
    ax.set_yticks(range(len(ys)), [label(y) for y in ys])
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    for i in range(len(ys)):
        for j in range(len(xs)):
            if not math.isnan(grid[i][j]):
                ax.text(j, i, fmt(grid[i][j]), ha="center", va="center", fontsize=7,
                        color="white" if im.norm(grid[i][j]) < 0.4 else "black")
    fig.colorbar(im, ax=ax, label=cbar)
    ax.set_title(ctitle, fontsize=9)
    save(fig, out_dir, stem)


def two_axes(sweep, points, out_dir, title):
    ax0, ax1 = sweep["axes"][0], sweep["axes"][1]
    xs = ordered([p["values"][ax0] for p in points])
    ys = ordered([p["values"][ax1] for p in points])
    pooled = sweep["axes"][2:]
    note = "pooled over seeds" + (" and " + ", ".join(pooled) if pooled else "")

    def cell(x, y):
        return [p for p in points if label(p["values"][ax0]) == label(x) and label(p["values"][ax1]) == label(y)]

    rate = [[(100.0 * sum(p["success"] for p in cell(x, y)) / len(cell(x, y))) if cell(x, y) else math.nan for x in xs]
            for y in ys]
    crit = sweep.get("success_criterion") or "the run exited 0"
    heat_map(rate, xs, ys, ax0, ax1, "success rate [%]", f"success rate ({note})\nsuccess: {crit}\n{title}", out_dir,
             "sweep_success_map", lambda v: f"{v:.0f}", "RdYlGn", 0, 100)
    metric = sweep.get("plot_metric") or (sweep["metrics"][0] if sweep["metrics"] else "")
    if not metric:
        return
    def mean(group):
        vals = [number(p["metrics"].get(metric)) for p in group]
        vals = [v for v in vals if not math.isnan(v)]
        return float(np.mean(vals)) if vals else math.nan
    grid = [[mean([p for p in cell(x, y) if p["status"] == "ok"]) for x in xs] for y in ys]
    if all(math.isnan(v) for row in grid for v in row):
        return
    heat_map(grid, xs, ys, ax0, ax1, metric, f"mean {metric} ({note}; runs that fell left out)\n{title}", out_dir,
             f"sweep_{safe(metric)}_map",
             lambda v: f"{v:.3g}", "viridis")
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    xnum = numeric(xs)
    xp = [float(x) for x in xs] if xnum else list(range(len(xs)))
    for k, y in enumerate(ys):
        ax.plot(xp, [grid[k][j] for j in range(len(xs))], "o-", label=f"{ax1} = {label(y)}")
    if not xnum:
        category_ticks(ax, xp, xs)
    ax.set_xlabel(ax0)
    ax.set_ylabel(f"{metric} (mean, {note})")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    ax.set_title(f"{metric} vs {ax0}\n{title}", fontsize=9)
    save(fig, out_dir, f"sweep_{safe(metric)}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("sweep_dir", type=pathlib.Path)
    parser.add_argument("--title", default="")
    args = parser.parse_args()
    sweep = json.loads((args.sweep_dir / "sweep.json").read_text())
    points = [p for p in sweep["points"] if p["status"] not in ("missing", "interrupted", "damaged")]
    if not points or not sweep["axes"]:
        return
    if len(sweep["axes"]) == 1:
        one_axis(sweep, points, args.sweep_dir, args.title)
    else:
        two_axes(sweep, points, args.sweep_dir, args.title)


if __name__ == "__main__":
    main()
