// The foot reference of the single-leg swing experiment (thesis Sect. 3.2,
// Fig. 3.16) and the joint reference that follows from it.
//
// The foot traces a circle in the X-Z plane of the leg's frame 0:
//   p(t) = c + r (cos th, 0, sin th),  th(t) = th0 - 2 pi t / T,
// i.e. clockwise as seen from -y (x right, z up): forward along the top,
// backward along the bottom, like a swing foot of a leg walking towards +x.
// Position, velocity and acceleration are exact (no differencing).
//
// The joint reference is the analytic inverse kinematics of the foot point on
// a chosen knee branch, with its exact time derivatives:
//   q_ref = IK(p),  q'_ref = J^-1 v,  q''_ref = J^-1 (a - J'(q_ref, q'_ref) q'_ref).
#pragma once

#include <numbers>

#include "controllers/leg/leg_model.h"
#include "core/schema.h"

namespace quadsim::swing {

// A Cartesian foot reference in frame 0.
struct FootReference {
  Vec3 p_0 = Vec3::Zero();  // m
  Vec3 v_0 = Vec3::Zero();  // m/s
  Vec3 a_0 = Vec3::Zero();  // m/s^2
};

// A joint-space reference (abduction, hip pitch, knee).
struct JointReference {
  Vec3 q = Vec3::Zero();    // rad
  Vec3 qd = Vec3::Zero();   // rad/s
  Vec3 qdd = Vec3::Zero();  // rad/s^2
};

// Both, for one leg at one instant: what the swing laws take.
struct SwingReference {
  FootReference foot;
  JointReference joint;
};

// A config reads it straight in (app's swing_leg.reference); the key of
// centre_0 is centre_m.
struct CircleParams {
  Vec3 centre_0 = Vec3(0.0, 0.0, -0.40);  // m, frame 0; knee bent 1.29 rad, far from singularities
  double radius_m = 0.025;                 // thesis: 2.5 cm
  double period_s = 1.0;                   // thesis: about 1 s per circle
  double start_angle_rad = -std::numbers::pi / 2.0;  // th0; -pi/2 starts at the bottom
  template <class V> void visit(V& v) {
    v("radius_m", radius_m, config::non_negative(), "radius of the foot's circle (thesis: 2.5 cm)");
    v("period_s", period_s, config::between(0.01, 100.0), "time of one circle (thesis: about 1 s)");
    v("centre_m", centre_0, "centre of the circle, frame 0");
    v("start_angle_rad", start_angle_rad, config::between(-7.0, 7.0), "where on the circle the foot starts (-pi/2: the bottom)");
  }
};

// Throws std::invalid_argument for a negative or non-finite radius or a
// non-positive period.
void check_circle(const CircleParams& circle);

// The circle at time t (s), exact to rounding.
FootReference circle_foot_reference(const CircleParams& circle, double t_s);

// IK and its exact derivatives for a foot reference. Throws UnreachableError
// (from the model) for a point out of reach and std::domain_error at a
// kinematic singularity.
SwingReference reference_from_foot(const LegModel& model, const FootReference& foot, KneeBranch branch);

// The swing reference of the circle at time t.
SwingReference circle_reference(const LegModel& model, const CircleParams& circle, KneeBranch branch, double t_s);

}  // namespace quadsim::swing
