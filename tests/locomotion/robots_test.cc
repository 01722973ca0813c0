// One controller, three quadrupeds, data files only: the Unitree A1
// (robots/a1) and the third-party PyBullet Laikago (tests/data, URDF in
// ../shared) stand, trot and turn under the shipped configs with nothing but
// `robot=` changed, and every shipped locomotion config runs on each of them.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "app/run/run.h"
#include "app/config/run_config.h"
#include "app/scenarios/scenario.h"
#include "app/simulation/simulation_impl.h"
#include "core/input_error.h"
#include "golden_log.h"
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
    // Not a drift: the A1's -2.75 cm/s of vx is its base origin circling a point 4 cm
    // beside it (docs/design/locomotion.md); over 15 s it stays within 8 cm of the start.
    constexpr double kMaxWander_m = 0.10;
    const test::CsvTable log = test::read_csv(std::filesystem::path(QUADSIM_BINARY_DIR) / "test_scratch" / (name + "_turn") / "log.csv");
    const auto col = [&](const char* c) { return static_cast<std::size_t>(std::find(log.channels.begin(), log.channels.end(), c) - log.channels.begin()); };
    double wander_m = 0.0;
    for (const auto& row : log.rows) wander_m = std::max(wander_m, std::hypot(row[col("base_x_m")], row[col("base_y_m")]));
    INFO("furthest from the start: " << wander_m << " m");
    CHECK(wander_m <= kMaxWander_m);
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
  CHECK(a.summary["mpc_body_source"] == "robot model (URDF): whole mass, trunk inertia");
  const app::RunResult o = run("trot.yaml", a1(), "a1_body_override", {"duration_s=0.1", "locomotion.mpc.mass_kg=11"});
  CHECK(o.summary["mpc_mass_kg"].get<double>() == 11.0);
  CHECK(o.summary["mpc_body_source"] == "config (locomotion.mpc overrides)");
}

TEST_CASE("the MPC's body inertia: the trunk's by default, the whole robot's at its standing pose on request",
          "[closed-loop][robots]") {
  // The A1's trunk is 10 % of its composite inertia about x (0.0159 against 0.149 kg m^2);
  // the Laikago's 35 % (0.22 against 0.630). Both measured in docs/design/locomotion.md: the
  // composite body is worse on both robots, so the trunk's stays the default.
  constexpr double kInertiaTol_kgm2 = 1e-4;
  const app::RunResult t = run("trot.yaml", a1(), "a1_inertia_trunk", {"duration_s=0.1"});
  CHECK(std::abs(t.summary["mpc_inertia_kgm2"][0].get<double>() - 0.0158533) <= kInertiaTol_kgm2);
  const app::RunResult c = run("trot.yaml", a1(), "a1_inertia_composite",
                               {"duration_s=0.1", "locomotion.mpc.body_inertia=composite"});
  CHECK(std::abs(c.summary["mpc_inertia_kgm2"][0].get<double>() - 0.1493) <= kInertiaTol_kgm2);
  CHECK(std::abs(c.summary["mpc_inertia_kgm2"][3].get<double>() - 0.3730) <= kInertiaTol_kgm2);
  CHECK(c.summary["mpc_body_source"] == "robot model (URDF): whole mass, composite inertia");
}

// The robots' nominal.drop_height_m puts the toes just above the ground at the
// standing pose. The Laikago's 0.48 m put them 5.8 mm inside it (Bullet popped
// them out at the first step) and the A1's 0.32 m dropped it 30 mm, which its
// legs counted as four lost contacts at t = 0.02 s.
constexpr double kMaxStartClearance_m = 0.5e-3;
TEST_CASE("every robot starts with its toes on the ground: not inside it, not dropped", "[closed-loop][robots]") {
  const std::vector<std::pair<std::filesystem::path, double>> robots{
      {test::source_dir() / "robots/laikago/laikago.yaml", 0.03}, {a1(), 0.02}, {pybullet_laikago(), 0.03}};
  for (const auto& [robot, foot_radius_m] : robots) {
    INFO(robot);
    const app::RunResult r = run("trot.yaml", robot, "start_" + robot.stem().string(), {"duration_s=1", "log.rate_hz=1000"});
    const test::CsvTable log = test::read_csv(std::filesystem::path(QUADSIM_BINARY_DIR) / "test_scratch" / ("start_" + robot.stem().string()) / "log.csv");
    const auto column = [&](const std::string& name) {
      const auto it = std::find(log.channels.begin(), log.channels.end(), name);
      REQUIRE(it != log.channels.end());
      return static_cast<std::size_t>(it - log.channels.begin());
    };
    for (const char* leg : {"FR", "FL", "RR", "RL"}) {
      const double clearance_m = log.rows.front()[column(std::string(leg) + "_foot_z_m")] - foot_radius_m;
      INFO(leg << " toe clearance at t = 0: " << clearance_m << " m");
      CHECK(clearance_m >= 0.0);
      CHECK(clearance_m <= kMaxStartClearance_m);
    }
    CHECK(r.summary["lost_contacts"].get<long>() == 0);
  }
}

TEST_CASE("a start height that puts the feet inside the ground is refused, naming its key", "[robots]") {
  const std::filesystem::path config = test::source_dir() / "configs/trot.yaml";
  try {
    app::prepare(app::load_run_config(config, {"initial.base_height_m=0.45"}), config);
    FAIL("no error");
  } catch (const InputError& e) {
    INFO(e.what());
    CHECK(std::string(e.what()).find("initial.base_height_m") != std::string::npos);
    CHECK(std::string(e.what()).find("inside the ground") != std::string::npos);
    CHECK(std::string(e.what()).find("expected at least 0.485") != std::string::npos);
  }
  CHECK_NOTHROW(app::prepare(app::load_run_config(config, {"initial.base_height_m=0.6"}), config));  // a drop is fine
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
