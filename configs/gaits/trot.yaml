# Thesis Table 3.2: diagonal pairs (FR+RL, FL+RR) alternate.
duty_factor: [0.6, 0.6, 0.6, 0.6]
initial_phase: [0.9, 0.0, 0.0, 0.9]
initial_state: [swing, stance, stance, swing]
stance_duration_s: 0.3
