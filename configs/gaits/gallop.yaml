# Thesis Table 3.2: front pair (FR+FL) and rear pair (RR+RL) alternate.
duty_factor: [0.73, 0.73, 0.73, 0.73]
initial_phase: [0.9, 0.9, 0.0, 0.0]
initial_state: [swing, swing, stance, stance]
stance_duration_s: 0.3
