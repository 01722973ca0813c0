# Trot at 0.3 m/s up a 10 degree slope that starts 1 m ahead and rises over 2 m of x (0.35 m), then flat.
robot: ../robots/laikago/laikago.yaml
scenario: locomotion
duration_s: 15.0
terrain:
  type: slope
  slope_x_m: 1.0
  slope_angle_deg: 10.0
  slope_length_m: 2.0
locomotion:
  gaits:
    - {t_s: 0.0, gait: gaits/stand.yaml}
    - {t_s: 1.0, gait: gaits/trot.yaml}
  commands:
    - {t_s: 0.0}
    - {t_s: 1.0, vx_mps: 0.3}
