#include "core/urdf_chain.h"

#include <optional>
#include <sstream>
#include <vector>

#include "core/input_error.h"

namespace quadsim {
namespace {

using Isometry = Eigen::Isometry3d;
using Type = JointDescription::Type;

std::string quoted(const char* kind, const std::string& name) { return std::string(kind) + " '" + name + "'"; }

InputError error(const RobotDescription& d, const std::string& where, const std::string& problem) {
  return input_error(d.source.string(), where, problem);
}

std::string format(const Vec3& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

int require_link(const RobotDescription& d, const std::string& name) {
  const int i = d.find_link(name);
  if (i < 0) throw error(d, quoted("link", name), "not in the URDF");
  return i;
}

// Pose of `link` in the frame of `ancestor` when only fixed joints lie between them.
std::optional<Isometry> fixed_path(const RobotDescription& d, int ancestor, int link) {
  Isometry T = Isometry::Identity();
  while (link != ancestor) {
    const int j = d.links[link].parent_joint;
    if (j < 0 || d.joints[j].type != Type::kFixed) return std::nullopt;
    T = d.joints[j].T_PJ * T;
    link = d.joints[j].parent_link;
  }
  return T;
}

// A link's inertial as a body in the axes of frame L, given the link's pose T_LK.
RigidBody body_in(const LinkDescription& link, const Isometry& T_LK) {
  RigidBody b;
  b.mass = link.mass_kg;
  b.com = T_LK * link.T_LI.translation();
  const Mat3 R_LI = T_LK.linear() * link.T_LI.linear();
  b.inertia = R_LI * link.inertia_I * R_LI.transpose();
  return b;
}

// Link `root` and every link hanging from it by fixed joints, in root's axes.
RigidBody merged_body(const RobotDescription& d, int root) {
  RigidBody out = body_in(d.links[root], Isometry::Identity());
  std::vector<std::pair<int, Isometry>> stack = {{root, Isometry::Identity()}};
  while (!stack.empty()) {
    const auto [link, T_RL] = stack.back();
    stack.pop_back();
    for (const JointDescription& j : d.joints) {
      if (j.parent_link != link || j.type != Type::kFixed) continue;
      const Isometry T_RC = T_RL * j.T_PJ;
      out = combine(out, body_in(d.links[j.child_link], T_RC));
      stack.emplace_back(j.child_link, T_RC);
    }
  }
  return out;
}

// A body given in the axes of a frame rotated by R_BL, re-expressed in base axes.
RigidBody rotated(const RigidBody& b, const Mat3& R_BL) {
  return RigidBody{b.mass, R_BL * b.com, R_BL * b.inertia * R_BL.transpose()};
}

// Sign s with |axis - s e| <= tolerance, or throws naming the joint.
double axis_sign(const RobotDescription& d, const std::string& joint, const Vec3& axis_B, const Vec3& e,
                 const char* e_name, double tolerance) {
  const double s = axis_B.dot(e) >= 0.0 ? 1.0 : -1.0;
  if (!((axis_B - s * e).norm() <= tolerance)) {
    std::ostringstream problem;
    problem << "axis " << format(axis_B) << " in base axes at q = 0 is not +-" << e_name << " within "
            << tolerance << " (the leg model turns this joint about the body " << e_name << " axis)";
    throw error(d, quoted("joint", joint), problem.str());
  }
  return s;
}

}  // namespace

LegChainParams leg_chain_params(const RobotDescription& d, const std::string& base_link,
                                  const std::array<std::string, 3>& joints, const std::string& foot_link,
                                  double axis_tolerance) {
  const int base = require_link(d, base_link);
  std::array<int, 3> jid{};
  for (std::size_t k = 0; k < 3; ++k) {
    jid[k] = d.find_joint(joints[k]);
    if (jid[k] < 0) throw error(d, quoted("joint", joints[k]), "not in the URDF");
  }
  const int foot = require_link(d, foot_link);
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t m = k + 1; m < 3; ++m)
      if (jid[k] == jid[m])
        throw error(d, quoted("joint", joints[k]), "named twice; a leg needs three distinct joints");
  for (std::size_t k = 0; k < 3; ++k)
    if (d.joints[jid[k]].type == Type::kFixed)
      throw error(d, quoted("joint", joints[k]), "is fixed; a leg joint must be revolute or continuous");

  // Walk the chain at q = 0: each joint hangs from the previous joint's child link (or the base).
  std::array<Isometry, 3> T_BL;   // child link frames of the three joints
  std::array<Vec3, 3> offset_B;   // previous frame's origin to this joint, base axes
  int above = base;
  Isometry T_B_above = Isometry::Identity();
  for (std::size_t k = 0; k < 3; ++k) {
    const JointDescription& j = d.joints[jid[k]];
    const std::optional<Isometry> T_AP = fixed_path(d, above, j.parent_link);
    if (!T_AP) {
      const std::string where = k == 0 ? quoted("link", base_link) : quoted("joint", joints[k - 1]);
      throw error(d, quoted("joint", joints[k]), "not below " + where + " through fixed joints only");
    }
    const Isometry T_AJ = *T_AP * j.T_PJ;
    offset_B[k] = T_B_above.linear() * T_AJ.translation();
    T_BL[k] = T_B_above * T_AJ;
    above = j.child_link;
    T_B_above = T_BL[k];
  }
  const std::optional<Isometry> T_L3F = fixed_path(d, above, foot);
  if (!T_L3F) throw error(d, quoted("link", foot_link), "not below " + quoted("joint", joints[2]) + " through fixed joints only");

  LegChainParams p;
  p.p_BH = T_BL[0].translation();
  p.p_hip_to_pitch = offset_B[1];
  p.p_pitch_to_knee = offset_B[2];
  p.p_knee_to_toe = T_BL[2].linear() * T_L3F->translation();

  const std::array<Vec3, 3> e = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitY()};
  const std::array<const char*, 3> e_name = {"x", "y", "y"};
  std::array<double*, 3> sign = {&p.abduction_axis_sign, &p.hip_pitch_axis_sign, &p.knee_axis_sign};
  std::array<RigidBody*, 3> body = {&p.hip_motor, &p.upper_leg, &p.lower_leg};
  for (std::size_t k = 0; k < 3; ++k) {
    const JointDescription& j = d.joints[jid[k]];
    *sign[k] = axis_sign(d, joints[k], T_BL[k].linear() * j.axis_J, e[k], e_name[k], axis_tolerance);
    *body[k] = rotated(merged_body(d, j.child_link), T_BL[k].linear());
    if (!(body[k]->mass > 0.0)) {
      std::ostringstream problem;
      problem << "moved by " << quoted("joint", joints[k]) << ", has mass " << body[k]->mass
              << " kg with the links fixed to it; expected > 0";
      throw error(d, quoted("link", d.links[j.child_link].name), problem.str());
    }
  }
  return p;
}

CompositeBody composite_body(const RobotDescription& d, const std::string& base_link, const JointAngles& q) {
  const int base = require_link(d, base_link);
  for (const auto& [name, angle] : q) {
    const int j = d.find_joint(name);
    if (j < 0) throw error(d, quoted("joint", name), "not in the URDF");
    if (d.joints[j].type == Type::kFixed) throw error(d, quoted("joint", name), "is fixed; it has no angle");
  }

  // Link poses relative to the root; links are ordered parents first.
  std::vector<Isometry> T_RL(d.links.size(), Isometry::Identity());
  for (std::size_t i = 0; i < d.links.size(); ++i) {
    const int jidx = d.links[i].parent_joint;
    if (jidx < 0) continue;
    const JointDescription& j = d.joints[jidx];
    Isometry T_PC = j.T_PJ;
    if (j.type != Type::kFixed) {
      const auto it = q.find(j.name);
      if (it != q.end()) T_PC = T_PC * Eigen::AngleAxisd(it->second, j.axis_J);
    }
    T_RL[i] = T_RL[j.parent_link] * T_PC;
  }
  const Isometry T_BR = T_RL[base].inverse();

  std::vector<RigidBody> bodies;
  bodies.reserve(d.links.size());
  CompositeBody out;
  Vec3 first_moment = Vec3::Zero();
  for (std::size_t i = 0; i < d.links.size(); ++i) {
    bodies.push_back(body_in(d.links[i], T_BR * T_RL[i]));
    out.mass_kg += bodies.back().mass;
    first_moment += bodies.back().mass * bodies.back().com;
  }
  if (!(out.mass_kg > 0.0)) return out;
  out.com_B = first_moment / out.mass_kg;
  // Parallel-axis shift of each link's inertia to the composite centre: I + m (|r|^2 1 - r r^T).
  for (const RigidBody& b : bodies) {
    const Vec3 r = b.com - out.com_B;
    out.inertia_B += b.inertia + b.mass * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
  }
  return out;
}

RigidBody trunk_body(const RobotDescription& d, const std::string& base_link) {
  return merged_body(d, require_link(d, base_link));
}

}  // namespace quadsim
