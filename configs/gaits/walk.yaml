# Walk: one leg at a time (FL, RR, RL, FR), three or four feet always down;
# duty 0.8 leaves short all-stance windows, which in-phase gait changes use.
duty_factor: [0.8, 0.8, 0.8, 0.8]
initial_phase: [0.25, 0.75, 0.5, 0.0]
initial_state: [stance, stance, stance, stance]
stance_duration_s: 0.3
