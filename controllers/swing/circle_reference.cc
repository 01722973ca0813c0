#include "controllers/swing/circle_reference.h"

#include <cmath>
#include <stdexcept>

namespace quadsim::swing {

void check_circle(const CircleParams& circle) {
  if (!(std::isfinite(circle.radius_m) && circle.radius_m >= 0.0))
    throw std::invalid_argument("circle radius must be finite and >= 0 m");
  if (!(std::isfinite(circle.period_s) && circle.period_s > 0.0))
    throw std::invalid_argument("circle period must be finite and > 0 s");
  if (!circle.centre_0.allFinite() || !std::isfinite(circle.start_angle_rad))
    throw std::invalid_argument("circle centre and start angle must be finite");
}

FootReference circle_foot_reference(const CircleParams& circle, double t_s) {
  // th' = -w (clockwise seen from -y), th'' = 0.
  const double w = 2.0 * std::numbers::pi / circle.period_s;
  const double th = circle.start_angle_rad - w * t_s;
  const double c = std::cos(th);
  const double s = std::sin(th);
  const double r = circle.radius_m;
  FootReference f;
  f.p_0 = circle.centre_0 + r * Vec3(c, 0.0, s);
  f.v_0 = r * w * Vec3(s, 0.0, -c);
  f.a_0 = -r * w * w * Vec3(c, 0.0, s);
  return f;
}

SwingReference reference_from_foot(const LegModel& model, const FootReference& foot, KneeBranch branch) {
  SwingReference ref;
  ref.foot = foot;
  ref.joint.q = model.inverse_kinematics(foot.p_0, branch);
  const JointRates rates = model.joint_rates_and_accelerations(ref.joint.q, foot.v_0, foot.a_0);
  ref.joint.qd = rates.qd;
  ref.joint.qdd = rates.qdd;
  return ref;
}

SwingReference circle_reference(const LegModel& model, const CircleParams& circle, KneeBranch branch, double t_s) {
  return reference_from_foot(model, circle_foot_reference(circle, t_s), branch);
}

}  // namespace quadsim::swing
