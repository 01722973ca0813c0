#!/usr/bin/python3
"""Plots of a swing_leg run, matching thesis Figs. 3.17-3.26 and 3.28.

Usage: /usr/bin/python3 scripts/plot_swing_leg.py OUT_DIR [--title TEXT] [--stats-from-s S]

Reads OUT_DIR/log.csv (written by `quadsim run configs/swing_leg*.yaml`) and
writes into OUT_DIR, each as .png and .svg:
  fig3_17_q_ref           reference joint angles
  fig3_18_qd_ref          reference joint rates
  fig3_20_q1 .. fig3_22_q3     each joint angle vs its reference, residual below
  fig3_23_qd1 .. fig3_25_qd3   each joint rate vs its reference, residual below
                               (also Fig. 3.19 when the law is jacobian_transpose, law (i))
  fig3_26_torques         motor torques
  fig3_28_foot_path_xz    foot path in the X-Z plane of frame 0 vs the reference circle
  foot_error              foot error over time, against the thesis's ~1 cm
Legends are placed off the data and titles fitted (figure_tools.py).
Exit codes: 0 ok, 2 bad input (no or malformed log), 3 matplotlib missing.
Run with Debian's /usr/bin/python3 (python3-matplotlib); a pyenv python3 may lack it.
"""
import argparse
import csv
import os
import pathlib
import sys

EXIT_BAD_INPUT = 2
EXIT_NO_MATPLOTLIB = 3
JOINTS = [("abduction", "horizontal hip (abduction)"), ("hip", "vertical hip (pitch)"), ("knee", "knee")]
THESIS_ERROR_M = 0.01  # Fig. 3.28: "around 1 cm"
ERROR_FLOOR_M = 1e-7  # 0.1 um: far below any error worth seeing, keeps the log axis readable
LAW_I = "jacobian_transpose"  # swing_leg.controller of law (i), ref. [6], whose divergence is Fig. 3.19


def read_log(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise SystemExit(f"plot_swing_leg.py: {path}: cannot read ({e.strerror})") from None
    if len(rows) < 2:
        raise SystemExit(f"plot_swing_leg.py: {path}: no data rows")
    header = rows[0]
    cols = {name: [] for name in header}
    for line_no, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise SystemExit(f"plot_swing_leg.py: {path}: line {line_no} has {len(row)} values, expected {len(header)}")
        for name, value in zip(header, row):
            cols[name].append(float(value))
    return cols


def read_law(out_dir):
    """swing_leg.controller from config.resolved.yaml ("" when absent): the line under swing_leg:."""
    path = os.path.join(out_dir, "config.resolved.yaml")
    if not os.path.exists(path):
        return ""
    section = None
    with open(path) as f:
        for line in f:
            if line and not line[0].isspace() and line.rstrip().endswith(":"):
                section = line.strip()[:-1]
            elif section == "swing_leg" and line.strip().startswith("controller:"):
                return line.split(":", 1)[1].split("#")[0].strip().strip('"')
    return ""


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir")
    parser.add_argument("--title", default="")
    parser.add_argument("--stats-from-s", type=float, default=0.0, help="error statistics start here (after the first cycle)")
    args = parser.parse_args(argv)
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np
        sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
        import figure_tools as ft
    except ImportError:
        print("plot_swing_leg.py: matplotlib is missing (apt-get install python3-matplotlib; "
              "use /usr/bin/python3)", file=sys.stderr)
        return EXIT_NO_MATPLOTLIB

    log_path = os.path.join(args.out_dir, "log.csv")
    try:
        c = read_log(log_path)
    except SystemExit as e:
        print(e, file=sys.stderr)
        return EXIT_BAD_INPUT
    t = c["time_s"]
    title = args.title

    law_i = read_law(args.out_dir) == LAW_I
    tt = np.asarray(t)

    def save(fig, name, caption):
        ft.fit_title(fig, [caption, title], fontsize=9)
        ft.save(fig, args.out_dir, name)

    def series(name, ylabel, caption, keys):
        fig, ax = plt.subplots(figsize=(7, 3.6))
        for key, label, style in keys:
            ax.plot(t, c[key], style, label=label, linewidth=1.2)
        ax.set_xlabel("time [s]")
        ax.set_xlim(t[0], t[-1])
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        save(fig, name, caption)

    def compare(name, quantity, unit, caption, actual_key, ref_key):
        """Real vs reference over the residual (real - reference), x shared."""
        fig = plt.figure(figsize=(7, 4.4))
        main, resid = ft.comparison_axes(fig, fig.add_gridspec(1, 1)[0])
        main.plot(t, c[actual_key], "-", label="real", linewidth=1.2)
        main.plot(t, c[ref_key], "--", label="reference", linewidth=1.2)
        main.set_ylabel(f"{quantity} [{unit}]")
        main.grid(True, alpha=0.3)
        main.legend(fontsize=8)
        ft.plot_residual(resid, tt, c[actual_key], c[ref_key], unit, "real - ref.")
        resid.set_xlabel("time [s]")
        resid.set_xlim(t[0], t[-1])
        save(fig, name, caption)

    series("fig3_17_q_ref", "angle [rad]", "Reference joint angles q_ref (cf. Fig. 3.17)",
           [(f"{j}_q_ref_rad", f"q_ref {label}", "-") for j, label in JOINTS])
    series("fig3_18_qd_ref", "rate [rad/s]", "Reference joint rates q'_ref (cf. Fig. 3.18)",
           [(f"{j}_qd_ref_rps", f"q'_ref {label}", "-") for j, label in JOINTS])
    for i, (j, label) in enumerate(JOINTS):
        compare(f"fig3_{20 + i}_q{i + 1}", f"theta_{i + 1}", "rad",
                f"theta_{i + 1}, {label}: real vs reference (cf. Fig. 3.{20 + i})", f"{j}_q_rad", f"{j}_q_ref_rad")
        # Fig. 3.19 is the divergence of law (i); only a law (i) run corresponds to it.
        also = "; Fig. 3.19, law (i)" if law_i else ""
        compare(f"fig3_{23 + i}_qd{i + 1}", f"theta'_{i + 1}", "rad/s",
                f"theta'_{i + 1}, {label}: real vs reference (cf. Fig. 3.{23 + i}{also})", f"{j}_qd_rps",
                f"{j}_qd_ref_rps")
    series("fig3_26_torques", "torque [N m]", "Motor torques (cf. Fig. 3.26)",
           [(f"{j}_tau_Nm", label, "-") for j, label in JOINTS])

    fig, ax = plt.subplots(figsize=(5.6, 5.6))
    ax.plot(c["foot_ref_x_m"], c["foot_ref_z_m"], "--", color="tab:orange", label="reference", linewidth=1.2)
    ax.plot(c["foot_x_m"], c["foot_z_m"], "-", color="tab:blue", label="real", linewidth=1.0)
    ax.plot(c["foot_x_m"][:1], c["foot_z_m"][:1], "o", color="tab:blue", label="start")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x0 [m]")
    ax.set_ylabel("z0 [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    err = c["foot_error_m"]
    late = [e for tt, e in zip(t, err) if tt >= args.stats_from_s]
    late_text = f"{max(late) * 1000:.3g} mm after t = {args.stats_from_s:g} s, " if late else ""
    save(fig, "fig3_28_foot_path_xz",
         f"Foot path in X-Z of frame 0 vs reference (cf. Fig. 3.28); max error {late_text}{max(err) * 1000:.3g} mm overall")

    fig, ax = plt.subplots(figsize=(7, 3.6))
    # The first samples start on the path (error ~0); the log axis starts at ERROR_FLOOR_M instead.
    floor = ERROR_FLOOR_M
    ax.semilogy(t, [max(e, floor) for e in err], "-", label="foot error |p - p_ref|", linewidth=1.0)
    ax.axhline(THESIS_ERROR_M, color="tab:red", linestyle=":", label="thesis, Fig. 3.28 (~1 cm)")
    ax.set_xlabel("time [s]")
    ax.set_xlim(t[0], t[-1])
    ax.set_ylabel("foot error [m]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, "foot_error", "Foot tracking error")
    return 0


if __name__ == "__main__":
    sys.exit(main())
