// Pure functions over a URDF as plain data (core/robot_description.h): one
// leg's chain in the form ChainLeg takes, and the whole robot as one rigid
// body. Frame B is the given base link's frame; everything is in its axes.
//
// Both throw InputError "<urdf file>: <joint or link>: <problem>" for bad input.
#pragma once

#include <array>
#include <map>
#include <string>

#include "core/leg_chain.h"
#include "core/robot_description.h"
#include "core/types.h"

namespace quadsim {

// Largest |a - s e| accepted between a joint axis a at q = 0 (base axes, unit)
// and the axis s e (s = +-1, e = x or y) that ChainLeg can represent.
inline constexpr double kLegAxisTolerance = 1e-9;

// One leg (abduction, hip pitch, knee joints by name; foot link by name) at
// q = 0, in base axes, whatever the URDF's joint-frame rotations:
//   p_BH            abduction joint position in frame B;
//   *_axis_sign     sign of the abduction axis along x, hip and knee axes along y;
//   p_hip_to_pitch, p_pitch_to_knee, p_knee_to_toe
//                   joint to next joint, and knee to the foot link's origin;
//   hip_motor, upper_leg, lower_leg
//                   each moving link's inertial, with every link hanging from
//                   it by fixed joints merged in (combine()); COM relative to
//                   the link's joint, inertia in base axes. Links below other
//                   movable joints are not part of the leg and are ignored.
// Joint angles are the URDF's, so q = 0 here is the URDF's zero pose.
// Throws InputError when the base link, a joint or the foot is missing; a joint
// is fixed; the joints are not distinct; they are not one chain from the base
// in order (abduction attached to the base, hip to the abduction's child link,
// knee to the hip's, each through fixed joints only); the foot is not below the
// knee through fixed joints; an axis is off +-x (abduction) or +-y (hip, knee)
// by more than axis_tolerance; or a moving link (with its fixed children) has
// no positive mass.
LegChainParams leg_chain_params(const RobotDescription& d, const std::string& base_link,
                                  const std::array<std::string, 3>& joints, const std::string& foot_link,
                                  double axis_tolerance = kLegAxisTolerance);

// The whole robot as one rigid body, in frame B.
struct CompositeBody {
  double mass_kg = 0.0;
  Vec3 com_B = Vec3::Zero();       // m; zero when the robot has no mass
  Mat3 inertia_B = Mat3::Zero();   // kg m^2, about com_B, base axes
};

// Joint angles by joint name, rad; movable joints not named are at 0.
using JointAngles = std::map<std::string, double>;

// Forward kinematics over the whole tree (fixed joints too) at q, then every
// link's inertial summed about the composite COM (parallel-axis theorem, each
// inertia rotated into base axes). Throws InputError when the base link is
// missing or q names a joint that is absent or fixed.
CompositeBody composite_body(const RobotDescription& d, const std::string& base_link, const JointAngles& q = {});

// The base link with every link hanging from it by fixed joints, as one body
// in base axes (the trunk, which turns with the base whatever the legs do).
// Throws InputError when the base link is missing.
RigidBody trunk_body(const RobotDescription& d, const std::string& base_link);

}  // namespace quadsim
