// What the simulated robot is at one instant, and what it is told to do.
//
// Frames: world (Z up) unless named; a leg's hip frame has the body's axes
// and its origin at the leg's abduction joint. SI units throughout. Legs are
// ordered FR, FL, RR, RL and joints within a leg abduction, hip, knee, so
// joint j of leg l is entry 3 l + j of a 12-vector.
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>

namespace quadsim {

inline constexpr int kLegCount = 4;
inline constexpr int kJointCount = 12;

using Vector3 = Eigen::Vector3d;
using Vector12 = Eigen::Matrix<double, kJointCount, 1>;
// One row per leg (FR, FL, RR, RL), x y z across.
using PerLegVectors = Eigen::Matrix<double, kLegCount, 3, Eigen::RowMajor>;

// The robot's state as the physics has it (the truth), or as a state
// estimator gives it to a controller.
struct State {
  double t = 0.0;                                     // simulated time, s
  Vector3 base_position = Vector3::Zero();            // base link origin, m
  Eigen::Vector4d base_quaternion{1.0, 0.0, 0.0, 0.0};  // base to world, w x y z
  Vector3 base_velocity = Vector3::Zero();            // of the base origin, m/s
  Vector3 base_angular_velocity = Vector3::Zero();    // rad/s, world axes
  Vector12 q = Vector12::Zero();                      // joint angles, rad
  Vector12 qd = Vector12::Zero();                     // joint rates, rad/s
  Vector12 tau = Vector12::Zero();                    // torques applied over the last step, N m
  std::array<bool, kLegCount> contacts{};             // foot touches the ground
  PerLegVectors foot_forces = PerLegVectors::Zero();     // ground force on each foot, N
  PerLegVectors foot_positions = PerLegVectors::Zero();  // foot (toe sphere) centres, m
};

// What the robot is told at one instant: a velocity in its heading frame (the
// world turned by the base's yaw), a posture, and a gait.
struct MotionCommand {
  double vx = 0.0;           // forward, m/s
  double vy = 0.0;           // left, m/s
  double wz = 0.0;           // yaw rate, rad/s
  double body_height = 0.0;  // base origin above the ground under it, m
  double body_pitch = 0.0;   // Z-Y-X pitch, positive nose down, rad
  std::string gait;          // the gait's name (its file's stem, e.g. "trot"); empty in a stand
};

}  // namespace quadsim
