#include "controllers/swing/analytic_leg_plant.h"

namespace quadsim::swing {

LegJointState rk4_leg_step(const LegModel& model, const LegJointState& x, const Vec3& tau, const Vec3& g_0,
                           double dt_s) {
  // State derivative (q', q'') at a state.
  auto f = [&](const LegJointState& s) {
    return LegJointState{s.qd, model.forward_dynamics(s.q, s.qd, tau, g_0)};
  };
  auto add = [](const LegJointState& s, const LegJointState& k, double h) {
    return LegJointState{s.q + h * k.q, s.qd + h * k.qd};
  };
  const LegJointState k1 = f(x);
  const LegJointState k2 = f(add(x, k1, dt_s / 2.0));
  const LegJointState k3 = f(add(x, k2, dt_s / 2.0));
  const LegJointState k4 = f(add(x, k3, dt_s));
  LegJointState out;
  out.q = x.q + dt_s / 6.0 * (k1.q + 2.0 * k2.q + 2.0 * k3.q + k4.q);
  out.qd = x.qd + dt_s / 6.0 * (k1.qd + 2.0 * k2.qd + 2.0 * k3.qd + k4.qd);
  return out;
}

}  // namespace quadsim::swing
