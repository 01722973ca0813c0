// The analytic plant of the swing experiment (thesis eq. 3.3): a LegModel's
// M q'' + C q' + G = tau integrated with classical RK4, the torque held over
// the step (zero-order hold, as a 1 kHz controller applies it).
#pragma once

#include "controllers/leg/leg_model.h"

namespace quadsim::swing {

struct LegJointState {
  Vec3 q = Vec3::Zero();   // rad
  Vec3 qd = Vec3::Zero();  // rad/s
};

// One RK4 step of dt_s from x under the held torque tau (N m); returns the new state.
LegJointState rk4_leg_step(const LegModel& model, const LegJointState& x, const Vec3& tau, const Vec3& g_0,
                           double dt_s);

}  // namespace quadsim::swing
