# Law (i) as the thesis applied it (Fig. 3.19): J^T times joint errors, printed sign; it diverges within 0.04 s.
scenario: swing_leg
duration_s: 5.0          # stops at the divergence (exit code 3)
physics:
  dt_s: 0.001            # 1 kHz control, RK4 plant step
log:
  rate_hz: 1000.0
swing_leg:
  plant: analytic
  inertia: isotropic     # eq. 2.35; the appendix model is exact for it
  controller_dynamics: appendix
  controller: jacobian_transpose
  feedback_sign: printed # Fig. 3.19: tau = J^T (-Kp (q_ref - q) - Kd (q'_ref - q')) + FFT
  feedforward: corrected # FFT of eq. 3.5 with J' q' (ERRATA 9), as in law (ii)
  jacobian_transpose:
    error_space: joint   # joint errors through J^T, as printed; cartesian is ref. [6]'s own form
    kp_N_per_rad: [400.0, 700.0, 350.0]   # the thesis gives none for law (i): Table 3.4's numbers
    kd_Ns_per_rad: [180.0, 190.0, 250.0]
    kp_N_per_m: [2000.0, 2000.0, 2000.0]  # for error_space: cartesian
    kd_Ns_per_m: [50.0, 50.0, 50.0]
  reference:
    radius_m: 0.025
    period_s: 1.0
    centre_m: [0.0, 0.0, -0.40]   # knee bent 1.29 rad, hip pitch -0.64 rad: far from the straight knee
    start_angle_rad: -1.5707963267948966
    knee_branch: backward
  torque_limit_Nm: [5.0, 5.0, 5.0]   # 2.5x the largest static gravity torque (1.96 N m, leg horizontal)
  diverged_foot_error_m: 0.1         # 4 radii off the circle: lost
  plots: true
