# Trot at 0.3 m/s up a flight of 5 stairs, 5 cm risers and 30 cm treads, the first riser 1 m ahead.
robot: ../robots/laikago/laikago.yaml
scenario: locomotion
duration_s: 15.0
terrain:
  type: stairs
  stairs_x_m: 1.0
  riser_m: 0.05
  tread_m: 0.3
  stairs_count: 5
locomotion:
  gaits:
    - {t_s: 0.0, gait: gaits/stand.yaml}
    - {t_s: 1.0, gait: gaits/trot.yaml}
  commands:
    - {t_s: 0.0}
    - {t_s: 1.0, vx_mps: 0.3}
