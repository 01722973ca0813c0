# The robot is dropped from its nominal drop height and stands with joint PD to its
# standing pose (the robot YAML's nominal gains; the Laikago's are thesis Table 3.1).
robot: ../robots/laikago/laikago.yaml
scenario: stand
duration_s: 10.0
seed: 0
physics:
  dt_s: 0.001
  solver_iterations: 30
log:
  rate_hz: 100.0
evaluation:
  settle_s: 1.0
  min_base_height_m: 0.2
  max_tilt_rad: 0.8
