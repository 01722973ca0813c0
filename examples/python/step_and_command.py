#!/usr/bin/env python3
"""Stepping, commanding and reading a simulation from Python, cell by cell as in a notebook.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/step_and_command.py
"""
import os

import numpy as np

import quadsim

SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# %% A trot config, 4 s, writing nothing (out=None).
sim = quadsim.Simulation(os.path.join(SOURCE_DIR, "configs", "trot.yaml"), set={"duration_s": 4, "locomotion.plots": False})
print(sim.describe())
print("dt", sim.timestep, "s; robot", sim.robot.name, f"{sim.robot.total_mass:.2f} kg,", sim.robot.joint_names[:3], "...")

# %% Stand for 1 s (the config's first gait), then look at the state: numpy arrays.
sim.run_until(1.0)
s = sim.state
print(f"t = {s.t:.3f} s, base at {np.round(s.base_position, 3)}, contacts {s.contacts}, "
      f"vertical foot forces {np.round(s.foot_forces[:, 2], 1)} N (sum {s.foot_forces[:, 2].sum():.1f}, "
      f"m g = {sim.robot.total_mass * 9.81:.1f})")

# %% Trot forward at 0.6 m/s turning at 0.3 rad/s; step 1 s, 1 ms at a time, logging the speed every 0.25 s.
sim.set_command(vx=0.6, wz=0.3, gait="trot")
print("command:", sim.command)
for i in range(1000):
    sim.step()
    if (i + 1) % 250 == 0:
        st = sim.state
        print(f"t = {st.t:.2f} s  vx = {st.base_velocity[0]:+.3f} m/s  wz = {st.base_angular_velocity[2]:+.3f} rad/s")

# %% A push sideways, then stop and stand.
sim.apply_push(force=(0.0, 60.0, 0.0), duration=0.1)
sim.run_until(3.0)
sim.set_command(vx=0.0, wz=0.0)
sim.run_until(sim.duration)
print("stop reason:", sim.stop_reason)

# %% The summary: the figures of summary.json.
summary = sim.finish()
print({k: summary[k] for k in ("sim_time_s", "fell", "yaw_change_rad", "final_position_m")})
