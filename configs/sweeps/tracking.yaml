# The tracking table of docs/design/locomotion.md: each gait at 0.3-1.5 m/s, 15 s (stand 1 s,
# then the gait), vx over the last 5 s and the touch-downs over the whole run
# (scripts/regenerate_figures.py --only tracking runs this and writes the table).
base: ../trot.yaml
set:
  - duration_s=15
  - locomotion.plots=false
axes:
  - key: locomotion.gaits[1].gait
    values: [gaits/trot.yaml, gaits/pace.yaml, gaits/walk.yaml, gaits/bound.yaml, gaits/pronk.yaml, gaits/gallop.yaml]
  - key: locomotion.commands[1].vx_mps
    values: [0.3, 0.5, 1.0, 1.5]
metrics: [fell, vx_mean_mps, vx_cmd_mps, early_contacts, lost_contacts, touchdown_error_ms_mean, touchdown_error_ms_max]
success: "fell == false"
plots: {metric: vx_mean_mps}
timeout_s: 600
