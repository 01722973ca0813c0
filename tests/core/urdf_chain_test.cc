// leg_chain_params and composite_body on small robots built by hand (no files,
// no Bullet): rotated joint frames, every input error, a hand-computed body.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <numbers>

#include "core/input_error.h"
#include "core/urdf_chain.h"

namespace quadsim {
namespace {

using Isometry = Eigen::Isometry3d;
using Type = JointDescription::Type;

// Re-expressing a chain in rotated frames costs a few roundings of O(0.1) numbers.
constexpr double kRotatedFrameTol = 1e-15;
// Hand-computed composite values are sums of a few exact products.
constexpr double kHandTol = 1e-14;

const char* const kSource = "/scratch/hand.urdf";
const std::array<std::string, 3> kJoints = {"abd", "hip", "knee"};

Isometry at(const Vec3& p) {
  Isometry T = Isometry::Identity();
  T.translation() = p;
  return T;
}

void add_link(RobotDescription& d, const std::string& name, double mass, const Vec3& com, const Vec3& inertia_diag) {
  LinkDescription l;
  l.name = name;
  l.mass_kg = mass;
  l.T_LI = at(com);
  l.inertia_I = inertia_diag.asDiagonal();
  d.links.push_back(l);
}

// Appends link `child` below `parent` by a joint; links stay parents first.
void add_joint(RobotDescription& d, const std::string& name, Type type, const std::string& parent,
               const std::string& child, const Vec3& origin, const Vec3& axis) {
  JointDescription j;
  j.name = name;
  j.type = type;
  j.parent_link = d.find_link(parent);
  j.child_link = d.find_link(child);
  j.T_PJ = at(origin);
  j.axis_J = axis;
  d.links[j.child_link].parent_joint = static_cast<int>(d.joints.size());
  d.joints.push_back(j);
}

// A right leg with body-aligned frames: base -> l1 (abd, -x) -> l2 (hip, +y) -> l3 (knee, +y) -> toe (fixed).
RobotDescription hand_leg() {
  RobotDescription d;
  d.name = "hand";
  d.source = kSource;
  add_link(d, "base", 5.0, Vec3(0.01, 0.0, 0.0), Vec3(0.1, 0.2, 0.3));
  add_link(d, "l1", 1.0, Vec3(0.0, 0.02, 0.0), Vec3(0.001, 0.002, 0.002));
  add_link(d, "l2", 1.5, Vec3(-0.04, 0.0, -0.04), Vec3(0.011, 0.016, 0.007));
  add_link(d, "l3", 0.25, Vec3(-0.02, 0.0, -0.16), Vec3(0.002, 0.002, 0.0005));
  add_link(d, "toe", 0.1, Vec3::Zero(), Vec3::Constant(2.5e-5));
  add_joint(d, "abd", Type::kRevolute, "base", "l1", Vec3(0.2, -0.08, -0.03), -Vec3::UnitX());
  add_joint(d, "hip", Type::kRevolute, "l1", "l2", Vec3(0.0, -0.05, 0.0), Vec3::UnitY());
  add_joint(d, "knee", Type::kRevolute, "l2", "l3", Vec3(-0.14, 0.02, -0.21), Vec3::UnitY());
  add_joint(d, "toe_joint", Type::kFixed, "l3", "toe", Vec3(-0.02, 0.0, -0.25), Vec3::UnitZ());
  return d;
}

// The same robot with link l's frame turned by R[l] (about its origin): every
// pose, axis and inertial given in that frame is re-expressed, so the physics is unchanged.
RobotDescription rotate_frames(RobotDescription d, const std::vector<Mat3>& R) {
  for (std::size_t l = 0; l < d.links.size(); ++l) d.links[l].T_LI.linear() = R[l].transpose() * d.links[l].T_LI.linear();
  for (std::size_t l = 0; l < d.links.size(); ++l) d.links[l].T_LI.translation() = R[l].transpose() * d.links[l].T_LI.translation();
  for (JointDescription& j : d.joints) {
    const Mat3& R_parent = R[j.parent_link];
    const Mat3& R_child = R[j.child_link];
    j.T_PJ.translation() = R_parent.transpose() * j.T_PJ.translation();
    j.T_PJ.linear() = R_parent.transpose() * j.T_PJ.linear() * R_child;
    j.axis_J = R_child.transpose() * j.axis_J;
  }
  return d;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

void check_same(const RigidBody& a, const RigidBody& b, double tol) {
  CHECK(std::abs(a.mass - b.mass) <= tol);
  CHECK((a.com - b.com).cwiseAbs().maxCoeff() <= tol);
  CHECK((a.inertia - b.inertia).cwiseAbs().maxCoeff() <= tol);
}

TEST_CASE("core: leg_chain_params reads a body-aligned leg as written", "[core][urdf_chain]") {
  const RobotDescription d = hand_leg();
  const LegChainParams p = leg_chain_params(d, "base", kJoints, "toe");
  CHECK(p.p_BH == Vec3(0.2, -0.08, -0.03));
  CHECK(p.abduction_axis_sign == -1.0);
  CHECK(p.hip_pitch_axis_sign == 1.0);
  CHECK(p.knee_axis_sign == 1.0);
  CHECK(p.p_hip_to_pitch == Vec3(0.0, -0.05, 0.0));
  CHECK(p.p_pitch_to_knee == Vec3(-0.14, 0.02, -0.21));
  CHECK(p.p_knee_to_toe == Vec3(-0.02, 0.0, -0.25));
  CHECK(p.hip_motor.mass == 1.0);
  CHECK(p.hip_motor.com == Vec3(0.0, 0.02, 0.0));
  CHECK(p.upper_leg.inertia == Mat3(Vec3(0.011, 0.016, 0.007).asDiagonal()));
  // The toe is folded into the calf: 0.35 kg, COM pulled towards the foot point.
  RigidBody toe{0.1, Vec3(-0.02, 0.0, -0.25), Mat3(Vec3::Constant(2.5e-5).asDiagonal())};
  const RigidBody calf{0.25, Vec3(-0.02, 0.0, -0.16), Mat3(Vec3(0.002, 0.002, 0.0005).asDiagonal())};
  check_same(p.lower_leg, combine(calf, toe), 0.0);
}

TEST_CASE("core: leg_chain_params is the same in rotated joint frames", "[core][urdf_chain]") {
  const RobotDescription d = hand_leg();
  const LegChainParams expected = leg_chain_params(d, "base", kJoints, "toe");
  // PyBullet's Laikago turns its leg frames by rpy (pi/2, 0, pi/2); also try arbitrary turns.
  const Mat3 R_pybullet = (Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitZ()) *
                           Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitX())).toRotationMatrix();
  const Mat3 R_a = Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
  const Mat3 R_b = Eigen::AngleAxisd(-2.1, Vec3(-0.3, 0.5, 0.1).normalized()).toRotationMatrix();
  const Mat3 I = Mat3::Identity();
  for (const auto& R : {std::vector<Mat3>{I, R_pybullet, R_pybullet, R_pybullet, R_pybullet},
                        std::vector<Mat3>{I, R_a, R_b, R_a.transpose(), R_b}}) {
    const LegChainParams p = leg_chain_params(rotate_frames(d, R), "base", kJoints, "toe");
    // Frame B itself stays; only the leg's frames turn.
    CHECK((p.p_BH - expected.p_BH).norm() <= kRotatedFrameTol);
    CHECK((p.p_hip_to_pitch - expected.p_hip_to_pitch).norm() <= kRotatedFrameTol);
    CHECK((p.p_pitch_to_knee - expected.p_pitch_to_knee).norm() <= kRotatedFrameTol);
    CHECK((p.p_knee_to_toe - expected.p_knee_to_toe).norm() <= kRotatedFrameTol);
    CHECK(p.abduction_axis_sign == expected.abduction_axis_sign);
    CHECK(p.hip_pitch_axis_sign == expected.hip_pitch_axis_sign);
    CHECK(p.knee_axis_sign == expected.knee_axis_sign);
    check_same(p.hip_motor, expected.hip_motor, kRotatedFrameTol);
    check_same(p.upper_leg, expected.upper_leg, kRotatedFrameTol);
    check_same(p.lower_leg, expected.lower_leg, kRotatedFrameTol);
  }
}

TEST_CASE("core: leg_chain_params passes fixed links between the base and the abduction", "[core][urdf_chain]") {
  RobotDescription d = hand_leg();
  // Insert a massless mount on a fixed joint: base -> mount -> abd.
  add_link(d, "mount", 0.0, Vec3::Zero(), Vec3::Zero());
  add_joint(d, "mount_joint", Type::kFixed, "base", "mount", Vec3(0.05, 0.0, 0.0), Vec3::UnitZ());
  JointDescription& abd = d.joints[d.find_joint("abd")];
  abd.parent_link = d.find_link("mount");
  abd.T_PJ = at(Vec3(0.15, -0.08, -0.03));
  const LegChainParams p = leg_chain_params(d, "base", kJoints, "toe");
  CHECK(p.p_BH == Vec3(0.2, -0.08, -0.03));
  // A movable mount breaks the rule.
  d.joints[d.find_joint("mount_joint")].type = Type::kRevolute;
  CHECK(message_of([&] { leg_chain_params(d, "base", kJoints, "toe"); }) ==
        std::string(kSource) + ": joint 'abd': not below link 'base' through fixed joints only");
}

TEST_CASE("core: leg_chain_params names the bad joint or link", "[core][urdf_chain]") {
  const RobotDescription d = hand_leg();
  const std::string file = std::string(kSource) + ": ";
  const auto message = [&](const RobotDescription& dd, const std::array<std::string, 3>& joints,
                           const std::string& foot, const std::string& base = "base") {
    return message_of([&] { leg_chain_params(dd, base, joints, foot); });
  };
  CHECK(message(d, kJoints, "toe", "trunk") == file + "link 'trunk': not in the URDF");
  CHECK(message(d, {"abd", "thigh", "knee"}, "toe") == file + "joint 'thigh': not in the URDF");
  CHECK(message(d, kJoints, "foot") == file + "link 'foot': not in the URDF");
  CHECK(message(d, {"abd", "hip", "abd"}, "toe") == file + "joint 'abd': named twice; a leg needs three distinct joints");
  CHECK(message(d, {"abd", "hip", "toe_joint"}, "toe") ==
        file + "joint 'toe_joint': is fixed; a leg joint must be revolute or continuous");
  CHECK(message(d, {"hip", "abd", "knee"}, "toe") == file + "joint 'hip': not below link 'base' through fixed joints only");
  CHECK(message(d, {"abd", "knee", "hip"}, "toe") == file + "joint 'knee': not below joint 'abd' through fixed joints only");
  CHECK(message(d, kJoints, "l2") == file + "link 'l2': not below joint 'knee' through fixed joints only");

  SECTION("axes") {
    RobotDescription bad = d;
    bad.joints[bad.find_joint("abd")].axis_J = Vec3::UnitY();
    CHECK(message(bad, kJoints, "toe") ==
          file + "joint 'abd': axis (0, 1, 0) in base axes at q = 0 is not +-x within 1e-09 "
                 "(the leg model turns this joint about the body x axis)");
    bad = d;
    bad.joints[bad.find_joint("knee")].axis_J = Vec3::UnitX();
    CHECK(message(bad, kJoints, "toe") ==
          file + "joint 'knee': axis (1, 0, 0) in base axes at q = 0 is not +-y within 1e-09 "
                 "(the leg model turns this joint about the body y axis)");
    // Just outside and just inside the tolerance.
    constexpr double kOutside = 1e-8, kInside = 1e-10;
    bad = d;
    bad.joints[bad.find_joint("hip")].axis_J = Vec3(kOutside, 1.0, 0.0).normalized();
    CHECK(message(bad, kJoints, "toe").find(file + "joint 'hip': axis (1e-08, 1, 0)") == 0);
    bad.joints[bad.find_joint("hip")].axis_J = Vec3(kInside, 1.0, 0.0).normalized();
    CHECK(leg_chain_params(bad, "base", kJoints, "toe").hip_pitch_axis_sign == 1.0);
    // A caller may accept a looser tolerance (e.g. PyBullet's rounded pi/2).
    bad.joints[bad.find_joint("hip")].axis_J = Vec3(kOutside, -1.0, 0.0).normalized();
    CHECK(leg_chain_params(bad, "base", kJoints, "toe", 1e-7).hip_pitch_axis_sign == -1.0);
  }
  SECTION("masses") {
    RobotDescription bad = d;
    bad.links[bad.find_link("l2")].mass_kg = 0.0;
    CHECK(message(bad, kJoints, "toe") ==
          file + "link 'l2': moved by joint 'hip', has mass 0 kg with the links fixed to it; expected > 0");
    // A massless calf still moves the toe's mass: allowed.
    bad = d;
    bad.links[bad.find_link("l3")].mass_kg = 0.0;
    CHECK(leg_chain_params(bad, "base", kJoints, "toe").lower_leg.mass == 0.1);
  }
}

TEST_CASE("core: composite_body of a hand-computed three-link robot", "[core][composite]") {
  // root (2 kg at its origin) -> arm (revolute about z at (1, 0, 0); 1 kg, COM (1, 0, 0))
  //   -> weight (fixed at (0, 0, 1) in the arm frame; 1 kg, COM at its origin).
  RobotDescription d;
  d.source = kSource;
  add_link(d, "root", 2.0, Vec3::Zero(), Vec3(0.1, 0.2, 0.3));
  add_link(d, "arm", 1.0, Vec3(1.0, 0.0, 0.0), Vec3(0.01, 0.02, 0.03));
  add_link(d, "weight", 1.0, Vec3::Zero(), Vec3(0.004, 0.005, 0.006));
  add_joint(d, "shoulder", Type::kRevolute, "root", "arm", Vec3(1.0, 0.0, 0.0), Vec3::UnitZ());
  add_joint(d, "bolt", Type::kFixed, "arm", "weight", Vec3(0.0, 0.0, 1.0), Vec3::UnitZ());

  // At q = pi/2 the arm points along +y: its COM is at (1, 1, 0), the weight at (1, 0, 1),
  // and the arm's and weight's inertias swap their x and y moments in root axes.
  const CompositeBody c = composite_body(d, "root", {{"shoulder", std::numbers::pi / 2}});
  CHECK(c.mass_kg == 4.0);
  CHECK((c.com_B - Vec3(0.5, 0.25, 0.25)).norm() <= kHandTol);
  // Point masses about the COM: sum m (|r|^2 1 - r r^T), r = (-0.5, -0.25, -0.25), (0.5, 0.75, -0.25), (0.5, -0.25, 0.75).
  Mat3 expected;
  expected << 2 * (0.125) + (0.625) + (0.625), -(2 * 0.125 + 0.375 - 0.125), -(2 * 0.125 - 0.125 + 0.375),
      0, 2 * (0.3125) + (0.3125) + (0.8125), -(2 * 0.0625 - 0.1875 - 0.1875),
      0, 0, 2 * (0.3125) + (0.8125) + (0.3125);
  expected(1, 0) = expected(0, 1);
  expected(2, 0) = expected(0, 2);
  expected(2, 1) = expected(1, 2);
  expected += Mat3(Vec3(0.1, 0.2, 0.3).asDiagonal()) + Mat3(Vec3(0.02, 0.01, 0.03).asDiagonal()) +
              Mat3(Vec3(0.005, 0.004, 0.006).asDiagonal());
  INFO("inertia_B\n" << c.inertia_B << "\nexpected\n" << expected);
  CHECK((c.inertia_B - expected).cwiseAbs().maxCoeff() <= kHandTol);

  // From the arm's frame: same mass and inertia eigenvalues, COM expressed in the arm's axes.
  const CompositeBody a = composite_body(d, "arm", {{"shoulder", std::numbers::pi / 2}});
  CHECK(a.mass_kg == 4.0);
  CHECK((a.com_B - Vec3(0.25, 0.5, 0.25)).norm() <= kHandTol);  // R_z(-pi/2) (0.5 - 1, 0.25, 0.25)
  CHECK(std::abs(a.inertia_B.trace() - c.inertia_B.trace()) <= kHandTol);

  CHECK(message_of([&] { composite_body(d, "root", {{"elbow", 0.0}}); }) ==
        std::string(kSource) + ": joint 'elbow': not in the URDF");
  CHECK(message_of([&] { composite_body(d, "root", {{"bolt", 0.0}}); }) ==
        std::string(kSource) + ": joint 'bolt': is fixed; it has no angle");
  CHECK(message_of([&] { composite_body(d, "base"); }) == std::string(kSource) + ": link 'base': not in the URDF");
}

}  // namespace
}  // namespace quadsim
