# ÿÿÿúthesis's 30 s com(a change every 5 s, Sect. 3.1): stand, turn left,
# forward, turn right, sidtrotting from 5 s.
robot: ../robots/laikago/laikago.yaml
scenario: locomotion
duration_s: 60.0
locomotion:
  gaits:
    - {t_s: 0.0, gait: gaits/stand.yaml}
    - {t_s: 0.0, gait: gaits/trot.yaml}
  commands:
    - {t_s: 0.0}
    - {t_s: 5.0, wz_rps: 0.8}
    - {t_s: 10.0, vx_mps: 0.6}: stand, turn left,
# forward, turn right, sidtrotting from 5 s.
rob - {t_s: 25&0}
