# Trot at 0.3-1.5 m/s for 12 s over rough.yaml's height field (3 cm peak to valley), 3 seeds:
# the faster runs walk off the 12 m patch at x = 6 m onto the flat ground beyond it, which
# before issue 22 was missing (every run at 1.2 m/s and above fell there).
# quadsim sweep configs/sweeps/rough_speed.yaml   (docs/design/locomotion.md shows its figures)
base: ../rough.yaml
set:
  - duration_s=12
  - locomotion.plots=false
axes:
  - key: locomotion.commands[1].vx_mps
    values: [0.3, 0.6, 0.9, 1.2, 1.5]
seeds: 3
metrics: [vx_mean_mps, vx_cmd_mps, fell, max_tilt_rad, lost_contacts, late_touchdowns, touchdowns]
success: "fell == false"
timeout_s: 300
