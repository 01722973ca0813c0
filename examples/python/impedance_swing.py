#!/usr/bin/env python3
"""A Cartesian impedance swing law, in Python, on the trotting Laikago at 0.5 m/s.

For each leg in swing, every physics step (1 kHz):

    tau = J(q)^T (Kp (p_ref - p) + Kd (v_ref - v)) + M(q) qdd_ref + g(q)

with p = foot_position(q) and v = J(q) qd the foot relative to the hip in hip-frame axes (the
reference's velocity is relative to the moving hip frame too), M and g the leg's mass matrix and
gravity torques from sim.robot (the exact leg model the built-in controllers use), g taken with
the reference's gravity_hip so that it holds on a tilted base. The feedforward M(q) qdd_ref is the
reference's own acceleration in joint space (J^-1 (a_ref - J' qd) from its inverse kinematics),
so no Jacobian is inverted here, near full stretch included. The gait scheduler, the stance MPC
and the contact logic stay the built-in ones.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/impedance_swing.py [--duration 10] [--out DIR]
"""
import argparse
import os
import sys

import numpy as np

import quadsim

# Thesis Table 3.4's Cartesian gains (controllers/swing/swing_controller.h), per hip-frame axis x y z.
KP_N_PER_M = np.array([2000.0, 2000.0, 2000.0])
KD_NS_PER_M = np.array([50.0, 50.0, 50.0])
JOINTS_PER_LEG = 3

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.dirname(os.path.dirname(HERE))
TROT_CONFIG = os.path.join(SOURCE_DIR, "configs", "trot.yaml")
COMMAND_VX_MPS = 0.5


def impedance_swing(robot, kp=KP_N_PER_M, kd=KD_NS_PER_M, feedforward=True):
    """A swing_controller f(leg, phase, reference, state) -> 3 torques for the robot's legs."""
    legs = robot.legs

    def swing(leg, phase, reference, state):
        model = legs[leg]
        j0 = JOINTS_PER_LEG * leg
        q = state.q[j0:j0 + JOINTS_PER_LEG]
        qd = state.qd[j0:j0 + JOINTS_PER_LEG]
        J = model.jacobian(q)
        p = model.foot_position(q)
        v = J @ qd
        force = kp * (reference.position - p) + kd * (reference.velocity - v)
        tau = J.T @ force + model.gravity(q, reference.gravity_hip)
        if feedforward:
            tau += model.mass_matrix(q) @ reference.qdd
        return tau

    return swing


def make_simulation(duration_s=10.0, out=None, vx=COMMAND_VX_MPS, **law):
    """The trot config with the impedance swing law in place of the built-in one."""
    settings = {"duration_s": duration_s, "locomotion.plots": False}
    holder = {}
    sim = quadsim.Simulation(TROT_CONFIG, set=settings, out=out,
                             swing_controller=lambda *a: holder["law"](*a))
    holder["law"] = impedance_swing(sim.robot, **law)
    # The config stands 1 s, then commands vx (configs/trot.yaml's commands); a different speed is commanded
    # when the trot begins.
    if vx != COMMAND_VX_MPS:
        sim.run_until(1.0)
        sim.set_command(vx=vx)
    return sim


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=10.0, help="simulated seconds (default 10)")
    parser.add_argument("--out", default=None, help="an out directory (log.csv, summary.json); default: none")
    args = parser.parse_args(argv)
    sim = make_simulation(args.duration, args.out)
    summary = sim.run()
    figures = {k: summary[k] for k in ("vx_cmd_mps", "vx_mean_mps", "vx_rms_error_mps", "fell", "evaluation_from_s",
                                       "base_height_mean_m", "max_tilt_rad", "touchdowns", "late_touchdowns",
                                       "early_contacts", "controller")}
    for k, v in figures.items():
        print(f"{k:>20}: {v}")
    walked = not summary["fell"] and summary["vx_mean_mps"] is not None and \
        abs(summary["vx_mean_mps"] - summary["vx_cmd_mps"]) <= 0.05 * abs(summary["vx_cmd_mps"])
    print("walked: mean vx within 5 % of the command, no fall" if walked else "did NOT walk as commanded")
    return 0 if walked else 1


if __name__ == "__main__":
    sys.exit(main())
