#!/usr/bin/python3
"""Regenerate the measured figures of docs/*.md (the guide among them) from the repository's own commands.

Usage: scripts/regenerate_figures.py [--quadsim EXE] [--only NAME[,NAME...]] [--check] [--jobs N]
                                     [--allow-dirty] [--keep DIR]

Each figure set (push_limit, a1, tracking, studies, benchmarks) runs quadsim (run, sweep or bench, with the
built binary), stores what it measured in docs/figures/figures.json with the git revision and the
exact commands, and rewrites the blocks between `<!-- figures:NAME begin -->` and
`<!-- figures:NAME end -->` in docs/*.md from that data alone. Run it before a
release; tests/plots/test_figures.py checks that the blocks are what figures.json renders to and
that a rerun of the cheap, deterministic figures still gives the committed numbers.

--only NAME   regenerate these sets only (the others keep their committed data)
--check       write nothing: rerun the deterministic sets and compare with the committed data
              (within the tolerances below), and check every block against its data; exit 1 if stale
--render      run nothing: rewrite the blocks from docs/figures/figures.json (after a wording change)
--jobs N      sweep workers (default 2)

Exit 0 done (or --check found nothing stale), 1 stale (--check), 2 bad input or a refused run.
"""
import argparse
import fractions
import json
import math
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import time

import yaml

SRC = pathlib.Path(__file__).resolve().parent.parent
DATA_FILE = "docs/figures/figures.json"
DEFAULT_EXE = "build/app/quadsim"
SETS = ("push_limit", "a1", "tracking", "studies", "benchmarks")

# The sims are deterministic (same config and seed: bit-identical logs), so a rerun of the same
# revision on the same build repeats every figure exactly. The tolerances only absorb another
# compiler or libm, whose last-bit differences a contact simulation can grow over 10 s: well
# below the precision the docs print, so a controller change that moves a figure is caught.
VELOCITY_TOL_MPS = 0.002            # 2 mm/s on a mean velocity (docs print 4 decimals)
RELATIVE_TOL = 0.005                # or 0.5 % of the figure, whichever is larger
HEIGHT_TOL_M = 0.0005               # 0.5 mm on a mean height (docs print millimetres)

PUSH_SWEEP = "configs/sweeps/push_limit.yaml"
TRACKING_SWEEP = "configs/sweeps/tracking.yaml"
# The shipped studies of docs/guides/sweeps.md, and which of each sweep's plots the guide shows
# (the sweep's sweep_<name>.png -> docs/figures/sweeps/<study>_<shown>.png).
STUDIES = {
    "speed_gaits": {"sweep_success_map": "success", "sweep_vx_rms_error_mps_map": "vx_rms_error"},
    "push_recovery": {"sweep_success_map": "survival"},
    "terrain": {"sweep_success": "success"},
}
STUDY_SPEED_TOL_MPS = 0.1           # speed_gaits' success: within 0.1 m/s of the command (its sweep file)
A1_ROBOT = "../robots/a1/a1.yaml"   # relative to the config, as the guide's --set robot=... example
A1_STAND_DURATION_S = 10           # as tests/locomotion/robots_test.cc
BENCHES = ("physics", "mpc", "trot", "sweep", "render")
GAIT_NAMES = ("trot", "pace", "walk", "bound", "pronk", "gallop")
# Issue 12's tracking targets: trot, pace and walk within the larger of 2 % and 0.01 m/s; the
# flight gaits within 5 % at 0.5 m/s.
TRACKING_TARGET_FRACTION = 0.02
TRACKING_TARGET_MIN_MPS = 0.01
FLIGHT_TARGET_FRACTION = 0.05
FLIGHT_TARGET_SPEED_MPS = 0.5
WALKING_GAITS = ("trot", "pace", "walk")


class Refused(Exception):
    """Bad input or a run the figures must not come from: one line, exit 2."""


def rel(path):
    return os.path.relpath(path, SRC)


# ---------------------------------------------------------------- running quadsim

class Runner:
    """Runs the built quadsim from the source root; every command is recorded as typed."""

    def __init__(self, exe, jobs, work):
        self.exe = pathlib.Path(exe).resolve()
        self.shown_exe = DEFAULT_EXE if self.exe == (SRC / DEFAULT_EXE).resolve() else str(exe)
        self.jobs = jobs
        self.work = pathlib.Path(work)
        self.cpu_s = 0.0

    def _run(self, args, ok_codes=(0,)):
        before = os.times()
        proc = subprocess.run([str(self.exe), *args], cwd=SRC, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True)
        after = os.times()
        self.cpu_s += (after.children_user - before.children_user) + (after.children_system - before.children_system)
        if proc.returncode not in ok_codes:
            raise Refused(f"{self.shown_exe} {' '.join(args)}: exit {proc.returncode}: {proc.stderr.strip()[-400:]}")
        return proc

    def shown(self, args):
        return " ".join([self.shown_exe, *(shell_quote(a) for a in args)])

    def run(self, config, overrides, name):
        """quadsim run CONFIG --set ...: its summary.json."""
        out = self.work / name
        args = ["run", config, *sum((["--set", o] for o in overrides), []), "--out", str(out), "--quiet"]
        self._run(args, ok_codes=(0, 3, 4))  # a fall or a divergence is a result
        shown = ["run", config, *sum((["--set", o] for o in overrides), [])]
        return json.loads((out / "summary.json").read_text()), self.shown(shown)

    def sweep(self, sweep_file, name):
        """quadsim sweep FILE into a fresh directory (never a resume of older points): sweep.json."""
        out = self.work / name
        if out.exists():
            shutil.rmtree(out)
        self._run(["sweep", sweep_file, "--out", str(out), "--jobs", str(self.jobs), "--quiet"])
        return json.loads((out / "sweep.json").read_text()), self.shown(["sweep", sweep_file, "--jobs", str(self.jobs)])

    def bench(self, what):
        proc = self._run(["bench", what])
        return json.loads(proc.stdout), self.shown(["bench", what])

    def version_revision(self):
        proc = self._run(["--version"])
        m = re.search(r"\(git ([^)]+)\)", proc.stdout)
        if not m:
            raise Refused(f"{self.shown_exe} --version: no git revision in '{proc.stdout.strip()}'")
        return m.group(1)


def shell_quote(a):
    return a if re.fullmatch(r"[\w./=:,+-]+", a) else "'" + a.replace("'", "'\\''") + "'"


def git(*args):
    return subprocess.run(["git", "-C", str(SRC), *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True)


def source_revision(exe_revision, allow_dirty):
    """The revision the figures come from: the binary's, which must be the tree's.

    Refused when the binary was built from another revision or from uncommitted changes, or when
    files other than the ones this script writes differ from the commit: the figures would then
    come from code no revision holds."""
    head = git("describe", "--always", "--abbrev=12").stdout.strip()
    if not head:
        raise Refused(f"{SRC}: not a git work tree; the figures need the revision they come from")
    status = git("status", "--porcelain", "--untracked-files=normal").stdout.splitlines()
    written = ({DATA_FILE} | set(BLOCKS) |
               {f"docs/figures/sweeps/{study}_{shown}.png" for study, plots in STUDIES.items() for shown in plots.values()})
    others = [line[3:] for line in status if line[3:] not in written]
    dirty = exe_revision.endswith("-dirty") or bool(others)
    if exe_revision.removesuffix("-dirty") != head:
        raise Refused(f"{DEFAULT_EXE}: built from {exe_revision}, the tree is at {head}; rebuild it first")
    if dirty and not allow_dirty:
        raise Refused(f"{SRC}: uncommitted changes ({', '.join(others) or 'in the build'}); commit them "
                      "(figures from code no revision holds) or pass --allow-dirty, which stamps '-dirty'")
    return head + ("-dirty" if dirty else "")


# ---------------------------------------------------------------- measuring

def sweep_value(point, key):
    return point["values"][key]


def gait_cycle_s(gait_yaml):
    g = yaml.safe_load((SRC / "configs" / gait_yaml).read_text())
    return g["stance_duration_s"] / g["duty_factor"][0]


def measure_push_limit(r):
    sweep, command = r.sweep(PUSH_SWEEP, "push_limit")
    plan = yaml.safe_load((SRC / PUSH_SWEEP).read_text())
    base = yaml.safe_load((SRC / "configs" / "push.yaml").read_text())
    force_key, time_key = (a["key"] for a in plan["axes"])
    points = []
    for p in sweep["points"]:
        points.append({"force_N": float(sweep_value(p, force_key)), "t_s": float(sweep_value(p, time_key)),
                       "status": p["status"], "survived": bool(p["success"]),
                       "fell_at_s": p["metrics"].get("fell_at_s"), "max_tilt_rad": p["metrics"].get("max_tilt_rad")})
    not_done = [p for p in points if p["status"] not in ("ok", "fell")]
    if not_done:
        print(f"push_limit: {len(not_done)} points neither ran through nor fell: "
              + ", ".join(f"{p['force_N']:g} N at {p['t_s']:g} s: {p['status']}" for p in not_done), file=sys.stderr)
    gait_start = base["locomotion"]["gaits"][1]["t_s"]
    return {"command": command, "sweep_file": PUSH_SWEEP, "duration_s": base["duration_s"],
            "push_duration_s": base["locomotion"]["pushes"][0]["duration_s"],
            "vx_mps": base["locomotion"]["commands"][1]["vx_mps"],
            "gait_start_s": gait_start, "cycle_s": gait_cycle_s(base["locomotion"]["gaits"][1]["gait"]),
            "force_key": force_key, "time_key": time_key, "points": points}


def push_limits(data):
    """Per direction: the limit (every phase survives it and every smaller force of the grid),
    the first force that falls at some phase, the worst phase and each phase's first fall."""
    out = {}
    for sign, name in ((1, "+y"), (-1, "-y")):
        pts = [p for p in data["points"] if p["force_N"] * sign > 0]
        forces = sorted({abs(p["force_N"]) for p in pts})
        times = sorted({p["t_s"] for p in pts})
        by = {(abs(p["force_N"]), p["t_s"]): p for p in pts}
        first_fall = {}
        for t in times:
            falls = [f for f in forces if not by[(f, t)]["survived"]]
            first_fall[t] = falls[0] if falls else None
        lowest = min((f for f in first_fall.values() if f is not None), default=None)
        below = [f for f in forces if lowest is None or f < lowest]
        limit = below[-1] if below else None
        worst = sorted(t for t, f in first_fall.items() if f is not None and f == lowest)
        # A force above the first fall that every phase survives again: the limit is not monotone.
        recovered = [f for f in forces if lowest is not None and f > lowest and all(by[(f, t)]["survived"] for t in times)]
        out[name] = {"sign": sign, "forces_N": forces, "times_s": times, "limit_N": limit, "first_fall_N": lowest,
                     "worst_t_s": worst, "first_fall_by_t": first_fall, "survived_again_N": recovered,
                     "grid_top_N": forces[-1], "grid_bottom_N": forces[0], "by": by}
    return out


def measure_a1(r):
    robot = ["robot=" + A1_ROBOT]
    stand, stand_cmd = r.run("configs/stand.yaml", robot + [f"duration_s={A1_STAND_DURATION_S}"], "a1_stand")
    trot, trot_cmd = r.run("configs/trot.yaml", robot + ["locomotion.plots=false"], "a1_trot")
    turn, turn_cmd = r.run("configs/turn.yaml", robot + ["locomotion.plots=false"], "a1_turn")
    return {"stand": {"command": stand_cmd, "fell": stand["fell"], "base_height_mean_m": stand["base_height_mean_m"]},
            "trot": {"command": trot_cmd, "fell": trot["fell"], "vx_mean_mps": trot["vx_mean_mps"],
                     "vx_cmd_mps": trot["vx_cmd_mps"]},
            "turn": {"command": turn_cmd, "fell": turn["fell"], "yaw_rate_mean_rps": turn["yaw_rate_mean_rps"],
                     "yaw_rate_cmd_rps": turn["yaw_rate_cmd_rps"]}}


def measure_tracking(r):
    sweep, command = r.sweep(TRACKING_SWEEP, "tracking")
    plan = yaml.safe_load((SRC / TRACKING_SWEEP).read_text())
    gait_key, speed_key = (a["key"] for a in plan["axes"])
    rows = []
    for p in sweep["points"]:
        m = p["metrics"]
        rows.append({"gait": pathlib.Path(sweep_value(p, gait_key)).stem, "vx_cmd_mps": float(sweep_value(p, speed_key)),
                     "status": p["status"], "fell": m.get("fell"), "vx_mean_mps": m.get("vx_mean_mps"),
                     "early_contacts": m.get("early_contacts"), "lost_contacts": m.get("lost_contacts"),
                     "touchdown_error_ms_mean": m.get("touchdown_error_ms_mean"),
                     "touchdown_error_ms_max": m.get("touchdown_error_ms_max")})
    return {"command": command, "sweep_file": TRACKING_SWEEP, "gait_key": gait_key, "speed_key": speed_key,
            "rows": rows}


def measure_studies(r):
    out = {}
    for study, plots in STUDIES.items():
        load = os.getloadavg()[0]
        sweep_file = f"configs/sweeps/{study}.yaml"
        t0 = time.monotonic()
        sweep, command = r.sweep(sweep_file, study)
        wall_s = time.monotonic() - t0
        plan = yaml.safe_load((SRC / sweep_file).read_text())
        keys = [a["key"] for a in plan["axes"]]
        points = [{"values": {k: sweep_value(p, k) for k in keys}, "seed": p.get("seed"), "status": p["status"],
                   "success": bool(p["success"]), "metrics": p["metrics"]} for p in sweep["points"]]
        for made, shown in plots.items():
            src = r.work / study / f"{made}.png"
            if not src.is_file():
                raise Refused(f"{command}: wrote no {made}.png; expected the plot docs/guides/sweeps.md shows")
            shutil.copyfile(src, SRC / "docs" / "figures" / "sweeps" / f"{study}_{shown}.png")
        out[study] = {"load_average_1min_at_start": round(load, 2), "command": command, "sweep_file": sweep_file, "wall_s": round(wall_s, 1), "keys": keys,
                      "points": points}
    return out


def measure_benchmarks(r):
    load = os.getloadavg()[0]
    out = {"date_utc": time.strftime("%Y-%m-%d", time.gmtime()), "cores": os.cpu_count(),
           "load_average_1min_at_start": round(load, 2), "commands": {}, "results": {}}
    for what in BENCHES:
        result, command = r.bench(what)
        out["results"][what] = result
        out["commands"][what] = command
    return out


MEASURE = {"push_limit": measure_push_limit, "a1": measure_a1, "tracking": measure_tracking,
           "studies": measure_studies, "benchmarks": measure_benchmarks}


# ---------------------------------------------------------------- rendering

def fmt_n(f):
    return f"{f:g} N"


def phase_of(data, t):
    return ((t - data["gait_start_s"]) / data["cycle_s"]) % 1.0


def stamp(entry):
    return f"revision {entry['revision']}"


def regen(name):
    return f"`scripts/regenerate_figures.py --only {name}`"


def render_push_guide(entry):
    data = entry["data"]
    lim = push_limits(data)
    parts = []
    for name, side in (("+y", "to the left"), ("-y", "to the right")):
        d = lim[name]
        parts.append(f"{limit_text(d)} {side} ({name})")
    again = sorted({f for d in lim.values() for f in d["survived_again_N"]})
    note = (f" Above the limit survival depends on the phase and is not monotone in the force (every phase "
            f"survives again at some larger forces, {fmt_n(again[0])}-{fmt_n(again[-1])}), so no larger force is "
            "safe." if again else "")
    return (f"**Push limit** (`configs/push.yaml`: trot at {data['vx_mps']:g} m/s, a lateral push of "
            f"{data['push_duration_s']:g} s): the robot survives, at every one of {len(lim['+y']['times_s'])} "
            f"push times across its {data['cycle_s']:g} s gait cycle, {parts[0]} and {parts[1]}: the worst "
            f"case over the phase.{note} The worst phases and the whole grid are in `docs/results/locomotion.md` "
            f"(`{data['command']}`, {stamp(entry)}; {regen('push_limit')}).")


def limit_text(d):
    if d["limit_N"] is None:
        return f"less than {fmt_n(d['grid_bottom_N'])} (the grid's smallest force falls)"
    if d["first_fall_N"] is None:
        return f"at least **{fmt_n(d['limit_N'])}** (the grid's largest; none fell)"
    return f"**{fmt_n(d['limit_N'])}**"


def render_push_docs(entry):
    data = entry["data"]
    lim = push_limits(data)
    times = lim["+y"]["times_s"]
    lines = [f"`{data['command']}` ({stamp(entry)}; {regen('push_limit')}): `configs/push.yaml`, trot at "
             f"{data['vx_mps']:g} m/s, a lateral push of {data['push_duration_s']:g} s (`{data['force_key']}`) "
             f"starting at {len(times)} times across the {data['cycle_s']:g} s gait cycle "
             f"(`{data['time_key']}` {times[0]:g}-{times[-1]:g} s; phase = (t - {data['gait_start_s']:g} s) / "
             f"{data['cycle_s']:g} s mod 1), {data['duration_s']:g} s runs judged by the summary's `fell`. The limit is "
             "the worst case over the phase: the largest force at which every push time survives, and every "
             "smaller force of the grid.", ""]
    lines += ["| direction | limit | first fall | worst phase (push start) |", "| --- | --- | --- | --- |"]
    for name, side in (("+y", "left"), ("-y", "right")):
        d = lim[name]
        if d["first_fall_N"] is None:
            first, worst = "none in the grid", "-"
        else:
            first = fmt_n(d["first_fall_N"])
            worst = ", ".join(f"{phase_of(data, t):.2f} (t = {t:.2f} s)" for t in d["worst_t_s"])
        note = f"; every phase survives again at {', '.join(fmt_n(f) for f in d['survived_again_N'])}" \
            if d["survived_again_N"] else ""
        lines.append(f"| {name} ({side}) | {limit_text(d)}{note} | {first} | {worst} |")
    lines += ["", "Push times that fell, per force (all others ran through):", "",
              "| force | +y: fell at push start t (s) | -y: fell at push start t (s) |", "| --- | --- | --- |"]
    for f in lim["+y"]["forces_N"]:
        cells = []
        for name in ("+y", "-y"):
            d = lim[name]
            if f not in d["forces_N"]:
                cells.append("-")
                continue
            failed = [(t, d["by"][(f, t)]) for t in d["times_s"] if not d["by"][(f, t)]["survived"]]
            if not failed:
                cells.append("none")
            elif len(failed) == len(d["times_s"]):
                cells.append("every one")
            else:
                cells.append(", ".join(f"{t:.2f}" + ("" if p["status"] == "fell" else f" ({p['status']})")
                                       for t, p in failed))
        lines.append(f"| {fmt_n(f)} | {cells[0]} | {cells[1]} |")
    return "\n".join(lines)


def render_a1(entry):
    d = entry["data"]

    def fell(x):
        return " **fell**" if x["fell"] else ""
    return "\n".join([
        f"Measured ({stamp(entry)}; {regen('a1')}):", "",
        "| command | figure |", "| --- | --- |",
        f"| `{d['stand']['command']}` | stands at {d['stand']['base_height_mean_m']:.3f} m (base height mean)"
        f"{fell(d['stand'])} |",
        f"| `{d['trot']['command']}` | vx {d['trot']['vx_mean_mps']:.3f} m/s (command {d['trot']['vx_cmd_mps']:g}), "
        f"last 5 s{fell(d['trot'])} |",
        f"| `{d['turn']['command']}` | yaw rate {d['turn']['yaw_rate_mean_rps']:.3f} rad/s (command "
        f"{d['turn']['yaw_rate_cmd_rps']:g}), last 5 s{fell(d['turn'])} |"])


def tracking_target(gait, cmd):
    if gait in WALKING_GAITS:
        return f"<= {max(TRACKING_TARGET_FRACTION * cmd, TRACKING_TARGET_MIN_MPS):.3f}"
    return f"<= {FLIGHT_TARGET_FRACTION * 100:g} %" if cmd == FLIGHT_TARGET_SPEED_MPS else "-"


def render_tracking(entry):
    d = entry["data"]
    lines = [f"`{d['command']}` ({stamp(entry)}; {regen('tracking')}): `configs/trot.yaml` with "
             f"`{d['gait_key']}` and `{d['speed_key']}` as below, 15 s; vx over the last 5 s, contacts over "
             "the whole run.", "",
             "| gait | command m/s | vx m/s (error) | target | early / lost | touch-down error mean / max ms |",
             "|---|---|---|---|---|---|"]
    order = {g: i for i, g in enumerate(GAIT_NAMES)}
    for row in sorted(d["rows"], key=lambda x: (order.get(x["gait"], len(order)), x["vx_cmd_mps"])):
        cmd = row["vx_cmd_mps"]
        if row["fell"] or row["vx_mean_mps"] is None:
            vx = "fell" if row["fell"] else row["status"]
        else:
            vx = f"{row['vx_mean_mps']:.4f} ({(row['vx_mean_mps'] - cmd) / cmd * 100:+.1f} %)"
        td = "-" if row["touchdown_error_ms_mean"] is None else \
            f"{row['touchdown_error_ms_mean']:.1f} / {row['touchdown_error_ms_max']:.1f}"
        contacts = "-" if row["early_contacts"] is None else f"{row['early_contacts']} / {row['lost_contacts']}"
        lines.append(f"| {row['gait']} | {cmd:.1f} | {vx} | {tracking_target(row['gait'], cmd)} | {contacts} | {td} |")
    return "\n".join(lines)


def bench_figures(what, res):
    """The Benchmarks table's figures cell for one `quadsim bench` result."""
    if what == "physics":
        def case(c):
            return f"{c['step_us_median']:.0f} us ({c['real_time_factor']:.0f}x)"
        text = (f"project Laikago: {case(res['project'])} median per step (real-time factor) with all shapes, "
                f"{case(res['project_feet_only'])} feet only")
        if isinstance(res.get("pybullet"), dict):
            text += (f"; PyBullet model: {case(res['pybullet'])} with its mesh hulls, "
                     f"{case(res['pybullet_feet_only'])} feet only")
        else:
            text += f"; PyBullet model {res.get('pybullet')}"
        if len(res.get("project_by_cpu") or []) >= 2:
            text += ("; all shapes pinned to each CPU: "
                     + ", ".join(f"{c['step_us_median']:.0f} us on CPU {c['cpu']}" for c in res["project_by_cpu"])
                     + f" ({res['cpu_speed_ratio']:.2f}x)")
        return text
    if what == "mpc":
        m = res["mumps"]
        return (f"{res['problems']} MPC problems of the loop's trot on the {res['robot']} (after "
                f"{res['warmup_problems']} of its stand, untimed), solved again in order, each timed as the median "
                f"of {res['passes']} passes (the loop's results bit for bit: {str(res['matches_loop']).lower()}): "
                f"CPU p50 {res['solve_cpu_ms_p50']:.2f} ms, p99 {res['solve_cpu_ms_p99']:.2f} ms, "
                f"{res['iterations_mean']:.1f} iterations, {res['fallbacks']} fallbacks; with MUMPS p50 "
                f"{m['solve_ms_p50']:.1f} ms, p99 {m['solve_ms_p99']:.1f} ms (p50 ratio "
                f"{res['speedup_p50_vs_mumps']:.1f})")
    if what == "trot":
        def robot(r):
            c, w = r["cpu_ms_per_sim_s"], r["wall_ms_per_sim_s"]
            return (f"loop {c['loop']:.0f} ms CPU per simulated second against the physics alone "
                    f"{c['physics_alone']:.1f} ms (ratio {r['loop_to_physics_cpu_ratio']:.2f}), "
                    f"{r['real_time_factor']:.1f}x real time (wall: MPC {w['mpc']:.1f} ms, swing and scheduling "
                    f"{w['swing_and_scheduling']:.1f} ms, observers {w['observers']:.1f} ms); async "
                    f"{r['real_time_factor_async']:.1f}x")
        cases = res.get("async_cases", {})
        free = "a second core free" if cases.get("second_core_free") else "no second core free"
        busy = ""
        if cases.get("no_core_free"):
            n = cases["no_core_free"]
            busy = (f"; no core free ({n['busy_processes']} busy processes), Laikago: async "
                    f"{n['cpu_ms_per_sim_s']['loop_async']:.0f} ms CPU per simulated second against sync "
                    f"{n['cpu_ms_per_sim_s']['loop']:.0f} (ratio {n['async_to_sync_cpu_ratio']:.2f}), "
                    f"{n['async_solves_on_caller_share'] * 100:.0f} % of its solves on the loop's thread")
        by_latency = ""
        if cases.get("core_free_by_latency"):
            f = cases["core_free_by_latency"]
            runs = ", ".join(f"{a['async_latency_s'] * 1e3:.0f} ms: {a['wall_ms_per_sim_s_async']:.0f} ms "
                             f"({a['mpc_share_off_the_wall'] * 100:.0f} %{', fell' if a['fell'] else ''})"
                             for a in f["async"])
            by_latency = (f"; a core free, Laikago, wall per simulated second: sync {f['wall_ms_per_sim_s_sync']:.0f} ms "
                          f"(MPC {f['wall_ms_per_sim_s_sync_mpc']:.0f}), async by latency (share of the MPC off "
                          f"the wall) {runs}")
        return (f"{res['laikago']['sim_time_s']:.0f} s trot, Laikago: {robot(res['laikago'])}; A1: {robot(res['a1'])} "
                f"({free}){by_latency}{busy}")
    if what == "sweep":
        sl = res.get("slurm") or {}
        why = [line.strip() for line in str(sl.get("why_not", "?")).splitlines() if line.strip()]
        slurm = (f"Slurm submission to first task {sl['submit_to_first_task_s']:.2f} s"
                 if sl.get("submit_to_first_task_s") is not None else f"Slurm not measured ({why[-1] if why else '?'})")
        per_cpu = ""
        if res.get("parallel_efficiency_2_workers_against_each_cpu") is not None:
            per_cpu = (f", {res['parallel_efficiency_2_workers_against_each_cpu']:.2f} against one worker on each CPU, "
                       f"whose speeds differ {res['cpu_speed_ratio']:.2f}x")
        return (f"{res['points']} five-second trot points, medians of {res['rounds']} rounds: "
                f"{res['points_per_minute_1_worker']:.0f} points/min with 1 worker, "
                f"{res['points_per_minute_2_workers']:.0f} with 2 (parallel efficiency "
                f"{res['parallel_efficiency_2_workers']:.2f}{per_cpu}); per-point overhead "
                f"{res['per_point_overhead_fraction_median'] * 100:.1f} % "
                f"({res['per_point_overhead_s_median'] * 1000:.0f} ms; CPU "
                f"{res['per_point_cpu_overhead_fraction_median'] * 100:.1f} %); {slurm}")
    if what == "render":
        def ms(x):
            return f"{x['median'] if isinstance(x, dict) else x:.1f} ms"
        return (f"{ms(res['frame_ms_640x480'])} per 640x480 frame, {ms(res['frame_ms_1280x720'])} at 1280x720, "
                f"{ms(res['frame_ms_640x480_supersample_2'])} at 640x480 with `supersample: 2`; trot with 30 fps "
                f"video {res['real_time_factor_with_video']:.1f}x real time")
    raise Refused(f"bench {what}: no figures cell for it")


BENCH_TARGETS = {"physics": "30x", "mpc": "CPU p50 0.5 ms, p99 1.0 ms", "trot": "ratio 2.0 (Laikago), 2.5 (A1)",
                 "sweep": "efficiency 0.9, overhead 5 %", "render": "10 ms, 2x"}


def group_values(values, fmt):
    return ", ".join(fmt(v) for v in values)


def cm(m):
    return f"{m * 100:g}"


TERRAIN_KINDS = {"heightfield": ("bumps", "amplitude_m"), "step": ("steps", "step_height_m")}


def terrain_groups(terrains):
    """[{type: heightfield, amplitude_m: 0.02}, ...] -> 'bumps of 2 and 4 cm, steps of 4 cm'."""
    groups = {}
    for t in terrains:
        kind, key = TERRAIN_KINDS.get(t["type"], (t["type"], None))
        groups.setdefault(kind, []).append(cm(t[key]) if key else None)
    parts = []
    for kind, sizes in groups.items():
        sizes = [x for x in sizes if x is not None]
        listed = ", ".join(sizes[:-1]) + (" and " if len(sizes) > 1 else "") + sizes[-1] if sizes else ""
        parts.append(f"{kind} of {listed} cm" if sizes else kind)
    return ", ".join(parts)


def render_speed_gaits(d):
    speed_key, gait_key = d["keys"]
    seeds = max(p["seed"] for p in d["points"]) + 1
    gaits = list(dict.fromkeys(pathlib.Path(p["values"][gait_key]).stem for p in d["points"]))
    speeds = sorted({float(p["values"][speed_key]) for p in d["points"]})
    by = {}
    for p in d["points"]:
        by.setdefault((pathlib.Path(p["values"][gait_key]).stem, float(p["values"][speed_key])), []).append(p)
    fell, missed = [], []
    for g in gaits:
        falls = [f"{v:g} ({sum(p['metrics']['fell'] for p in by[(g, v)])} of {seeds})" for v in speeds
                 if any(p["metrics"]["fell"] for p in by[(g, v)])]
        if falls:
            fell.append(f"{g} at {', '.join(falls)} m/s")
        for v in speeds:
            off = [p["metrics"]["vx_mean_mps"] for p in by[(g, v)] if not p["metrics"]["fell"]
                   and abs(p["metrics"]["vx_mean_mps"] - v) >= STUDY_SPEED_TOL_MPS]
            if off:
                missed.append(f"{g} at {v:g} ({min(off):.2f}-{max(off):.2f} m/s, {len(off)} of {seeds})")
    n_ok = sum(p["success"] for p in d["points"])
    n_fell = sum(bool(p["metrics"]["fell"]) for p in d["points"])
    result = f"{n_ok} succeed; " + (f"{n_fell} fall: {'; '.join(fell)}" if fell else "none falls")
    if missed:
        result += (f"; {len(d['points']) - n_ok - n_fell} run but miss the speed by {STUDY_SPEED_TOL_MPS:g} m/s or "
                   f"more: {'; '.join(missed)}")
    what = f"{len(gaits)} gaits x {speeds[0]:g}-{speeds[-1]:g} m/s ({len(speeds)}) x {seeds} seeds, with state noise"
    shown = [v for v in (0.4, 1.0, 1.6) if v in speeds]
    lag = []
    for g in gaits:
        cells = []
        for v in shown:
            ran = [p["metrics"]["vx_mean_mps"] - v for p in by[(g, v)] if not p["metrics"]["fell"]]
            cells.append(f"{sum(ran) / len(ran):+.3f}" if ran else "fell")
        lag.append(f"| {g} | " + " | ".join(cells) + " |")
    table = ["", f"Mean `vx_mean_mps - vx_cmd_mps` over the seeds (runs that did not fall), m/s:", "",
             "| gait | " + " | ".join(f"{v:g} m/s" for v in shown) + " |", "| --- |" + " --- |" * len(shown), *lag]
    return what, result, table


def render_push_recovery(d):
    force_key, time_key = d["keys"]
    base = yaml.safe_load((SRC / "configs" / "push.yaml").read_text())
    start = base["locomotion"]["gaits"][1]["t_s"]
    cycle = gait_cycle_s(base["locomotion"]["gaits"][1]["gait"])
    times = sorted({float(p["values"][time_key]) for p in d["points"]})
    forces = sorted({abs(float(p["values"][force_key])) for p in d["points"]})
    survived = {(float(p["values"][force_key]), float(p["values"][time_key])): p["success"] for p in d["points"]}

    def phase(t):
        return str(fractions.Fraction(((t - start) / cycle) % 1.0).limit_denominator(16))

    limits, partial, never = [], [], []
    for sign, side in ((1, "left"), (-1, "right")):
        below = [f for f in forces if all(survived[(sign * g, t)] for g in forces if g <= f for t in times)]
        limits.append(f"{below[-1]:g} N to the {side}" if below else f"none to the {side}")
        for f in forces:
            ok = [t for t in times if survived[(sign * f, t)]]
            if 0 < len(ok) < len(times):
                partial.append(f"{f:g} N to the {side} only at phase{'s' if len(ok) > 1 else ''} "
                               f"{', '.join(phase(t) for t in ok)}")
            elif not ok:
                never.append(f"{f:g}")
    what = (f"a 0.1 s lateral push of {forces[0]:g}-{forces[-1]:g} N either way ({2 * len(forces)}) x phase in "
            f"the {cycle:g} s trot cycle ({len(times)})")
    result = f"survives every push up to {' and '.join(limits)} at every phase"
    if partial:
        result += f"; {'; '.join(partial)}"
    if never:
        result += f"; never: {', '.join(sorted(set(never), key=float))} N"
    return what, result, []


def render_terrain(d):
    (key,) = d["keys"]
    seeds = max(p["seed"] for p in d["points"]) + 1
    terrains = list({json.dumps(p["values"][key], sort_keys=True): p["values"][key] for p in d["points"]}.values())
    ok = {json.dumps(t, sort_keys=True): 0 for t in terrains}
    for p in d["points"]:
        ok[json.dumps(p["values"][key], sort_keys=True)] += p["success"]

    def where(pred):
        return [t for t in terrains if pred(ok[json.dumps(t, sort_keys=True)])]

    every, some, none = where(lambda n: n == seeds), where(lambda n: 0 < n < seeds), where(lambda n: n == 0)
    plan = yaml.safe_load((SRC / d["sweep_file"]).read_text())
    base = yaml.safe_load(((SRC / d["sweep_file"]).parent / plan["base"]).read_text())
    what = f"{terrain_groups(terrains)} x {seeds} seeds, trot at {base['locomotion']['commands'][1]['vx_mps']:g} m/s"
    parts = [f"every seed walks {terrain_groups(every)}" if every else "no terrain walks on every seed"]
    if some:
        parts.append(f"some seeds fall on {terrain_groups(some)}")
    if none:
        parts.append(f"every seed falls on {terrain_groups(none)}")
    return what, "; ".join(parts), []


STUDY_RENDER = {"speed_gaits": render_speed_gaits, "push_recovery": render_push_recovery, "terrain": render_terrain}


def render_studies(entry):
    d = entry["data"]
    first = d[next(iter(STUDIES))]
    lines = [f"`quadsim sweep configs/sweeps/<name>.yaml --jobs 2` on this 2-core machine ({stamp(entry)}; "
             f"{regen('studies')}; 1-minute load average {first['load_average_1min_at_start']:g} when they started); "
             "wall times are the whole sweep, aggregate and plots included.", "",
             "| study | points | wall time | result |", "| --- | --- | --- | --- |"]
    extra = []
    for study in STUDIES:
        what, result, more = STUDY_RENDER[study](d[study])
        lines.append(f"| `{study}.yaml`: {what} | {len(d[study]['points'])} | {d[study]['wall_s']:.0f} s | {result} |")
        extra += more
    return "\n".join(lines + extra)


def render_benchmarks(entry):
    d = entry["data"]
    if not entry.get("revision") or not d.get("date_utc"):
        raise Refused(f"{DATA_FILE}: benchmarks: no revision or date; timings without them cannot be dated")
    lines = [f"Measured at {stamp(entry)} on {d['date_utc']}, one invocation each, on this {d['cores']}-core machine "
             f"(1-minute load average {d['load_average_1min_at_start']:g} when they started: timings move with "
             f"the load; {regen('benchmarks')}):", "",
             "| command | figures | target |", "| --- | --- | --- |"]
    for what in BENCHES:
        res = d["results"][what]
        lines.append(f"| `{d['commands'][what]}` | {bench_figures(what, res)} | {BENCH_TARGETS[what]} |")
    return "\n".join(lines)


# file -> block name -> (figure set, renderer)
BLOCKS = {
    "docs/guides/locomotion.md": {"push_limit": ("push_limit", render_push_guide)},
    "docs/guides/robots.md": {"a1": ("a1", render_a1)},
    "docs/guides/sweeps.md": {"studies": ("studies", render_studies)},
    "docs/results/benchmarks.md": {"benchmarks": ("benchmarks", render_benchmarks)},
    "docs/results/locomotion.md": {"push_limit": ("push_limit", render_push_docs), "tracking": ("tracking", render_tracking)},
}


def marker(name, end):
    return f"<!-- figures:{name} {'end' if end else 'begin'} -->"


def block_span(text, name, path):
    begin, end = marker(name, False), marker(name, True)
    if text.count(begin) != 1 or text.count(end) != 1:
        raise Refused(f"{path}: expected one '{begin}' and one '{end}', found {text.count(begin)} and "
                      f"{text.count(end)}")
    b = text.index(begin) + len(begin)
    e = text.index(end)
    if e < b:
        raise Refused(f"{path}: '{end}' before '{begin}'")
    return b, e


def rendered_blocks(store, sets=SETS):
    """(file, block, expected text) for every block of the given sets, from the stored data."""
    out = []
    for path, blocks in BLOCKS.items():
        for name, (figure_set, render) in blocks.items():
            if figure_set not in sets:
                continue
            if figure_set not in store:
                raise Refused(f"{DATA_FILE}: no '{figure_set}' figures; run scripts/regenerate_figures.py "
                              f"--only {figure_set}")
            out.append((path, name, "\n" + render(store[figure_set]) + "\n"))
    return out


def stale_blocks(store):
    """The blocks whose committed text is not what the stored data renders to."""
    stale = []
    for path, name, expected in rendered_blocks(store):
        text = (SRC / path).read_text()
        b, e = block_span(text, name, path)
        if text[b:e] != expected:
            stale.append(f"{path}: block '{name}' is not what {DATA_FILE} renders to")
    return stale


def write_blocks(store, sets):
    texts = {}
    for path, name, expected in rendered_blocks(store, sets):
        text = texts.get(path) or (SRC / path).read_text()
        b, e = block_span(text, name, path)
        texts[path] = text[:b] + expected + text[e:]
    for path, text in texts.items():
        write_atomically(SRC / path, text)


def write_atomically(path, text):
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def load_store():
    path = SRC / DATA_FILE
    if not path.exists():
        return {}
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as e:
        raise Refused(f"{DATA_FILE}: not JSON: {e}")


# ---------------------------------------------------------------- comparing

def close(a, b, abs_tol):
    return a is not None and b is not None and abs(a - b) <= max(abs_tol, RELATIVE_TOL * abs(b))


def compare(figure_set, committed, fresh):
    """Differences beyond tolerance between committed and freshly measured data (deterministic sets)."""
    diffs = []
    if figure_set == "a1":
        for run, key, tol in (("stand", "base_height_mean_m", HEIGHT_TOL_M), ("trot", "vx_mean_mps", VELOCITY_TOL_MPS),
                              ("turn", "yaw_rate_mean_rps", VELOCITY_TOL_MPS)):
            c, f = committed[run], fresh[run]
            if c["fell"] != f["fell"] or not close(f[key], c[key], tol):
                diffs.append(f"a1 {run}: {key} committed {c[key]:.4f} (fell {c['fell']}), now {f[key]:.4f} "
                             f"(fell {f['fell']})")
    elif figure_set == "tracking":
        now = {(r["gait"], r["vx_cmd_mps"]): r for r in fresh["rows"]}
        for c in committed["rows"]:
            f = now.get((c["gait"], c["vx_cmd_mps"]))
            if f is None or f["fell"] != c["fell"] or (not c["fell"] and not close(f["vx_mean_mps"], c["vx_mean_mps"],
                                                                                   VELOCITY_TOL_MPS)):
                diffs.append(f"tracking {c['gait']} {c['vx_cmd_mps']:g}: committed vx {c['vx_mean_mps']}, now "
                             f"{None if f is None else f['vx_mean_mps']}")
    elif figure_set == "push_limit":
        now = {(p["force_N"], p["t_s"]): p["survived"] for p in fresh["points"]}
        for p in committed["points"]:
            if now.get((p["force_N"], p["t_s"])) != p["survived"]:
                diffs.append(f"push_limit {p['force_N']:g} N at t = {p['t_s']:g} s: committed survived "
                             f"{p['survived']}, now {now.get((p['force_N'], p['t_s']))}")
    elif figure_set == "studies":
        for study, c in committed.items():
            now = {json.dumps([p["values"], p["seed"]], sort_keys=True): p["success"] for p in fresh[study]["points"]}
            for p in c["points"]:
                got = now.get(json.dumps([p["values"], p["seed"]], sort_keys=True))
                if got != p["success"]:
                    diffs.append(f"studies {study} {p['values']} seed {p['seed']}: committed success {p['success']}, "
                                 f"now {got}")
    return diffs


# ---------------------------------------------------------------- main

def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quadsim", default=str(SRC / DEFAULT_EXE))
    ap.add_argument("--only", default=",".join(SETS))
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--render", action="store_true")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--allow-dirty", action="store_true")
    ap.add_argument("--keep", help="run in this directory and keep the runs (default: a temporary one)")
    args = ap.parse_args(argv)
    sets = [s for s in args.only.split(",") if s]
    unknown = [s for s in sets if s not in SETS]
    if unknown:
        raise Refused(f"command line: --only {args.only}: unknown figure set '{unknown[0]}', expected one of "
                      f"{', '.join(SETS)}")
    if args.jobs < 1:
        raise Refused(f"command line: --jobs {args.jobs}: expected at least 1")
    if not pathlib.Path(args.quadsim).is_file():
        raise Refused(f"command line: --quadsim {args.quadsim}: no such file (build it: cmake --build build "
                      "--target quadsim)")
    store = load_store()
    if args.render:
        write_blocks(store, sets)
        return 0
    if args.check:
        # Deterministic sets are rerun; benchmark timings are machine-dependent, so only their stamp is checked.
        sets = [s for s in sets if s != "benchmarks"]
    work = pathlib.Path(args.keep) if args.keep else pathlib.Path(tempfile.mkdtemp(prefix="quadsim_figures."))
    work.mkdir(parents=True, exist_ok=True)
    runner = Runner(args.quadsim, args.jobs, work)
    revision = source_revision(runner.version_revision(), args.allow_dirty or args.check)
    problems = []
    try:
        for s in sets:
            t0 = time.monotonic()
            cpu0 = runner.cpu_s
            data = MEASURE[s](runner)
            print(f"{s}: {time.monotonic() - t0:.0f} s wall, {runner.cpu_s - cpu0:.0f} s CPU", file=sys.stderr)
            if args.check:
                if s not in store:
                    problems.append(f"{DATA_FILE}: no '{s}' figures")
                else:
                    problems += compare(s, store[s]["data"], data)
            else:
                store[s] = {"revision": revision, "data": data}
                write_atomically(SRC / DATA_FILE, json.dumps(store, indent=1, sort_keys=True) + "\n")
                write_blocks(store, [s])
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    if args.check:
        problems += stale_blocks(store)
    print(f"total: {runner.cpu_s:.0f} s CPU in quadsim", file=sys.stderr)
    for p in problems:
        print("STALE:", p)
    return 1 if problems else 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except Refused as e:
        print(f"regenerate_figures.py: {e}", file=sys.stderr)
        sys.exit(2)
