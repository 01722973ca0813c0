# Stand for 1 s, then pronk at vx 0.3 m/s. Thesis Table 3.2: all four legs together.
robot: ../robots/laikago/laikago.yaml
scenario: locomotion
duration_s: 10.0
locomotion:
  gaits:
    - {t_s: 0.0, gait: gaits/stand.yaml}
    - {t_s: 1.0, gait: gaits/pronk.yaml}
  commands:
    - {t_s: 0.0, vx_mps: 0.0}
    - {t_s: 1.0, vx_mps: 0.3}
