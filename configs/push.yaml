# Trot at 0.5 m/s and take a 100 N lateral push of 0.1 s at t = 5 s (Figs. 3.3, 3.5).
robot: ../robots/laikago/laikago.yaml
scenario: locomotion
duration_s: 10.0
locomotion:
  gaits:
    - {t_s: 0.0, gait: gaits/stand.yaml}
    - {t_s: 1.0, gait: gaits/trot.yaml}
  commands:
    - {t_s: 0.0}
    - {t_s: 1.0, vx_mps: 0.5}
  pushes:
    - {t_s: 5.0, duration_s: 0.1, force_N: [0.0, 100.0, 0.0], point_B_m: [0.0, 0.0, 0.0]}
