#!/usr/bin/python3
"""The measured figures in docs/*.md (the guide among them) are not stale (issue 22 item 5).

Usage: /usr/bin/python3 tests/plots/test_figures.py MODE QUADSIM_EXE SOURCE_DIR

scripts/regenerate_figures.py writes docs/figures/figures.json and, from it alone, the blocks
between `<!-- figures:NAME begin/end -->` markers. MODE:
  blocks  every block is exactly what figures.json renders to; every figure set has the revision it
          was measured at, a commit of this history (not '-dirty'); the benchmarks have a date too
          (their timings depend on the machine, so they are dated rather than rerun)
  rerun   the cheap deterministic figures, rerun with the commands the docs print, are within the
          script's tolerances of the committed ones: the A1's stand, trot and turn, and a few rows
          of the tracking table
  push    the stated push limit holds at every push time of the sweep, per direction, and the next
          force of the grid falls at the worst phase the docs name
Exit 0 pass, 1 fail.
"""
import concurrent.futures
import json
import pathlib
import subprocess
import sys
import tempfile

MODE = sys.argv[1]
EXE = pathlib.Path(sys.argv[2])
SRC = pathlib.Path(sys.argv[3]).resolve()
sys.path.insert(0, str(SRC / "scripts"))

import yaml  # noqa: E402
import regenerate_figures as rf  # noqa: E402

# Rows of the tracking table rerun here: one per gait family, about 2 s of CPU each.
TRACKING_ROWS = (("trot", 0.5), ("walk", 1.0), ("bound", 0.5))
WORKERS = 2   # the machine's cores; each run is one process

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def load_store():
    path = SRC / rf.DATA_FILE
    if not path.exists():
        raise SystemExit(f"FAIL: {rf.DATA_FILE} is missing: run scripts/regenerate_figures.py")
    return json.loads(path.read_text())


def entry(store, name):
    if name not in store:
        raise SystemExit(f"FAIL: {rf.DATA_FILE} has no '{name}' figures: run scripts/regenerate_figures.py "
                         f"--only {name}")
    return store[name]


def sweep_point_run(sweep_file, values):
    """The plain `quadsim run` of one sweep point (docs/guides/sweeps.md: the same log as in the sweep)."""
    plan = yaml.safe_load((SRC / sweep_file).read_text())
    base = (SRC / sweep_file).parent / plan["base"]
    overrides = list(plan.get("set", [])) + [f"{k}={v}" for k, v in values.items()]
    return str(base.resolve().relative_to(SRC)), overrides


def run_all(jobs):
    """jobs: {name: (config, overrides)} -> {name: summary}, WORKERS at a time."""
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="quadsim_test_figures."))
    runner = rf.Runner(EXE, 1, tmp)
    with concurrent.futures.ThreadPoolExecutor(WORKERS) as pool:
        futures = {name: pool.submit(runner.run, config, overrides, name) for name, (config, overrides) in jobs.items()}
        return {name: f.result()[0] for name, f in futures.items()}


def mode_blocks():
    store = load_store()
    for problem in rf.stale_blocks(store):
        check(False, problem)
    in_git = rf.git("rev-parse", "--git-dir").returncode == 0
    # A shallow clone (CI may make one) lacks the older commits: their ancestry cannot be checked there.
    shallow = in_git and rf.git("rev-parse", "--is-shallow-repository").stdout.strip() == "true"
    for name in rf.SETS:
        rev = entry(store, name).get("revision", "")
        check(bool(rev), f"{name}: no revision")
        check(not rev.endswith("-dirty"), f"{name}: measured at {rev}, from uncommitted code")
        if in_git and rev:
            commit = rev.removesuffix("-dirty").rsplit("-g", 1)[-1]
            if shallow and rf.git("cat-file", "-e", commit + "^{commit}").returncode != 0:
                print(f"{name}: revision {rev} is outside this shallow clone; its ancestry is not checked")
                continue
            check(rf.git("merge-base", "--is-ancestor", commit, "HEAD").returncode == 0,
                  f"{name}: revision {rev} is not a commit of this history")
    bench = entry(store, "benchmarks")
    check(bool(bench["data"].get("date_utc")), "benchmarks: no date")
    for what in rf.BENCHES:
        check(what in bench["data"].get("results", {}), f"benchmarks: no 'bench {what}' result")
    # The table cannot be written without its stamp: the renderer refuses.
    try:
        rf.render_benchmarks({"revision": "", "data": bench["data"]})
        check(False, "benchmarks: rendered without a revision")
    except rf.Refused:
        pass


def mode_rerun():
    store = load_store()
    a1 = entry(store, "a1")["data"]
    tracking = entry(store, "tracking")["data"]
    jobs = {}
    robot = ["robot=" + rf.A1_ROBOT]
    jobs["a1_stand"] = ("configs/stand.yaml", robot + [f"duration_s={rf.A1_STAND_DURATION_S}"])
    jobs["a1_trot"] = ("configs/trot.yaml", robot + ["locomotion.plots=false"])
    jobs["a1_turn"] = ("configs/turn.yaml", robot + ["locomotion.plots=false"])
    rows = {(r["gait"], r["vx_cmd_mps"]): r for r in tracking["rows"]}
    for gait, v in TRACKING_ROWS:
        check((gait, v) in rows, f"tracking: no row for {gait} at {v:g} m/s")
        jobs[f"tracking_{gait}_{v:g}"] = sweep_point_run(
            rf.TRACKING_SWEEP, {tracking["gait_key"]: f"gaits/{gait}.yaml", tracking["speed_key"]: v})
    got = run_all(jobs)
    fresh_a1 = {"stand": {"fell": got["a1_stand"]["fell"], "base_height_mean_m": got["a1_stand"]["base_height_mean_m"]},
                "trot": {"fell": got["a1_trot"]["fell"], "vx_mean_mps": got["a1_trot"]["vx_mean_mps"]},
                "turn": {"fell": got["a1_turn"]["fell"], "yaw_rate_mean_rps": got["a1_turn"]["yaw_rate_mean_rps"]}}
    for problem in rf.compare("a1", a1, fresh_a1):
        check(False, problem)
    for gait, v in TRACKING_ROWS:
        s = got[f"tracking_{gait}_{v:g}"]
        fresh = {"rows": [{"gait": gait, "vx_cmd_mps": v, "fell": s["fell"], "vx_mean_mps": s["vx_mean_mps"]}]}
        committed = {"rows": [rows[(gait, v)]]} if (gait, v) in rows else {"rows": []}
        for problem in rf.compare("tracking", committed, fresh):
            check(False, problem)
        print(f"tracking {gait} {v:g}: committed {rows.get((gait, v), {}).get('vx_mean_mps')}, now {s['vx_mean_mps']}")
    print(f"a1: stand {fresh_a1['stand']['base_height_mean_m']:.4f} m, trot {fresh_a1['trot']['vx_mean_mps']:.4f} m/s, "
          f"turn {fresh_a1['turn']['yaw_rate_mean_rps']:.4f} rad/s")


def mode_push():
    data = entry(load_store(), "push_limit")["data"]
    limits = rf.push_limits(data)
    jobs, expect = {}, {}
    for name, d in limits.items():
        check(d["limit_N"] is not None, f"push {name}: no limit in the grid (its smallest force falls)")
        if d["limit_N"] is None:
            continue
        # The limit survives at every push time...
        for t in d["times_s"]:
            key = f"push_{name}_{d['limit_N']:g}_{t:g}"
            jobs[key] = sweep_point_run(rf.PUSH_SWEEP, {data["force_key"]: d["sign"] * d["limit_N"],
                                                        data["time_key"]: t})
            expect[key] = True
        # ...and the next force of the grid falls at the worst phase.
        if d["first_fall_N"] is not None:
            t = d["worst_t_s"][0]
            key = f"push_{name}_{d['first_fall_N']:g}_{t:g}"
            jobs[key] = sweep_point_run(rf.PUSH_SWEEP, {data["force_key"]: d["sign"] * d["first_fall_N"],
                                                        data["time_key"]: t})
            expect[key] = False
    got = run_all(jobs)
    for key, survives in expect.items():
        ran_through = not got[key]["fell"] and not got[key]["diverged"]
        check(ran_through == survives,
              f"{key}: the docs say it {'survives' if survives else 'falls'}; it {'ran through' if ran_through else 'fell'}")
    for name, d in limits.items():
        print(f"push {name}: limit {d['limit_N']} N, first fall {d['first_fall_N']} N at t = {d['worst_t_s']} s")


{"blocks": mode_blocks, "rerun": mode_rerun, "push": mode_push}[MODE]()
print("FAILED" if failures else "ok", f"({len(failures)} failures)" if failures else "")
sys.exit(1 if failures else 0)
