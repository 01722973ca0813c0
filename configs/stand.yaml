# The Laikago is dropped from 0.48 m and stands with joint PD to its standing pose.
robot: ../robots/laikago/laikago.yaml
scenario: stand
duration_s: 10.0
seed: 0
physics:
  dt_s: 0.001
  solver_iterations: 30
initial:
  base_height_m: 0.48
stand:
  kp_Nm_per_rad: [220.0, 220.0, 220.0]   # thesis Table 3.1
  kd_Nms_per_rad: [1.0, 2.0, 2.0]
log:
  rate_hz: 100.0
evaluation:
  settle_s: 1.0
  min_base_height_m: 0.2
  max_tilt_rad: 0.8
