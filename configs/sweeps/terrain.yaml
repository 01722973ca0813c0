# A trot at 0.3 m/s over random bumps (height field, amplitude 2-10 cm, drawn from the
# seed) and onto a step up (4-20 cm at x = 1 m) x 3 seeds: success rate per terrain.
base: ../rough.yaml
set:
  - locomotion.plots=false
  - estimation.velocity_noise_mps=0.01
axes:
  - key: terrain
    values:
      - {type: heightfield, amplitude_m: 0.02}
      - {type: heightfield, amplitude_m: 0.04}
      - {type: heightfield, amplitude_m: 0.06}
      - {type: heightfield, amplitude_m: 0.08}
      - {type: heightfield, amplitude_m: 0.10}
      - {type: step, step_height_m: 0.04}
      - {type: step, step_height_m: 0.08}
      - {type: step, step_height_m: 0.12}
      - {type: step, step_height_m: 0.16}
      - {type: step, step_height_m: 0.20}
seeds: 3
metrics: [fell, fell_at_s, vx_mean_mps, max_tilt_rad, final_position_m]
success: "fell == false"
timeout_s: 300
