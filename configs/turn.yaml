# Stand for 1 s, then trot in place turning at 0.8 rad/s.
robot: ../robots/laikago/laikago.yaml
scenario: locomotion
duration_s: 10.0
locomotion:
  gaits:
    - {t_s: 0.0, gait: gaits/stand.yaml}
    - {t_s: 1.0, gait: gaits/trot.yaml}
  commands:
    - {t_s: 0.0}
    - {t_s: 1.0, wz_rps: 0.8}
