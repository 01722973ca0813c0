# What breaks first on a robot that could be real: the trot at 0.5 m/s of
# configs/realistic.yaml (BMI088 IMU, 14-bit encoders, threshold contact
# sensors, the kalman estimator, the robot's data-sheet motors) against
#   - the gyroscope's white noise: the BMI088's 2.44e-4 rad/s/sqrt(Hz), and 10x, 30x and 100x it;
#   - the control latency between the controller and the motors: 2 (realistic.yaml's) to 11 ms;
#   - the motors' torque limit (their current limit): the Laikago's data sheet
#     (18.954 N m abduction, 40 N m hip and knee), then 75 %, 50 % and 35 % of it.
# 10 s runs; walks: no fall and the mean vx of the last 5 s within 5 % of the command.
# docs/design/estimation.md's "Robustness" section has the figures.
base: ../realistic.yaml
set:
  - duration_s=10
  - locomotion.evaluation_window_s=5
  - locomotion.plots=false
axes:
  - key: sensors.imu.gyroscope.noise_density_rps_per_sqrt_hz
    values: [2.44e-4, 2.44e-3, 7.32e-3, 2.44e-2]
  - key: actuators.latency_s
    values: [0.002, 0.005, 0.008, 0.011]
  - key: actuators.torque_limit_Nm
    values: [[18.954, 40, 40], [14.2, 30, 30], [9.48, 20, 20], [6.63, 14, 14]]
metrics: [fell, vx_mean_mps, vx_rms_error_mps, estimator_velocity_rms_error_mps, estimator_height_rms_error_m]
success: "fell == false and abs(vx_mean_mps - 0.5) <= 0.025"
timeout_s: 300
