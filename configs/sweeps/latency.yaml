# The largest control latency at which the trot at 0.5 m/s (configs/trot.yaml) still walks:
# actuators.latency_s 0-20 ms (round(latency / 1 ms) physics steps of delay between the
# controller's command and the motors) x the ideal actuators and the motor model x the MPC
# synchronous, asynchronous with its prediction (locomotion.mpc.async_predict, default) and
# asynchronous without it (async_predict does nothing to the synchronous MPC: those pairs agree).
# Walks: no fall in the 10 s and the mean vx of the last 5 s within 5 % of 0.5 m/s.
# docs/design/estimation.md's Latency section has the table.
base: ../trot.yaml
set:
  - locomotion.plots=false
axes:
  - key: actuators.latency_s
    values: [0.0, 0.002, 0.004, 0.006, 0.008, 0.009, 0.010, 0.011, 0.012, 0.015, 0.020]
  - key: actuators.model
    values: [ideal, motor]
  - key: locomotion.mpc.async
    values: [false, true]
  - key: locomotion.mpc.async_predict
    values: [true, false]
metrics: [fell, fell_at_s, vx_mean_mps, max_tilt_rad]
success: "fell == false and abs(vx_mean_mps - 0.5) <= 0.025"
timeout_s: 300
