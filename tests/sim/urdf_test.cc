// Loading URDFs into the Bullet multibody: the project's Laikago and PyBullet's.
#include <catch2/catch.hpp>

#include "app/config/run_config.h"
#include "core/input_error.h"
#include "sim/physics.h"
#include "sim/quadruped.h"
#include "sim/urdf.h"
#include "test_paths.h"

using namespace quadsim;

namespace {

// Published total mass of the Laikago (PyBullet model), kg; the issue allows 0.01 kg.
constexpr double kLaikagoMass_kg = 25.567;
constexpr double kMassTolerance_kg = 0.01;
// Limits are printed with 4-5 decimals; compare them exactly as parsed.
constexpr double kLimitTolerance_rad = 1e-12;
constexpr int kLaikagoLinks = 17;       // chassis + 4 x (hip motor, upper, lower, toe)
constexpr int kLaikagoMovable = 12;
constexpr int kLaikagoFixed = 4;

int count_fixed(const RobotDescription& d) {
  int n = 0;
  for (const auto& j : d.joints) n += j.type == JointDescription::Type::kFixed;
  return n;
}

}  // namespace

TEST_CASE("project Laikago URDF: links, joints, mass, limits", "[urdf]") {
  const auto d = sim::load_urdf(test::source_dir() / "robots/laikago/laikago.urdf");
  CHECK(static_cast<int>(d.links.size()) == kLaikagoLinks);
  CHECK(d.num_movable_joints() == kLaikagoMovable);
  CHECK(count_fixed(d) == kLaikagoFixed);
  CHECK(d.total_mass_kg() == Approx(kLaikagoMass_kg).margin(kMassTolerance_kg));
  CHECK(d.links[0].name == "chassis");
  for (const char* leg : {"FR", "FL", "RR", "RL"}) {
    const std::string l(leg);
    const auto& abd = d.joints[d.find_joint(l + "_abduction")];
    const auto& hip = d.joints[d.find_joint(l + "_hip")];
    const auto& knee = d.joints[d.find_joint(l + "_knee")];
    REQUIRE(abd.has_position_limits);
    CHECK(abd.lower_rad == Approx(-0.873).margin(kLimitTolerance_rad));
    CHECK(abd.upper_rad == Approx(1.0472).margin(kLimitTolerance_rad));
    CHECK(hip.lower_rad == Approx(-1.3).margin(kLimitTolerance_rad));
    CHECK(hip.upper_rad == Approx(3.4).margin(kLimitTolerance_rad));
    CHECK(knee.lower_rad == Approx(-2.164).margin(kLimitTolerance_rad));
    CHECK(knee.upper_rad == Approx(0.0).margin(kLimitTolerance_rad));
    CHECK(abd.effort_Nm == 100.0);
    // Real inertias on every link.
    for (int link : {abd.child_link, hip.child_link, knee.child_link})
      CHECK(d.links[link].inertia_I.diagonal().minCoeff() > 0.0);
  }
}

TEST_CASE("PyBullet Laikago URDF (meshes, continuous joints) loads", "[urdf][shared]") {
  const auto urdf = test::require_shared("robots/laikago-pybullet/laikago_toes_zup.urdf");
  const auto d = sim::load_urdf(urdf);
  CHECK(static_cast<int>(d.links.size()) == kLaikagoLinks);
  CHECK(d.num_movable_joints() == kLaikagoMovable);
  CHECK(count_fixed(d) == kLaikagoFixed);
  CHECK(d.total_mass_kg() == Approx(kLaikagoMass_kg).margin(kMassTolerance_kg));
  for (const auto& j : d.joints) {
    if (j.type == JointDescription::Type::kFixed) continue;
    CHECK(j.type == JointDescription::Type::kContinuous);
    CHECK_FALSE(j.has_position_limits);  // urdfdom's [0, 0] must not become limits
  }
  bool has_mesh = false;
  for (const auto& l : d.links)
    for (const auto& s : l.collisions) has_mesh |= s.type == Shape::Type::kMesh;
  CHECK(has_mesh);
}

// The limits of a continuous-joint URDF come from the robot YAML: a knee driven
// hard towards positive angles stops at the YAML's upper limit (0 rad).
TEST_CASE("robot YAML limits hold on both models", "[urdf][limits]") {
  std::vector<std::filesystem::path> robots = {test::source_dir() / "robots/laikago/laikago.yaml"};
  if (std::filesystem::exists(test::shared_dir() / "robots/laikago-pybullet/laikago_toes_zup.urdf"))
    robots.push_back(test::source_dir() / "tests/data/laikago_pybullet.yaml");
  // Bullet's limit is a Baumgarte-corrected constraint: it may sit a hair past the bound.
  constexpr double kLimitOvershoot_rad = 0.005;
  for (const auto& yaml : robots) {
    INFO(yaml);
    const sim::RobotConfig robot = app::load_robot(yaml);
    const auto d = sim::load_urdf(robot.urdf.path);
    sim::PhysicsOptions o;
    o.fixed_base = true;
    o.gravity_W.setZero();
    sim::Quadruped q(d, robot, o);
    q.reset(Vec3(0, 0, 1.0), Vec3(0.0, 0.5, -1.0));
    RobotCommand push;
    // 20 N m drives the knee into its upper limit (0 rad) at tens of rad/s.
    for (auto& c : push) c.tau = Vec3(0.0, 0.0, 20.0);
    for (int i = 0; i < 500; ++i) q.step(push);
    for (Leg leg : kAllLegs) CHECK(q.state().legs[index(leg)].q.z() < 0.0 + kLimitOvershoot_rad);
  }
}

TEST_CASE("robot YAML naming a joint the URDF lacks is refused", "[urdf][bad-input]") {
  sim::RobotConfig robot = app::load_robot(test::source_dir() / "robots/laikago/laikago.yaml");
  robot.legs[index(Leg::RL)].joints[2] = "RL_elbow";
  const auto d = sim::load_urdf(robot.urdf.path);
  try {
    sim::Quadruped q(d, robot, sim::PhysicsOptions{});
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    const std::string msg = e.what();
    CHECK_THAT(msg, Catch::Contains("laikago.yaml"));
    CHECK_THAT(msg, Catch::Contains("legs.RL.joints[2]"));
    CHECK_THAT(msg, Catch::Contains("RL_elbow"));
  }
}
