#!/usr/bin/env python3
"""A picture of app/'s rooms and the includes between them.

Usage: /usr/bin/python3 scripts/plot_rooms.py [SOURCE_DIR] --out FILE.png [--title TEXT]

A room is a folder of app/ (app/sweep, app/plant ...) or, for a file at the top
of app/, that file's module (app/main). An arrow A -> B says some file of A
includes a header of B, labelled with how many includes do. Rooms stand on
floors: a room stands above every room it includes (the longest chain of
includes below it), so an arrow runs down; an arrow between rooms of one
circle (rooms that include each other) is drawn red. The boxes' widths follow
the rooms' lines of code. The graph is scripts/include_graph.py's.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyArrowPatch, Rectangle  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import include_graph  # noqa: E402

BOX_HEIGHT = 0.5
FLOOR_GAP = 1.5
ROW_WIDTH = 24.0  # drawing units for the widest floor


def room_of(path):
    """app/<room>/... -> app/<room>; app/<file> -> app/<stem>; None outside app/."""
    parts = path.split("/")
    if parts[0] != "app" or len(parts) < 2:
        return None
    return "app/" + (parts[1] if len(parts) > 2 else os.path.splitext(parts[1])[0])


def rooms_graph(source_dir):
    files = include_graph.read_graph(source_dir)
    lines, edges = {}, {}
    for f, info in files.items():
        a = room_of(f)
        if a is None:
            continue
        lines[a] = lines.get(a, 0) + info["lines"]
        for inc in info["includes"]:
            b = room_of(inc)
            if b is not None and b != a:
                edges[(a, b)] = edges.get((a, b), 0) + 1
    return lines, edges


def floors(rooms, edges):
    """Longest chain of includes below each room; the rooms of one circle share a floor."""
    out = {}
    for a, b in edges:
        out.setdefault(a, set()).add(b)
    circles = include_graph.cycles(out)
    circle_of = {r: i for i, c in enumerate(circles) for r in c}
    group = {r: ("circle", circle_of[r]) if r in circle_of else r for r in rooms}
    below = {}
    for a, b in edges:
        if group[a] != group[b]:
            below.setdefault(group[a], set()).add(group[b])
    floor = {}

    def depth(g):
        if g not in floor:
            floor[g] = max((depth(h) + 1 for h in below.get(g, ())), default=0)
        return floor[g]

    return {r: depth(group[r]) for r in rooms}, circle_of


def draw(source_dir, out_file, title):
    lines, edges = rooms_graph(source_dir)
    rooms = sorted(lines)
    floor, circle_of = floors(rooms, edges)
    by_floor = {}
    for r in rooms:
        by_floor.setdefault(floor[r], []).append(r)
    pos = {}
    for f, rs in by_floor.items():
        rs.sort(key=lambda r: -lines[r])
        widths = [1.0 + 5.0 * lines[r] / max(lines.values()) for r in rs]
        gap = 0.25
        scale = min(1.0, ROW_WIDTH / (sum(widths) + gap * (len(rs) - 1)))
        widths = [w * scale for w in widths]
        x = (ROW_WIDTH - (sum(widths) + gap * scale * (len(rs) - 1))) / 2
        for r, w in zip(rs, widths):
            pos[r] = (x, f * FLOOR_GAP, w)
            x += w + gap * scale
    n_floors = max(by_floor) + 1
    fig, ax = plt.subplots(figsize=(16, 1.2 + 1.1 * n_floors))
    back = 0
    for (a, b), n in sorted(edges.items()):
        xa, ya, wa = pos[a]
        xb, yb, wb = pos[b]
        same_circle = circle_of.get(a) is not None and circle_of.get(a) == circle_of.get(b)
        back += same_circle
        colour = "#c0392b" if same_circle else "#5d6d7e"
        start = (xa + wa / 2, ya)
        end = (xb + wb / 2, yb + BOX_HEIGHT)
        if same_circle:
            start, end = (xa + wa / 2, ya + BOX_HEIGHT / 2), (xb + wb / 2, yb + BOX_HEIGHT / 2)
        ax.add_patch(FancyArrowPatch(start, end, arrowstyle="-|>", mutation_scale=8, lw=0.4 + 0.25 * min(n, 8),
                                     color=colour, alpha=0.55, connectionstyle="arc3,rad=0.05"))
    for r, (x, y, w) in pos.items():
        in_circle = circle_of.get(r) is not None
        ax.add_patch(Rectangle((x, y), w, BOX_HEIGHT, facecolor="#fdebd0" if in_circle else "#d6eaf8",
                               edgecolor="#c0392b" if in_circle else "#1b4f72", lw=0.8))
        label = f"{r[len('app/'):]}  {lines[r] / 1000:.1f}k" if lines[r] >= 1000 else f"{r[len('app/'):]}  {lines[r]}"
        size = max(4.0, min(9.0, 55.0 * w / max(len(label), 1)))
        ax.text(x + w / 2, y + BOX_HEIGHT / 2, label, ha="center", va="center", fontsize=size,
                rotation=0 if 55.0 * w / max(len(label), 1) >= 4.0 else 90)
    ax.set_xlim(-0.3, ROW_WIDTH + 0.3)
    ax.set_ylim(-0.4, (n_floors - 1) * FLOOR_GAP + BOX_HEIGHT + 0.4)
    ax.axis("off")
    n_circles = len({c for c in circle_of.values()})
    ax.set_title(f"{title}: {len(rooms)} rooms of app/ on {n_floors} floors, {len(edges)} arrows "
                 f"({sum(edges.values())} includes), {n_circles} circle(s) of rooms that include each other, "
                 f"{back} arrow(s) inside them", fontsize=10)
    fig.text(0.01, 0.005, "scripts/plot_rooms.py: a room stands above what it includes; width and label: lines of code; "
             "arrow width ~ includes; red: rooms that include each other", fontsize=7, color="#555555")
    fig.tight_layout()
    fig.savefig(out_file, dpi=80)
    print(f"{out_file}: {len(rooms)} rooms, {n_floors} floors, {len(edges)} arrows, {n_circles} circles")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("source_dir", nargs="?", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    parser.add_argument("--out", required=True, help="the PNG to write")
    parser.add_argument("--title", default="app/", help="the picture's title")
    args = parser.parse_args()
    draw(args.source_dir, args.out, args.title)


if __name__ == "__main__":
    main()
