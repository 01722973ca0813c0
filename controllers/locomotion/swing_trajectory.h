// Swing-foot trajectories: from lift-off to touch-down with an apex height,
// at rest at lift-off and landing with a set downward speed, so that the
// moment of contact is well defined (a foot that arrives at rest touches the
// ground whenever a millimetre of height error says so).
#pragma once

#include "core/types.h"

namespace quadsim {

struct FootSample {
  Vec3 p = Vec3::Zero();  // m
  Vec3 v = Vec3::Zero();  // m/s
  Vec3 a = Vec3::Zero();  // m/s^2
};

// Horizontal: minimum-jerk blend s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 from p0
// to p1. Vertical: the same blend plus a bump b(tau) = 64 tau^3 (1 - tau)^3
// sized so that the bump's apex, at tau = 1/2, is apex_height_m above the
// higher end, plus a landing term -v_td T l(tau), l = -4 tau^3 + 7 tau^4 -
// 3 tau^5 (l = l' = l'' = 0 at 0; l = l'' = 0, l' = 1 at 1), which makes the
// foot arrive at p1 moving down at touchdown_speed_mps (and lifts the middle
// of the swing by at most 16/81 v_td T, at tau = 2/3). Velocity and acceleration are zero at
// lift-off; at touch-down the horizontal velocity and all accelerations are
// zero. Derivatives are exact.
struct SwingTrajectory {
  Vec3 p0_W = Vec3::Zero();
  Vec3 p1_W = Vec3::Zero();
  double apex_height_m = 0.1;
  double duration_s = 0.2;
  double touchdown_speed_mps = 0.0;  // v_td >= 0, downward at p1

  // t in seconds since lift-off. Before 0 the foot rests at p0; after
  // duration_s it goes on straight down at touchdown_speed_mps (a late
  // touch-down keeps pressing towards the ground it expected).
  FootSample at(double t_s) const;
};

// Raibert foothold with velocity feedback, as the reference controller places
// it: p = p_nominal + v T_stance / 2 + k (v - v_des), horizontally, where
// p_nominal is the foot's standing position under the hip, predicted at
// touch-down. Returns the point on the ground (z = ground_height_m).
struct FootholdParams {
  double velocity_gain_s = 0.03;  // k, s (reference controller's 0.03)
  double max_step_m = 0.25;       // horizontal distance from p_nominal, clamped
};
Vec3 raibert_foothold(const Vec3& p_nominal_W, const Vec3& v_W, const Vec3& v_des_W, double stance_duration_s,
                      double ground_height_m, const FootholdParams& params);

}  // namespace quadsim
