// One leg of three revolute joints (abduction, hip pitch, knee) with its hip
// fixed, as any robot's URDF gives it (core/leg_chain.h: leg_chain_params):
// exact kinematics and rigid-body dynamics. The comments' figures are the Laikago's.
//
// Frame H (the leg's frame 0): body axes (x forward, y left, z up), origin at
// the abduction joint. Joint frames are body-aligned (no rotated joint
// origins); joint angles equal those of the PyBullet model. At q = 0 the
// thigh points down and back to the knee and the calf hangs down from it.
//   q1 abduction about (abduction_axis_sign * x): -x for FR/RR, +x for FL/RL,
//      so positive q1 moves the foot outward on both sides;
//   q2 hip pitch about +y (positive swings the foot backward);
//   q3 knee about +y (joint range [-2.164, 0]; negative folds the calf forward).
// Each link's frame sits at its joint and is parallel to H at q = 0.
//
// The dynamics keeps the full rotational energy with full inertia tensors
// (see rigid_chain.h), so it is exact for the rigid multibody.
#pragma once

#include <string>

#include "controllers/leg/leg_model.h"
#include "controllers/leg/rigid_chain.h"
#include "core/leg_chain.h"  // LegChainParams

namespace quadsim {

class ChainLeg final : public LegModel {
 public:
  // Throws std::invalid_argument for an axis sign other than +-1, a
  // non-positive mass or an inertia that is not symmetric positive semi-definite.
  explicit ChainLeg(const LegChainParams& params, std::string name = "leg");

  const LegChainParams& params() const { return params_; }
  const ChainGeometry& chain() const { return chain_; }
  const std::string& name() const { return name_; }

  Vec3 foot_position(const Vec3& q) const override;
  Vec3 hip_pitch_position(const Vec3& q) const override;
  Vec3 knee_position(const Vec3& q) const override;
  Mat3 jacobian(const Vec3& q) const override;
  Mat3 jacobian_dot(const Vec3& q, const Vec3& qd) const override;
  KneeBranch knee_branch(const Vec3& q) const override;
  Vec3 inverse_kinematics(const Vec3& p_H, KneeBranch branch) const override;
  // J and J' from one evaluation of the chain's frames.
  JointRates joint_rates_and_accelerations(const Vec3& q, const Vec3& v_0, const Vec3& a_0) const override;

  Mat3 mass_matrix(const Vec3& q) const override;
  Mat3 coriolis(const Vec3& q, const Vec3& qd) const override;
  Vec3 gravity_torque(const Vec3& q, const Vec3& g_H) const override;
  // From one evaluation of the chain's frames.
  LegTerms terms(const Vec3& q, const Vec3& qd, const Vec3& g_H) const override;
  // jacobian(q) and gravity_torque(q, g_H), from one evaluation of the frames.
  Mat3 jacobian_and_gravity_torque(const Vec3& q, const Vec3& g_H, Vec3* G) const;
  // The leg's mass, centre of mass (frame H) and its Jacobian at q.
  ChainCom center_of_mass(const Vec3& q) const;
  double potential_energy(const Vec3& q, const Vec3& g_H) const override;

 private:
  // Angle between the calf vector (knee -> toe, rotated by q3) and the thigh
  // vector (pitch -> knee) in the sagittal plane; sin > 0 on kBackward.
  double knee_relative_angle(double q3) const;

  LegChainParams params_;
  std::string name_;
  ChainGeometry chain_;
  // Sagittal-plane (x, z) lengths and angles atan2(z, x) of the thigh and calf vectors.
  double thigh_length_ = 0.0, thigh_angle_ = 0.0;
  double calf_length_ = 0.0, calf_angle_ = 0.0;
  // Lateral (y) offset of the foot from the abduction axis, in the hip-motor frame.
  double lateral_offset_ = 0.0;
};

}  // namespace quadsim
