# Thesis Table 3.2: right legs (FR+RR) and left legs (FL+RL) alternate.
duty_factor: [0.6, 0.6, 0.6, 0.6]
initial_phase: [0.9, 0.0, 0.9, 0.0]
initial_state: [swing, stance, swing, stance]
stance_duration_s: 0.3
