// Plain data of one leg as a chain of rigid bodies, shared by the URDF reader
// (core/urdf_chain.h), the robot model and the leg models (controllers/leg/).
//
// Frames: a body's centre of mass and inertia are in the axes of the link that
// carries it, the inertia about the centre of mass. SI units.
#pragma once

#include "core/types.h"

namespace quadsim {

// A rigid body: mass, centre of mass and inertia tensor about the centre of
// mass, both in the axes of the link that carries it.
struct RigidBody {
  double mass = 0.0;                 // kg
  Vec3 com = Vec3::Zero();           // m, link frame
  Mat3 inertia = Mat3::Zero();       // kg m^2, about com, link axes
};

// Two bodies rigidly joined, both given in the same link frame (parallel-axis
// theorem). Two massless bodies give a massless body at the origin.
inline RigidBody combine(const RigidBody& a, const RigidBody& b) {
  RigidBody out;
  out.mass = a.mass + b.mass;
  if (out.mass <= 0.0) return out;
  out.com = (a.mass * a.com + b.mass * b.com) / out.mass;
  // Parallel-axis shift of each inertia to the common centre: I + m (|d|^2 1 - d d^T).
  const auto shifted = [&out](const RigidBody& body) {
    const Vec3 d = body.com - out.com;
    return Mat3(body.inertia + body.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()));
  };
  out.inertia = shifted(a) + shifted(b);
  return out;
}

// One leg of three revolute joints (abduction, hip pitch, knee) at q = 0 in
// product-of-exponentials form with body-aligned joint frames: every link
// frame sits at its joint and is parallel to the body frame at q = 0, so every
// vector below is in body axes. Used by ChainLeg (controllers/leg/chain_leg.h).
struct LegChainParams {
  Vec3 p_BH = Vec3::Zero();            // abduction joint in the body frame, m
  double abduction_axis_sign = 1.0;    // abduction axis = sign * x (+1 or -1)
  double hip_pitch_axis_sign = 1.0;    // hip-pitch axis = sign * y (+1 or -1)
  double knee_axis_sign = 1.0;         // knee axis = sign * y (+1 or -1)
  Vec3 p_hip_to_pitch = Vec3::Zero();  // hip-pitch joint from the abduction joint, hip-motor frame, m
  Vec3 p_pitch_to_knee = Vec3::Zero(); // knee joint from the hip-pitch joint, thigh frame, m
  Vec3 p_knee_to_toe = Vec3::Zero();   // toe (foot point) from the knee, calf frame, m
  RigidBody hip_motor;                 // link moved by q1
  RigidBody upper_leg;                 // thigh, moved by q1, q2
  RigidBody lower_leg;                 // calf with the toe folded in, moved by q1, q2, q3
};

}  // namespace quadsim
