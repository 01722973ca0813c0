# A 0.1 s lateral push on a trot at 0.5 m/s: force 50-500 N in either direction (the
# sign: + pushes to the robot's left) x the push's phase within the 0.5 s trot cycle
# (t = 5.0, 5.125, 5.25, 5.375 s: phases 0, 1/4, 1/2, 3/4): which pushes it survives.
base: ../push.yaml
set:
  - duration_s=8                # 3 s after the push to recover or fall
  - locomotion.plots=false
axes:
  - key: locomotion.pushes[0].force_N[1]
    values: [-500, -410, -320, -230, -140, -50, 50, 140, 230, 320, 410, 500]
  - key: locomotion.pushes[0].t_s
    values: [5.0, 5.125, 5.25, 5.375]
metrics: [fell, fell_at_s, max_tilt_rad, vx_mean_mps, final_position_m]
success: "fell == false"
plots: {metric: max_tilt_rad}
timeout_s: 300
