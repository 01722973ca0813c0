// One controller, three quadrupeds, data files only: the Unitree A1
// (robots/a1) and the third-party PyBullet Laikago (tests/data, URDF in
// ../shared) stand, trot and turn under the shipped configs with nothing but
// `robot=` changed, and every shipped locomotion config runs on each of them.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "app/run.h"
#include "app/run_config.h"
#include "test_paths.h"

using namespace quadsim;

namespace {

// Issue 11's acceptance bands: mean over the evaluation window within 10 % of the command.
constexpr double kSpeedBand = 0.10;
// The A1 stands on its pose's 0.290 m less the toes' sinkage and the joint PD's sag under load.
constexpr double kA1StandHeight_m = 0.290;
constexpr double kStandHeightBand_m = 0.01;
constexpr double kStandTilt_rad = 0.05;

std::filesystem::path a1() { return test::source_dir() / "robots/a1/a1.yaml"; }
std::filesystem::path pybullet_laikago() {
  test::require_shared("robots/laikago-pybullet/laikago_toes_zup.urdf");
  return test::source_dir() / "tests/data/laikago_pybullet.yaml";
}

app::RunResult run(const std::string& config, const std::filesystem::path& robot, const std::string& scratch,
                   std::vector<std::string> overrides = {}) {
  overrides.push_back("robot=" + robot.string());
  overrides.push_back("locomotion.plots=false");
  app::RunOptions o;
  o.config_path = test::source_dir() / "configs" / config;
  o.out_dir = test::scratch_dir(scratch);
  o.progress = false;
  return app::run_scenario(app::load_run_config(o.config_path, overrides), o);
}

void check_trot_and_turn(const std::filesystem::path& robot, const std::string& name) {
  SECTION("trot at 0.5 m/s for 10 s") {
    const app::RunResult r = run("trot.yaml", robot, name + "_trot");
    INFO(r.summary.dump(2));
    REQUIRE_FALSE(r.summary["fell"].get<bool>());
    const double cmd = r.summary["vx_cmd_mps"].get<double>();
    CHECK(cmd == Approx(0.5));
    CHECK(std::abs(r.summary["vx_mean_mps"].get<double>() - cmd) <= kSpeedBand * cmd);
  }
  SECTION("turn in place at 0.8 rad/s") {
    const app::RunResult r = run("turn.yaml", robot, name + "_turn");
    INFO(r.summary.dump(2));
    REQUIRE_FALSE(r.summary["fell"].get<bool>());
    const double cmd = r.summary["yaw_rate_cmd_rps"].get<double>();
    CHECK(cmd == Approx(0.8));
    CHECK(std::abs(r.summary["yaw_rate_mean_rps"].get<double>() - cmd) <= kSpeedBand * cmd);
  }
}

TEST_CASE("the A1 stands 10 s on its own nominal figures", "[closed-loop][robots][a1]") {
  const app::RunResult r = run("stand.yaml", a1(), "a1_stand", {"duration_s=10"});
  INFO(r.summary.dump(2));
  REQUIRE_FALSE(r.summary["fell"].get<bool>());
  CHECK(std::abs(r.summary["base_height_mean_m"].get<double>() - kA1StandHeight_m) <= kStandHeightBand_m);
  CHECK(r.summary["max_tilt_rad"].get<double>() < kStandTilt_rad);
}

TEST_CASE("the A1 trots and turns with the Laikago's configs", "[closed-loop][robots][a1]") {
  check_trot_and_turn(a1(), "a1");
}

TEST_CASE("the PyBullet Laikago trots and turns", "[closed-loop][robots][shared]") {
  check_trot_and_turn(pybullet_laikago(), "pybullet");
}

TEST_CASE("the MPC's body comes from the robot model unless the config overrides it", "[closed-loop][robots]") {
  // The A1's URDF masses sum to 12.453 kg (scripts/make_a1_urdf.py); the Laikago's to 25.567 kg.
  constexpr double kMassTol_kg = 1e-9;
  const app::RunResult a = run("trot.yaml", a1(), "a1_body", {"duration_s=0.1"});
  CHECK(std::abs(a.summary["mpc_mass_kg"].get<double>() - 12.453) <= kMassTol_kg);
  CHECK(a.summary["mpc_body_source"] == "robot model (URDF)");
  const app::RunResult o = run("trot.yaml", a1(), "a1_body_override", {"duration_s=0.1", "locomotion.mpc.mass_kg=11"});
  CHECK(o.summary["mpc_mass_kg"].get<double>() == 11.0);
  CHECK(o.summary["mpc_body_source"] == "config (locomotion.mpc overrides)");
}

// Every shipped locomotion config, on each robot, with only robot= changed: it
// resolves, starts and steps (a fall is a result, not an error). 2 s each keeps
// the case short; the stand, trot and turn cases above run the full length.
TEST_CASE("every shipped locomotion config runs on the A1 and the PyBullet Laikago", "[closed-loop][robots]") {
  std::vector<std::string> configs;
  for (const auto& entry : std::filesystem::directory_iterator(test::source_dir() / "configs")) {
    if (entry.path().extension() != ".yaml") continue;
    if (app::load_run_config(entry.path()).scenario != app::ScenarioKind::kLocomotion) continue;
    configs.push_back(entry.path().filename().string());
  }
  REQUIRE(configs.size() >= 10);
  for (const auto& robot : {a1(), pybullet_laikago()}) {
    for (const std::string& config : configs) {
      INFO(config << " on " << robot);
      const app::RunResult r = run(config, robot, "every_config", {"duration_s=2"});
      CHECK_FALSE(r.diverged);
      CHECK(r.summary["robot_path"] == std::filesystem::absolute(robot).string());
      CHECK(r.summary["steps"].get<long>() > 0);
    }
  }
}

}  // namespace
