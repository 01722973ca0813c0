# Thesis Table 3.2: all four legs together.
duty_factor: [0.8, 0.8, 0.8, 0.8]
initial_phase: [0.9, 0.9, 0.9, 0.9]
initial_state: [swing, swing, swing, swing]
stance_duration_s: 0.3
