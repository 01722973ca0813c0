#!/usr/bin/python3
"""The run plots are fit for a paper (issue 15 item 5).

Usage: /usr/bin/python3 tests/plots/test_plots.py QUADSIM_EXE SOURCE_DIR

Runs a short trot (plots by the run itself), a short push run and a short
swing_leg run (plots re-drawn in-process so the finished figures can be
inspected before they close), and checks:
  - every PNG has its SVG, and the SVG's title carries the right thesis figure
    (Fig. 3.2/3.4 without a push, 3.3/3.5 with one);
  - every visible axis label has a unit in brackets (categorical axes, whose
    ticks are names such as FR/FL, excepted);
  - no legend meets plotted data (figure_tools.legend_overlaps_data), every
    legend and the title lie inside the figure;
  - every time axis has an event line at each event of config.resolved.yaml.
Exit 0 pass, 1 fail.
"""
import pathlib
import re
import subprocess
import sys
import tempfile

EXE = pathlib.Path(sys.argv[1])
SRC = pathlib.Path(sys.argv[2])
sys.path.insert(0, str(SRC / "scripts"))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot  # noqa: E402
import figure_tools as ft  # noqa: E402
import plot_locomotion  # noqa: E402
import plot_swing_leg  # noqa: E402

DURATION_S = "3"                # long enough for a stand, a trot start and a push
PUSH_T_S = 2.0                  # inside DURATION_S, after the trot has started at 1 s
SWING_DURATION_S = "1.2"        # one circle and a bit
EVENT_TIME_TOL_S = 1e-9         # event lines are drawn at the config's times exactly
UNIT = re.compile(r"\[[^\]]+\]")

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def start(config, out, *extra):
    cmd = [str(EXE), "run", str(SRC / "configs" / config), "--duration", extra[0], "--out", str(out), "--quiet",
           *extra[1:]]
    return cmd, subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def wait(started):
    cmd, proc = started
    _, err = proc.communicate()
    if proc.returncode != 0:
        raise SystemExit(f"FAIL: {' '.join(cmd)} exited {proc.returncode}: {err}")


def run(config, out, *extra):
    wait(start(config, out, *extra))


def categorical(axis):
    """An axis whose ticks are fixed names (FR, FL, ...): no unit to give.

    set_yticklabels gives a FixedFormatter (older matplotlib) or a FuncFormatter (3.6);
    the plots set no other function formatter."""
    return isinstance(axis.get_major_formatter(), (matplotlib.ticker.FixedFormatter, matplotlib.ticker.FuncFormatter))


def inspect(events, seen):
    """An on_save hook: checks one finished figure."""
    def hook(fig, stem):
        seen.append(stem)
        renderer = fig.canvas.get_renderer()
        check(ft.title_inside(fig, renderer), f"{stem}: title outside the figure")
        fb = fig.bbox
        time_axes = 0
        for k, ax in enumerate(fig.axes):
            where = f"{stem} axes {k}"
            check(categorical(ax.yaxis) or UNIT.search(ax.get_ylabel()),
                  f"{where}: y label '{ax.get_ylabel()}' has no unit in brackets")
            x_shown = any(l.get_visible() and l.get_text() for l in ax.get_xticklabels())
            if x_shown:
                check(UNIT.search(ax.get_xlabel()), f"{where}: x label '{ax.get_xlabel()}' has no unit in brackets")
            check(not ft.legend_overlaps_data(ax, renderer), f"{where}: legend over data")
            leg = ax.get_legend()
            if leg is not None:
                bb = leg.get_window_extent(renderer)
                check(bb.x0 >= fb.x0 and bb.x1 <= fb.x1 and bb.y0 >= fb.y0 and bb.y1 <= fb.y1,
                      f"{where}: legend outside the figure")
            # A time axis: it shares x with the axes labelled time [s] (or is it).
            is_time = any("time [s]" in a.get_xlabel() for a in ax.get_shared_x_axes().get_siblings(ax))
            if not is_time:
                continue
            time_axes += 1
            lo, hi = ax.get_xlim()
            xs = [l.get_xdata()[0] for l in ax.get_lines() if (l.get_gid() or "").startswith(ft.EVENT_GID)]
            for t, kind, label, _ in events:
                if lo <= t <= hi:
                    check(any(abs(x - t) < EVENT_TIME_TOL_S for x in xs), f"{where}: no event line for {label} "
                          f"at {t:g} s")
        check(time_axes > 0 or stem.startswith("fig3_28"), f"{stem}: no time axis")
    return hook


def check_pairs(out, expected):
    pngs = sorted(p.stem for p in out.glob("*.png") if p.stem != "leg_foot_path")
    check(pngs, f"{out}: no plots")
    for stem in pngs:
        check((out / f"{stem}.svg").exists(), f"{out}: {stem}.png has no {stem}.svg")
    for stem in expected:
        check(stem in pngs, f"{out}: {stem}.png missing")


def svg_title(path):
    m = re.search(r"<dc:title>([^<]*)</dc:title>", path.read_text())
    return m.group(1) if m else ""


LOCOMOTION = ["com_height", "com_vertical_velocity", "joint_angles_FR", "motor_torques_FR", "gait_diagram",
              "velocity", "mpc_forces"]

# The helper itself can fail: a legend put in the middle of a line meets it, one outside does not.
_fig, _ax = matplotlib.pyplot.subplots()
_ax.plot([0, 1], [0, 1], label="diagonal")
_ax.legend(loc="center")
_fig.canvas.draw()
check(ft.legend_overlaps_data(_ax), "a legend over the diagonal is not seen as over data")
_ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))
_fig.canvas.draw()
check(not ft.legend_overlaps_data(_ax), "a legend outside the axes is seen as over data")
matplotlib.pyplot.close(_fig)

with tempfile.TemporaryDirectory(prefix="quadsim_plots_") as tmp:
    tmp = pathlib.Path(tmp)

    # Trot: the run plots itself (in the background while the rest plots in-process); its files are
    # checked on disk at the end.
    trot = tmp / "trot"
    trot_run = start("trot.yaml", trot, DURATION_S)
    # Push: plotted in-process, every finished figure inspected.
    push = tmp / "push"
    run("push.yaml", push, DURATION_S, "--set", "locomotion.plots=false", "--set",
        f"locomotion.pushes=[{{t_s: {PUSH_T_S}, duration_s: 0.1, force_N: [0, 100, 0], point_B_m: [0, 0, 0]}}]")
    events = ft.read_events(push)
    check(any(k == "push" and abs(t - PUSH_T_S) < EVENT_TIME_TOL_S for t, k, _, _ in events),
          f"push events {events}")
    # The YAML-free reader (for a python3 without python3-yaml) reads the same lists as python3-yaml.
    lists = ft._parse_without_yaml((push / "config.resolved.yaml").read_text())
    check(lists == ft._locomotion_lists(push / "config.resolved.yaml"), f"YAML-free parse differs: {lists}")
    check(len(lists.get("pushes", [])) == 1, f"YAML-free parse found no push: {lists}")
    seen = []
    ft.on_save = inspect(events, seen)
    plot_locomotion.main([str(push), "--title", "push.yaml @ test"])
    check(sorted(seen) == sorted(LOCOMOTION), f"push figures {seen}")
    check_pairs(push, LOCOMOTION)
    check("Fig. 3.3" in svg_title(push / "com_height.svg"), "push com_height is not titled Fig. 3.3")
    check("Fig. 3.5" in svg_title(push / "com_vertical_velocity.svg"), "push vz is not titled Fig. 3.5")

    # Swing leg: no events; the same layout checks, and no Fig. 3.19 for law (ii).
    swing = tmp / "swing"
    run("swing_leg.yaml", swing, SWING_DURATION_S, "--set", "swing_leg.plots=false")
    seen = []
    ft.on_save = inspect([], seen)
    status = plot_swing_leg.main([str(swing), "--title", "swing_leg.yaml @ test", "--stats-from-s", "1"])
    check(status == 0, f"plot_swing_leg.py returned {status}")
    check(len(seen) == 11, f"swing figures {seen}")
    check_pairs(swing, [])
    check("3.19" not in svg_title(swing / "fig3_23_qd1.svg"), "a law (ii) run is titled Fig. 3.19")

    wait(trot_run)
    check_pairs(trot, LOCOMOTION)
    check("Fig. 3.2" in svg_title(trot / "com_height.svg"), "trot com_height is not titled Fig. 3.2")
    check("Fig. 3.4" in svg_title(trot / "com_vertical_velocity.svg"), "trot vz is not titled Fig. 3.4")
    trot_events = ft.read_events(trot)
    check({k for _, k, _, _ in trot_events} == {"gait", "command"}, f"trot events {trot_events}")
    for stem in LOCOMOTION:
        text = (trot / f"{stem}.svg").read_text()
        check(f'id="{ft.EVENT_GID}-gait-1s' in text, f"trot {stem}.svg has no event line for the trot at 1 s")


print("FAIL" if failures else "PASS", f"({len(failures)} failures)")
sys.exit(1 if failures else 0)
