# Stand for 1 s, then walk at vx 0.3 m/s. Walk: one leg at a time (FL, RR, RL, FR), three or four feet always down;
robot: ../robots/laikago/laikago.yaml
scenario: locomotion
duration_s: 10.0
locomotion:
  gaits:
    - {t_s: 0.0, gait: gaits/stand.yaml}
    - {t_s: 1.0, gait: gaits/walk.yaml}
  commands:
    - {t_s: 0.0, vx_mps: 0.0}
    - {t_s: 1.0, vx_mps: 0.3}
