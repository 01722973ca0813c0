# Trot at 0.3 m/s for 10 s over a seeded random height field, 3 cm peak to valley (Fig. 3.9):
# smoothed noise of 0.6 m wavelength, blended into the flat start disc over 0.5 m (sim/terrain.h).
robot: ../robots/laikago/laikago.yaml
scenario: locomotion
duration_s: 10.0
seed: 1
terrain:
  type: heightfield
  amplitude_m: 0.03
  spacing_m: 0.1
  size_m: 12.0
  flat_radius_m: 0.6
  ramp_m: 0.5
  wavelength_m: 0.6
locomotion:
  gaits:
    - {t_s: 0.0, gait: gaits/stand.yaml}
    - {t_s: 1.0, gait: gaits/trot.yaml}
  commands:
    - {t_s: 0.0}
    - {t_s: 1.0, vx_mps: 0.3}
