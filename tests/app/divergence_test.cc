// The plant's divergence check (app/plant/quadruped_plant.h): non-finite or exploding
// state is divergence; distance travelled is not.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "app/plant/quadruped_plant.h"
#include "app/config/run_config.h"
#include "test_paths.h"

using namespace quadsim;

namespace {

// A Laikago on flat ground (height 0), standing where reset puts it.
struct StandingLaikago {
  StandingLaikago() {
    app::RunConfig config;
    config.robot.path = test::source_dir() / "robots/laikago/laikago.yaml";
    quadruped = app::load_quadruped(config, sim::Terrain{});
    quadruped->reset(Vec3(0.0, 0.0, 0.48), quadruped->config().standing_pose_rad);
    plant = std::make_unique<app::QuadrupedPlant>(*quadruped, std::vector<app::PushConfig>{}, app::EstimationConfig{}, 0);
    state = plant->state();
  }
  std::unique_ptr<sim::Quadruped> quadruped;
  std::unique_ptr<app::QuadrupedPlant> plant;
  RobotState state;
};

}  // namespace

TEST_CASE("a healthy state far from the origin is not divergence", "[divergence]") {
  StandingLaikago robot;
  RobotState s = robot.state;
  REQUIRE_FALSE(robot.plant->divergence(s));
  // Issue 13: a healthy 2168 s trot was reported as diverged at x = 1000 m.
  for (const Vec3& p_W : {Vec3(5000.0, 0.0, 0.45), Vec3(-2.0e4, 3.0e4, 0.45), Vec3(1.0e6, 0.0, 0.45)}) {
    s.base.p_W = p_W;
    s.base.v_W = Vec3(1.5, -0.3, 0.1);     // a brisk trot
    s.base.omega_W = Vec3(0.5, 0.5, 2.0);  // turning, rocking
    CHECK_FALSE(robot.plant->divergence(s));
  }
  // A real fall tumbles, fast but within physics: not divergence either (it is a fall).
  s.base.v_W = Vec3(0.0, 0.0, -20.0);
  s.base.omega_W = Vec3(30.0, -30.0, 10.0);
  CHECK_FALSE(robot.plant->divergence(s));
}

TEST_CASE("a non-finite or exploding state is divergence, naming the base", "[divergence]") {
  StandingLaikago robot;
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  auto diverged = [&](auto change) {
    RobotState s = robot.state;
    s.base.p_W.x() = 5000.0;  // far away, as in a long run
    change(s);
    const auto where = robot.plant->divergence(s);
    return where && where->find("base") == 0;
  };
  CHECK(diverged([&](RobotState& s) { s.base.p_W.x() = kNan; }));
  CHECK(diverged([&](RobotState& s) { s.base.p_W.y() = kInf; }));
  CHECK(diverged([&](RobotState& s) { s.base.v_W.x() = 1e3; }));            // 1 km/s
  CHECK(diverged([&](RobotState& s) { s.base.v_W.z() = kNan; }));
  CHECK(diverged([&](RobotState& s) { s.base.omega_W.y() = 5e2; }));        // 80 turns a second
  CHECK(diverged([&](RobotState& s) { s.base.omega_W.z() = -kInf; }));
  CHECK(diverged([&](RobotState& s) { s.base.p_W.z() = -5.0; }));           // through the ground
  // A joint's explosion names the joint.
  RobotState s = robot.state;
  s.legs[0].qd[1] = 1e5;
  const auto where = robot.plant->divergence(s);
  REQUIRE(where);
  CHECK_THAT(*where, Catch::StartsWith("joint"));
}
