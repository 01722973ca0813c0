# The six gaits x commanded forward speed 0.2-1.6 m/s x 3 seeds, with state-estimation
# noise (the seed draws it): how well each gait tracks speed, and where it falls.
# quadsim sweep configs/sweeps/speed_gaits.yaml   (docs/guides/sweeps.md shows its figures)
base: ../trot.yaml
set:
  - duration_s=8                # stand 1 s, gait from 1 s; statistics over the last 5 s
  - locomotion.plots=false      # per-point plots are not needed for the study
  - estimation.velocity_noise_mps=0.02
  - estimation.orientation_noise_rad=0.005
  - estimation.joint_angle_noise_rad=0.001
axes:
  - key: locomotion.commands[1].vx_mps
    range: {from: 0.2, to: 1.6, count: 8}
  - key: locomotion.gaits[1].gait
    values: [gaits/trot.yaml, gaits/pace.yaml, gaits/walk.yaml, gaits/bound.yaml, gaits/pronk.yaml, gaits/gallop.yaml]
seeds: 3
metrics: [vx_mean_mps, vx_cmd_mps, vx_rms_error_mps, fell, max_tilt_rad, base_height_mean_m]
success: "fell == false and abs(vx_mean_mps - vx_cmd_mps) < 0.1"
plots: {metric: vx_rms_error_mps}
timeout_s: 300
