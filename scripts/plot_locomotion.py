#!/usr/bin/python3
"""Plots of a locomotion run (thesis Figs. 3.1-3.7) from its log.csv.

Usage: /usr/bin/python3 scripts/plot_locomotion.py OUT_DIR [--title TITLE]

Writes into OUT_DIR:
  com_height.png            base height vs desired (Figs. 3.2, 3.3)
  com_vertical_velocity.png base vertical velocity vs desired 0 (Figs. 3.4, 3.5)
  joint_angles_FR.png       FR joint angles vs the swing reference (Fig. 3.6)
  motor_torques_FR.png      FR motor torques (Fig. 3.7)
  gait_diagram.png          actual contacts per leg over the scheduled ones (Fig. 3.1)
  velocity.png              base velocity in the heading frame vs the command
  mpc_forces.png            per leg the MPC's vertical force vs the simulated ground
                            force, and the Ipopt iterations of each MPC solve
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
    import numpy as np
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


def finish(fig, ax, out, title, subtitle):
    ax.set_xlabel("time [s]")
    ax.grid(True, alpha=0.3)
    fig.suptitle(f"{subtitle}\n{title}", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out_dir", type=pathlib.Path)
    parser.add_argument("--title", default="")
    args = parser.parse_args()
    d = load(args.out_dir / "log.csv")
    t = d["time_s"]
    out = args.out_dir

    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(t, d["base_z_m"], label="actual")
    ax.plot(t, d["height_ref_m"], "--", label="desired")
    ax.set_ylabel("COM height [m]")
    ax.legend()
    finish(fig, ax, out / "com_height.png", args.title, "COM height, actual vs desired (Figs. 3.2, 3.3)")

    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(t, d["base_vz_mps"], label="actual")
    ax.plot(t, np.zeros_like(t), "--", label="desired")
    ax.set_ylabel("COM vertical velocity [m/s]")
    ax.legend()
    finish(fig, ax, out / "com_vertical_velocity.png", args.title, "COM vertical velocity (Figs. 3.4, 3.5)")

    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    swing = d["FR_stance_bool"] < 0.5
    for ax, j in zip(axes, JOINTS):
        ax.plot(t, d[f"FR_{j}_q_rad"], label="actual")
        ref = np.where(swing, d[f"FR_{j}_q_ref_rad"], np.nan)
        ax.plot(t, ref, "--", label="swing reference")
        ax.set_ylabel(f"{j} [rad]")
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="upper right")
    finish(fig, axes[-1], out / "joint_angles_FR.png", args.title, "FR joint angles vs desired (Fig. 3.6)")

    fig, ax = plt.subplots(figsize=(8, 3.5))
    for j in JOINTS:
        ax.plot(t, d[f"FR_{j}_tau_Nm"], label=j)
    ax.set_ylabel("torque [N m]")
    ax.legend()
    finish(fig, ax, out / "motor_torques_FR.png", args.title, "FR motor torques (Fig. 3.7)")

    fig, ax = plt.subplots(figsize=(9, 2.8))
    for i, leg in enumerate(LEGS):
        y = len(LEGS) - 1 - i
        for key, height, colour, label in [(f"{leg}_scheduled_stance_bool", 0.8, "#c6dbef", "scheduled stance"),
                                           (f"{leg}_contact_bool", 0.45, "#08519c", "actual contact")]:
            on = d[key] > 0.5
            edges = np.flatnonzero(np.diff(np.concatenate(([0], on.astype(int), [0]))))
            spans = [(t[a], (t[b - 1] if b - 1 < len(t) else t[-1]) - t[a]) for a, b in zip(edges[::2], edges[1::2])]
            ax.broken_barh(spans, (y - height / 2, height), facecolors=colour, label=label if i == 0 else None)
    ax.set_yticks(range(len(LEGS)))
    ax.set_yticklabels(reversed(LEGS))
    ax.legend(loc="upper right", fontsize=8)
    finish(fig, ax, out / "gait_diagram.png", args.title, "Gait diagram: contacts per leg (Fig. 3.1)")

    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    yaw = d["base_yaw_rad"]
    vx_h = np.cos(yaw) * d["base_vx_mps"] + np.sin(yaw) * d["base_vy_mps"]
    vy_h = -np.sin(yaw) * d["base_vx_mps"] + np.cos(yaw) * d["base_vy_mps"]
    for ax, actual, cmd, label in [(axes[0], vx_h, d["cmd_vx_mps"], "vx [m/s]"),
                                   (axes[1], vy_h, d["cmd_vy_mps"], "vy [m/s]"),
                                   (axes[2], d["base_wz_rps"], d["cmd_wz_rps"], "yaw rate [rad/s]")]:
        ax.plot(t, actual, label="actual")
        ax.plot(t, cmd, "--", label="command")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="upper right")
    finish(fig, axes[-1], out / "velocity.png", args.title, "Base velocity (heading frame) vs command")

    fig, axes = plt.subplots(len(LEGS) + 1, 1, figsize=(8, 9), sharex=True)
    for ax, leg in zip(axes, LEGS):
        ax.plot(t, d[f"{leg}_fz_N"], lw=0.8, label="ground force (Bullet)")
        ax.plot(t, d[f"{leg}_f_mpc_z_N"], "--", lw=0.8, label="MPC plan")
        ax.set_ylabel(f"{leg} fz [N]")
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    solved = d["mpc_iterations_count"] > 0
    axes[-1].plot(t[solved], d["mpc_iterations_count"][solved], ".", ms=3)
    axes[-1].set_ylabel("Ipopt iterations")
    finish(fig, axes[-1], out / "mpc_forces.png", args.title, "MPC: vertical foot forces and Ipopt iterations per solve")


if __name__ == "__main__":
    main()
