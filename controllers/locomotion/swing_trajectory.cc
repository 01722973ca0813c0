#include "controllers/locomotion/swing_trajectory.h"

#include <algorithm>

namespace quadsim {

FootSample SwingTrajectory::at(double t_s) const {
  const double T = duration_s;
  const Vec3 up = Vec3::UnitZ();
  if (t_s > T) {
    FootSample out;
    out.p = p1_W - up * touchdown_speed_mps * (t_s - T);
    out.v = -up * touchdown_speed_mps;
    return out;
  }
  const double tau = std::clamp(t_s / T, 0.0, 1.0);
  const double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau, t5 = t4 * tau;
  // Minimum-jerk blend and its tau-derivatives.
  const double s = 10 * t3 - 15 * t4 + 6 * t5;
  const double ds = 30 * t2 - 60 * t3 + 30 * t4;
  const double dds = 60 * tau - 180 * t2 + 120 * t3;
  // Apex bump 64 tau^3 (1 - tau)^3 and its tau-derivatives.
  const double u = 1.0 - tau;
  const double b = 64 * t3 * u * u * u;
  const double db = 192 * t2 * u * u * (1 - 2 * tau);
  const double ddb = 192 * (2 * tau * u * (1 - 2 * tau) * (1 - 2 * tau) - 2 * t2 * u * u);
  const double bump = std::max(p0_W.z(), p1_W.z()) + apex_height_m - 0.5 * (p0_W.z() + p1_W.z());
  // Landing term l(tau) and its tau-derivatives, scaled by -v_td T.
  const double l = -4 * t3 + 7 * t4 - 3 * t5;
  const double dl = -12 * t2 + 28 * t3 - 15 * t4;
  const double ddl = -24 * tau + 84 * t2 - 60 * t3;
  const double land = -touchdown_speed_mps * T;

  const Vec3 d = p1_W - p0_W;
  FootSample out;
  // Before lift-off (clamped tau = 0) the foot rests: every derivative vanishes there.
  out.p = p0_W + d * s + up * (bump * b + land * l);
  out.v = (d * ds + up * (bump * db + land * dl)) / T;
  out.a = (d * dds + up * (bump * ddb + land * ddl)) / (T * T);
  if (t_s < 0.0) out.v = out.a = Vec3::Zero();
  return out;
}

Vec3 raibert_foothold(const Vec3& p_nominal_W, const Vec3& v_W, const Vec3& v_des_W, double stance_duration_s,
                      double ground_height_m, const FootholdParams& params) {
  Vec3 step = v_W * stance_duration_s / 2.0 + params.velocity_gain_s * (v_W - v_des_W);
  step.z() = 0.0;
  if (step.norm() > params.max_step_m) step *= params.max_step_m / step.norm();
  Vec3 p = p_nominal_W + step;
  p.z() = ground_height_m;
  return p;
}

}  // namespace quadsim
