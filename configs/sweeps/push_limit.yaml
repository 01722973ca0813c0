# The documented push limit (README, docs/design/locomotion.md): a 0.1 s lateral push on the trot
# at 0.5 m/s (configs/push.yaml), force 250-550 N in 25 N steps to either side (+ pushes to
# the robot's left) x the push's start at 10 phases of the 0.5 s trot cycle (t = 5.00-5.45 s).
# The limit per direction is the worst case over the phase: the largest force at which the
# robot survives at every phase, and at every smaller force of the grid: survival is not
# monotone in the force (a push that falls at 325 N can pass at 350 N), so the grid starts
# below the limit (measured at 8002a4c: 200-275 N pass at every phase both ways).
# scripts/regenerate_figures.py --only push_limit runs this and writes the tables.
base: ../push.yaml
set:
  - locomotion.plots=false      # the base's 10 s: 4.5-5 s after the push (a fall can come 2 s after it)
axes:
  - key: locomotion.pushes[0].force_N[1]
    values: [-550, -525, -500, -475, -450, -425, -400, -375, -350, -325, -300, -275, -250,
             250, 275, 300, 325, 350, 375, 400, 425, 450, 475, 500, 525, 550]
  - key: locomotion.pushes[0].t_s
    values: [5.0, 5.05, 5.1, 5.15, 5.2, 5.25, 5.3, 5.35, 5.4, 5.45]
metrics: [fell, fell_at_s, max_tilt_rad]
success: "fell == false"
plots: {metric: max_tilt_rad}
timeout_s: 300
