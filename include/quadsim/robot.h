// The robot's model as quadsim's own controllers use it: names, limits, mass,
// and each leg's exact kinematics and dynamics (the thesis's analytical leg
// model, fitted to the URDF), so a user controller can compute what the
// built-in ones compute.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "quadsim/state.h"

namespace quadsim {

// One leg on a base at rest: functions of its three joint angles q (rad) and
// rates qd (rad/s), in the leg's hip frame (body axes, origin at the
// abduction joint).
class RobotLeg {
 public:
  // Foot (toe sphere centre) position, m.
  Vector3 foot_position(const Vector3& q) const;
  // d foot_position / d q, 3x3.
  Eigen::Matrix3d jacobian(const Vector3& q) const;
  // Joint-space mass matrix M(q), kg m^2.
  Eigen::Matrix3d mass_matrix(const Vector3& q) const;
  // Coriolis and centrifugal matrix C(q, qd): the torques are C qd, N m.
  Eigen::Matrix3d coriolis(const Vector3& q, const Vector3& qd) const;
  // Joint torques that hold the leg against gravity g (hip-frame axes; the
  // default is a level base on Earth), N m.
  Vector3 gravity(const Vector3& q, const Vector3& g = Vector3(0.0, 0.0, -9.81)) const;
  // The abduction joint's position in the base frame, m.
  Vector3 hip_position() const;

  ~RobotLeg();
  RobotLeg(RobotLeg&&) noexcept;
  RobotLeg& operator=(RobotLeg&&) noexcept;

  struct Impl;
  explicit RobotLeg(std::unique_ptr<Impl> impl);

 private:
  std::unique_ptr<Impl> impl_;
};

struct Robot {
  std::string name;                      // the robot YAML's stem, e.g. "laikago"
  std::vector<std::string> leg_names;    // FR, FL, RR, RL
  std::vector<std::string> joint_names;  // the URDF's, in state order (12)
  std::vector<std::string> foot_names;   // the URDF links of the feet (4)
  Vector12 q_min = Vector12::Zero();     // joint position limits, rad
  Vector12 q_max = Vector12::Zero();
  Vector12 torque_limit = Vector12::Zero();  // N m
  Vector12 standing_q = Vector12::Zero();    // the standing pose, rad
  double total_mass = 0.0;               // kg, all links
  std::vector<RobotLeg> legs;            // FR, FL, RR, RL
};

}  // namespace quadsim
