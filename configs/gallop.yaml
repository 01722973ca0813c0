# Stand for 1 s, then gallop at vx 0.3 m/s. Thesis Table 3.2: front pair (FR+FL) and rear pair (RR+RL) alternate.
robot: ../robots/laikago/laikago.yaml
scenario: locomotion
duration_s: 10.0
locomotion:
  gaits:
    - {t_s: 0.0, gait: gaits/stand.yaml}
    - {t_s: 1.0, gait: gaits/gallop.yaml}
  commands:
    - {t_s: 0.0, vx_mps: 0.0}
    - {t_s: 1.0, vx_mps: 0.3}
