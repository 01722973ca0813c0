# Law (i) as the thesis applied it (Fig. 3.19): J^T times joint errors, printed sign; it diverges within 0.1 s.
scenario: swing_leg
duration_s: 5.0          # five circles; statistics after the first
physics:
  dt_s: 0.001            # 1 kHz control, RK4 plant step
log:
  rate_hz: 1000.0
swing_leg:
  plant: analytic
  inertia: isotropic     # eq. 2.35; the appendix model is exact for it
  controller_dynamics: appendix
  controller: jacobian_transpose
  feedback_sign: printed   # Fig. 3.19: tau = J^T (-Kp e - Kd e') + FFT
  jacobian_transpose:
    error_space: joint     # joint errors through J^T, as printed; cartesian is ref. [6]'s form
  reference:
    radius_m: 0.025
    period_s: 1.0
    centre_m: [0.0, 0.0, -0.40]   # knee bent 1.29 rad, hip pitch -0.64 rad: far from the straight knee
    start_angle_rad: -1.5707963267948966
    knee_branch: backward
  gains:                 # Table 3.4
    kp_per_s2: [400.0, 700.0, 350.0]
    kd_per_s: [180.0, 190.0, 250.0]
  torque_limit_Nm: [5.0, 5.0, 5.0]   # 2.5x the largest static gravity torque (1.96 N m, leg horizontal)
  plots: true
