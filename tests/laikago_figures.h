// The PyBullet Laikago's leg figures, typed from laikago_toes_zup.urdf for the tests
// that pin them (tests/core/urdf_chain_files_test.cc checks robots/laikago's URDF gives
// exactly these). Nothing outside tests/ types a robot's figures: they come from its URDF.
#pragma once

#include "controllers/leg/chain_leg.h"
#include "core/leg_chain.h"

namespace quadsim {

namespace laikago_figures {
// PyBullet Laikago numbers (laikago_toes_zup.urdf), in body axes.
inline constexpr double kHipFrontX = 0.199095;
inline constexpr double kHipRearX = -0.238195;
inline constexpr double kHipLateralY = 0.0817145;
inline constexpr double kHipZ = -0.03;
inline constexpr double kHipToPitchLeft = 0.055855;
inline constexpr double kHipToPitchRight = 0.053565;
inline const Vec3 kPitchToKneeLeft{-0.1422, -0.02069, -0.20833};  // y flips sign for the right legs
inline const Vec3 kKneeToToe{-0.022, 0.0, -0.25};

}  // namespace laikago_figures

// Defaults from the PyBullet Laikago (laikago_toes_zup.urdf), rotated into body
// axes; mirrored legs differ only by signs and the per-side numbers:
//   p_BH = (0.199095 front / -0.238195 rear, +-0.0817145, -0.03);
//   hip-pitch offset 0.055855 left / 0.053565 right, outward;
//   knee (-0.1422, -+0.02069 inward, -0.20833); toe (-0.022, 0, -0.25);
//   hip motor 1.095 kg, COM 0.02 inward, I = diag(0.001, 0.002, 0.002);
//   upper leg 1.527 kg, COM (-0.04, 0, -0.04), I = diag(0.011, 0.016, 0.007) on all
//     legs (PyBullet's FL/RR/RL value, as robots/laikago/laikago.urdf; its FR has
//     diag(0.01, 0.015, 0.007));
//   lower leg 0.241 kg, COM (-0.02, 0, -0.16), I = 0.002 * 1, plus the toe
//     (0.1 kg sphere, I = 2.5e-5 * 1) at the foot point.

inline LegChainParams laikago_leg_params(Leg leg) {
  using namespace laikago_figures;
  const double side = side_sign(leg);  // +1 left, -1 right
  const bool left = side > 0.0;
  LegChainParams p;
  p.p_BH = Vec3(front_sign(leg) > 0.0 ? kHipFrontX : kHipRearX, side * kHipLateralY, kHipZ);
  p.abduction_axis_sign = side;  // PyBullet: -x for FR/RR, +x for FL/RL
  p.hip_pitch_axis_sign = 1.0;
  p.knee_axis_sign = 1.0;
  p.p_hip_to_pitch = Vec3(0.0, side * (left ? kHipToPitchLeft : kHipToPitchRight), 0.0);
  p.p_pitch_to_knee = Vec3(kPitchToKneeLeft.x(), side * kPitchToKneeLeft.y(), kPitchToKneeLeft.z());
  p.p_knee_to_toe = kKneeToToe;

  p.hip_motor.mass = 1.095;
  p.hip_motor.com = Vec3(0.0, -side * 0.02, 0.0);  // inward
  p.hip_motor.inertia = Vec3(0.001, 0.002, 0.002).asDiagonal();

  p.upper_leg.mass = 1.527;
  p.upper_leg.com = Vec3(-0.04, 0.0, -0.04);
  p.upper_leg.inertia = Vec3(0.011, 0.016, 0.007).asDiagonal();

  RigidBody calf;
  calf.mass = 0.241;
  calf.com = Vec3(-0.02, 0.0, -0.16);
  calf.inertia = Vec3::Constant(0.002).asDiagonal();
  RigidBody toe;
  toe.mass = 0.1;
  toe.com = kKneeToToe;
  toe.inertia = Vec3::Constant(2.5e-5).asDiagonal();
  p.lower_leg = combine(calf, toe);
  return p;
}

}  // namespace quadsim
