# Trot at 0.4 m/s down a 6 cm step 1 m ahead.
robot: ../robots/laikago/laikago.yaml
scenario: locomotion
duration_s: 8.0
terrain:
  type: step
  step_x_m: 1.0
  step_height_m: -0.06
locomotion:
  gaits:
    - {t_s: 0.0, gait: gaits/stand.yaml}
    - {t_s: 1.0, gait: gaits/trot.yaml}
  commands:
    - {t_s: 0.0}
    - {t_s: 1.0, vx_mps: 0.4}
