# Bound: front pair and rear pair alternate, half a cycle apart.
duty_factor: [0.6, 0.6, 0.6, 0.6]
initial_phase: [0.5, 0.5, 0.0, 0.0]
initial_state: [stance, stance, stance, stance]
stance_duration_s: 0.3
