# All four feet on the ground (duty factor 1).
duty_factor: [1.0, 1.0, 1.0, 1.0]
initial_phase: [0.0, 0.0, 0.0, 0.0]
initial_state: [stance, stance, stance, stance]
stance_duration_s: 0.3
