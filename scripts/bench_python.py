#!/usr/bin/env python3
"""The Python module's cost (issue 23 item 7), side by side, as CPU time.

    PYTHONPATH=build/python /usr/bin/python3 scripts/bench_python.py [--rounds 5] [--duration 10] [--exe build/app/quadsim]

Cases, interleaved round by round (so a busy machine slows them alike), medians over the rounds:
  cli          `quadsim run configs/trot.yaml --quiet` in a subprocess; its CPU from getrusage(RUSAGE_CHILDREN)
  python_run   the same trot built and run in this process with Simulation(...).run() (the loop in C++)
  python_step  the same trot stepped from Python 1 ms at a time: sim.step() in a Python loop, then finish()
  python_swing python_step with a Python swing controller (a joint PD on the swing reference, which keeps
               it trotting); per call = (its CPU - python_step's) / calls
  python_impedance  the same with examples/python/impedance_swing.py's Cartesian law (4 model calls a step)
  cli_startup, python_startup  cli and python_run for one step: the fixed cost (process start, loading,
               outputs), so that the cost per simulated second can be compared apart from it
All write the same outputs (log.csv, summary.json, report.html; plots off) into a temporary directory.
Targets: python_step at most 10 % more CPU than cli; a Python controller call at most 30 us.
Prints one JSON object.
"""
import argparse
import json
import os
import pathlib
import resource
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import quadsim

SRC = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(SRC / "examples" / "python"))
import impedance_swing  # noqa: E402
TROT = SRC / "configs" / "trot.yaml"
JOINTS_PER_LEG = 3
STARTUP_DURATION_S = 0.001  # one physics step
# The PD's gains, N m/rad and N m s/rad: enough to follow the swing reference of the Laikago's trot.
KP_NM_PER_RAD = np.array([60.0, 60.0, 60.0])
KD_NMS_PER_RAD = np.array([2.0, 2.0, 2.0])


def children_cpu_s():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def settings(duration_s):
    return {"duration_s": duration_s, "locomotion.plots": False}


def cli_case(exe, duration_s, out):
    before = children_cpu_s()
    subprocess.run([str(exe), "run", str(TROT), "--out", str(out), "--quiet", "--set", f"duration_s={duration_s}",
                    "--set", "locomotion.plots=false"], check=True, stdout=subprocess.DEVNULL)
    return children_cpu_s() - before, json.loads((out / "summary.json").read_text())


def python_run_case(duration_s, out):
    t0 = time.process_time()
    summary = quadsim.Simulation(TROT, set=settings(duration_s), out=out).run()
    return time.process_time() - t0, summary


def python_step_case(duration_s, out, swing=None, make_swing=None):
    t0 = time.process_time()
    law = {}
    if make_swing:  # a law that needs the robot's model: bound once the simulation exists
        swing = lambda *a: law["f"](*a)  # noqa: E731
    sim = quadsim.Simulation(TROT, set=settings(duration_s), out=out, swing_controller=swing)
    if make_swing:
        law["f"] = make_swing(sim.robot)
    steps = round(sim.duration / sim.timestep)
    step = sim.step
    for _ in range(steps):
        step()
    summary = sim.finish()
    return time.process_time() - t0, summary


def joint_pd_swing(calls):
    def swing(leg, phase, reference, state):
        calls[0] += 1
        j0 = JOINTS_PER_LEG * leg
        return KP_NM_PER_RAD * (reference.q - state.q[j0:j0 + JOINTS_PER_LEG]) + \
            KD_NMS_PER_RAD * (reference.qd - state.qd[j0:j0 + JOINTS_PER_LEG])
    return swing


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--duration", type=float, default=10.0, help="simulated seconds of the trot (default 10)")
    parser.add_argument("--exe", default=str(SRC / "build" / "app" / "quadsim"))
    args = parser.parse_args()
    cpu = {"cli": [], "python_run": [], "python_step": [], "python_swing": [], "python_impedance": [],
           "cli_startup": [], "python_startup": []}
    calls_per_run = []
    impedance_calls = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        for r in range(args.rounds):
            s_cli = cli_case(args.exe, args.duration, tmp / f"cli{r}")
            s_run = python_run_case(args.duration, tmp / f"run{r}")
            s_step = python_step_case(args.duration, tmp / f"step{r}")
            calls = [0]
            s_swing = python_step_case(args.duration, tmp / f"swing{r}", joint_pd_swing(calls))
            calls_impedance = [0]

            def counted_impedance(robot, n=calls_impedance):
                law = impedance_swing.impedance_swing(robot)

                def f(*a):
                    n[0] += 1
                    return law(*a)
                return f
            s_impedance = python_step_case(args.duration, tmp / f"imp{r}", make_swing=counted_impedance)
            cpu["cli_startup"].append(cli_case(args.exe, STARTUP_DURATION_S, tmp / f"clis{r}")[0])
            cpu["python_startup"].append(python_run_case(STARTUP_DURATION_S, tmp / f"runs{r}")[0])
            impedance_calls.append(calls_impedance[0])
            for name, (c, summary) in (("cli", s_cli), ("python_run", s_run), ("python_step", s_step),
                                       ("python_swing", s_swing), ("python_impedance", s_impedance)):
                # Every case must have run the whole trot, or its CPU is not comparable.
                if summary["fell"] or summary["steps"] != s_cli[1]["steps"]:
                    sys.exit(f"bench_python: case {name} did not run the whole trot: fell {summary['fell']}, "
                             f"{summary['steps']} steps")
                cpu[name].append(c)
            calls_per_run.append(calls[0])
    med = {k: statistics.median(v) for k, v in cpu.items()}
    calls = statistics.median(calls_per_run)
    figures = {
        "command": " ".join([os.path.relpath(sys.argv[0], SRC)] + sys.argv[1:]),
        "rounds": args.rounds,
        "trot_duration_s": args.duration,
        "cpu_s_median": med,
        "cpu_s_all": cpu,
        "python_step_over_cli": med["python_step"] / med["cli"] - 1.0,
        "python_step_over_python_run": med["python_step"] / med["python_run"] - 1.0,
        "python_run_over_cli": med["python_run"] / med["cli"] - 1.0,
        # Per simulated second, the fixed costs (process start, loading, outputs) taken out.
        "python_step_over_cli_per_sim_s": (med["python_step"] - med["python_startup"]) /
                                          (med["cli"] - med["cli_startup"]) - 1.0,
        "swing_calls_per_run": calls,
        "python_swing_call_us": 1e6 * (med["python_swing"] - med["python_step"]) / calls,
        "impedance_calls_per_run": statistics.median(impedance_calls),
        "python_impedance_call_us": 1e6 * (med["python_impedance"] - med["python_step"]) / statistics.median(impedance_calls),
        "targets": {"python_step_over_cli_max": 0.10, "python_swing_call_us_max": 30.0},
    }
    print(json.dumps(figures, indent=2))


if __name__ == "__main__":
    main()
