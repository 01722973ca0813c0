# Stand for 1 s, then trot forward at 0.5 m/s (MPC stance at 40 Hz, proposed swing law).
robot: ../robots/laikago/laikago.yaml
scenario: locomotion
duration_s: 10.0
seed: 0
log:
  rate_hz: 100.0
evaluation:
  settle_s: 1.0
  min_base_height_m: 0.2
  max_tilt_rad: 0.8
locomotion:
  gaits:
    - {t_s: 0.0, gait: gaits/stand.yaml}
    - {t_s: 1.0, gait: gaits/trot.yaml}
  commands:
    - {t_s: 0.0, vx_mps: 0.0}
    - {t_s: 1.0, vx_mps: 0.5}
  evaluation_window_s: 5.0
