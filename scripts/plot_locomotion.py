#!/usr/bin/python3
"""Plots of a locomotion run (thesis Figs. 3.1-3.7) from its log.csv.

Usage: /usr/bin/python3 scripts/plot_locomotion.py OUT_DIR [--title TITLE]

Writes into OUT_DIR, each as .png and .svg:
  com_height             base height vs desired, residual below (Fig. 3.2; Fig. 3.3
                         when the run has a push)
  com_vertical_velocity  base vertical velocity vs desired 0 (Fig. 3.4; Fig. 3.5 with a push)
  joint_angles_FR        FR joint angles vs the swing reference, residuals (Fig. 3.6)
  motor_torques_FR       FR motor torques (Fig. 3.7)
  gait_diagram           actual contacts per leg over the scheduled ones (cf. Fig. 3.1)
  velocity               base velocity in the heading frame vs the command, residuals
  mpc_forces             per leg the MPC's vertical force vs the simulated ground
                         force with their difference below, and the Ipopt
                         iterations of each MPC solve
Every time axis marks the gait changes, command changes and pushes of
OUT_DIR/config.resolved.yaml; legends are placed off the data (figure_tools.py).
Exits 3 when matplotlib is missing (Debian: python3-matplotlib).
"""
import argparse
import csv
import pathlib
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    import numpy as np
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
    import figure_tools as ft
except ImportError:
    sys.exit(3)

LEGS = ["FR", "FL", "RR", "RL"]
JOINTS = ["abduction", "hip", "knee"]


def load(path):
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = [[float(x) for x in r] for r in reader if r]
    data = np.array(rows) if rows else np.zeros((0, len(header)))
    return {name: data[:, i] for i, name in enumerate(header)}


def step_spans(t, on):
    """(start, width) of every run of True in on, for broken_barh."""
    edges = np.flatnonzero(np.diff(np.concatenate(([0], on.astype(int), [0]))))
    return [(t[a], (t[b - 1] if b - 1 < len(t) else t[-1]) - t[a]) for a, b in zip(edges[::2], edges[1::2])]


class Figures:
    """Common finishing of every plot: events, time label, grid, title, save."""

    def __init__(self, out, title, events, t):
        self.out, self.title, self.events, self.t = out, title, events, t

    def finish(self, fig, axes, stem, caption):
        axes = list(axes)
        for ax in axes:
            ax.grid(True, alpha=0.3)
        axes[-1].set_xlabel("time [s]")
        if len(self.t):
            axes[-1].set_xlim(self.t[0], self.t[-1])
        ft.mark_events(axes, self.events, self.t[-1] if len(self.t) else None)
        ft.fit_title(fig, [caption, self.title])
        ft.save(fig, self.out, stem)

    def comparison(self, stem, caption, rows, figsize):
        """Rows of (ylabel, unit, [(series, style, label)], reference index or None): each row with
        a reference gets a residual panel (first series - reference) under it, x shared."""
        fig = plt.figure(figsize=figsize)
        gs = fig.add_gridspec(len(rows), 1)
        axes, share = [], None
        for slot, (ylabel, unit, series, ref) in zip(gs, rows):
            if ref is None:
                main = fig.add_subplot(slot, sharex=share)
                resid = None
            else:
                main, resid = ft.comparison_axes(fig, slot, share)
            share = share or main
            for y, style, label in series:
                main.plot(self.t, y, style, lw=0.9, label=label)
            main.set_ylabel(f"{ylabel} [{unit}]")
            axes.append(main)
            if resid is not None:
                ft.plot_residual(resid, self.t, series[0][0], series[ref][0], unit)
                axes.append(resid)
        for ax in axes[:-1]:
            ax.tick_params(labelbottom=False)
        axes[0].legend(fontsize=8)
        self.finish(fig, axes, stem, caption)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out_dir", type=pathlib.Path)
    parser.add_argument("--title", default="")
    args = parser.parse_args(argv)
    d = load(args.out_dir / "log.csv")
    t = d["time_s"]
    events = ft.read_events(args.out_dir)
    # The thesis shows the disturbance case as its own figures (3.3, 3.5); a run with a push is that case.
    pushed = ft.has_push(events)
    figs = Figures(args.out_dir, args.title, events, t)

    figs.comparison("com_height", f"COM height, actual vs desired (Fig. {'3.3' if pushed else '3.2'})",
                    [("COM height", "m", [(d["base_z_m"], "-", "actual"), (d["height_ref_m"], "--", "desired")], 1)],
                    (8, 4.2))
    figs.comparison("com_vertical_velocity",
                    f"COM vertical velocity, actual vs desired 0 (Fig. {'3.5' if pushed else '3.4'})",
                    [("COM vertical velocity", "m/s", [(d["base_vz_mps"], "-", "actual"),
                                                        (np.zeros_like(t), "--", "desired")], None)], (8, 3.6))

    swing = d["FR_stance_bool"] < 0.5
    rows = []
    for j in JOINTS:
        ref = np.where(swing, d[f"FR_{j}_q_ref_rad"], np.nan)
        rows.append((f"FR {j}", "rad", [(d[f"FR_{j}_q_rad"], "-", "actual"), (ref, "--", "swing reference")], 1))
    figs.comparison("joint_angles_FR", "FR joint angles vs the swing reference (Fig. 3.6)", rows, (8, 8.5))

    figs.comparison("motor_torques_FR", "FR motor torques (Fig. 3.7)",
                    [("FR torque", "N m", [(d[f"FR_{j}_tau_Nm"], "-", j) for j in JOINTS], None)], (8, 3.6))

    fig, ax = plt.subplots(figsize=(9, 3.0))
    for i, leg in enumerate(LEGS):
        y = len(LEGS) - 1 - i
        for key, height, colour, label in [(f"{leg}_scheduled_stance_bool", 0.8, "#c6dbef", "scheduled stance"),
                                           (f"{leg}_contact_bool", 0.45, "#08519c", "actual contact")]:
            ax.broken_barh(step_spans(t, d[key] > 0.5), (y - height / 2, height), facecolors=colour,
                           label=label if i == 0 else None)
    ax.set_yticks(range(len(LEGS)))
    ax.set_yticklabels(list(reversed(LEGS)))
    ax.set_ylabel("leg")
    ax.legend(fontsize=8)
    figs.finish(fig, [ax], "gait_diagram", "Gait diagram: contacts per leg (cf. Fig. 3.1)")

    yaw = d["base_yaw_rad"]
    vx_h = np.cos(yaw) * d["base_vx_mps"] + np.sin(yaw) * d["base_vy_mps"]
    vy_h = -np.sin(yaw) * d["base_vx_mps"] + np.cos(yaw) * d["base_vy_mps"]
    rows = [(name, unit, [(actual, "-", "actual"), (cmd, "--", "command")], 1)
            for name, unit, actual, cmd in [("vx", "m/s", vx_h, d["cmd_vx_mps"]), ("vy", "m/s", vy_h, d["cmd_vy_mps"]),
                                            ("yaw rate", "rad/s", d["base_wz_rps"], d["cmd_wz_rps"])]]
    figs.comparison("velocity", "Base velocity (heading frame) vs command", rows, (8, 8.5))

    # Per leg a force panel over its residual, legs in a 2 x 2 grid, the Ipopt iterations below.
    fig = plt.figure(figsize=(11, 8.5))
    gs = fig.add_gridspec(3, 2, height_ratios=[1, 1, 0.55])
    axes, share = [], None
    for slot, leg in zip([gs[0, 0], gs[0, 1], gs[1, 0], gs[1, 1]], LEGS):
        main, resid = ft.comparison_axes(fig, slot, share)
        share = share or main
        main.plot(t, d[f"{leg}_fz_N"], lw=0.8, label="ground force (Bullet)")
        main.plot(t, d[f"{leg}_f_mpc_z_N"], "--", lw=0.8, label="MPC plan")
        main.set_ylabel(f"{leg} fz [N]")
        ft.plot_residual(resid, t, d[f"{leg}_fz_N"], d[f"{leg}_f_mpc_z_N"], "N", "ground - plan")
        resid.tick_params(labelbottom=False)
        axes += [main, resid]
    it = fig.add_subplot(gs[2, :], sharex=share)
    # A row covers every step since the previous one: its solves and their iterations summed.
    solves = d.get("mpc_solves_count", (d["mpc_iterations_count"] > 0).astype(float))
    solved = solves > 0
    it.plot(t[solved], d["mpc_iterations_count"][solved] / solves[solved], ".", ms=3, label="Ipopt iterations per solve")
    it.set_ylabel("Ipopt iterations [count]")
    it.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
    # The legend on the right column's top panel: if it goes outside, it takes the right margin, not the gap.
    axes[2].legend(fontsize=8)
    figs.finish(fig, axes + [it], "mpc_forces", "MPC: vertical foot forces, plan vs ground, and Ipopt iterations")


if __name__ == "__main__":
    main()
