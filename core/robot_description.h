// A robot's URDF as plain data: links, joints, inertials and shapes. The
// parser that fills it (urdfdom) lives in sim/urdf.cc; this header depends on
// Eigen only, so controllers and the robot model can read it without Bullet.
//
// Poses are in the parent link's frame (joints) or the owning link's frame
// (inertials, shapes). Inertia tensors are about the COM, in the inertial
// frame's axes, as the URDF states them.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/types.h"

namespace quadsim {

struct Shape {
  enum class Type { kBox, kCylinder, kSphere, kMesh };
  Type type = Type::kSphere;
  Vec3 box_size = Vec3::Zero();   // full extents, m
  double radius = 0.0;            // cylinder, sphere, m
  double length = 0.0;            // cylinder, along its z axis, m
  std::filesystem::path mesh;     // absolute path
  Vec3 mesh_scale = Vec3::Ones();
  Eigen::Isometry3d T_LS = Eigen::Isometry3d::Identity();  // link frame to shape frame
  Eigen::Vector4d rgba = Eigen::Vector4d(0.7, 0.7, 0.7, 1.0);
};

struct LinkDescription {
  std::string name;
  // A link with an inertial has mass > 0 and a positive-definite inertia (or an
  // ideal thin rod's); one without has both zero (sim::load_urdf checks this).
  double mass_kg = 0.0;
  Eigen::Isometry3d T_LI = Eigen::Isometry3d::Identity();  // link frame to inertial frame
  Mat3 inertia_I = Mat3::Zero();  // about the COM, inertial-frame axes, kg m^2
  std::vector<Shape> collisions;
  std::vector<Shape> visuals;
  int parent_joint = -1;          // index into joints, -1 for the root
};

struct JointDescription {
  enum class Type { kRevolute, kContinuous, kFixed };
  std::string name;
  Type type = Type::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d T_PJ = Eigen::Isometry3d::Identity();  // parent link frame to joint frame
  Vec3 axis_J = Vec3::UnitZ();    // unit axis in the joint (= child link) frame
  bool has_position_limits = false;
  double lower_rad = 0.0;
  double upper_rad = 0.0;
  double effort_Nm = 0.0;         // 0 when the URDF gives none
  double velocity_rps = 0.0;
};

// Links are ordered parents first (depth first from the root, children by
// name); joints likewise, so joint i's child always comes after its parent.
struct RobotDescription {
  std::string name;
  std::filesystem::path source;
  std::vector<LinkDescription> links;
  std::vector<JointDescription> joints;

  int find_link(const std::string& name) const;   // -1 if absent
  int find_joint(const std::string& name) const;  // -1 if absent
  double total_mass_kg() const;
  int num_movable_joints() const;
};

}  // namespace quadsim
