// Whole runs: outputs, determinism, overrides, divergence reporting.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <thread>

#include "app/run/run.h"
#include "app/config/config_io.h"
#include "app/config/run_config.h"
#include "app/simulation/simulation_impl.h"
#include "test_paths.h"

using namespace quadsim;

namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

app::RunResult run_stand(const std::filesystem::path& out, std::vector<std::string> overrides) {
  app::RunOptions o;
  o.config_path = test::source_dir() / "configs/stand.yaml";
  o.out_dir = out;
  o.progress = false;
  return app::run_scenario(app::load_run_config(o.config_path, overrides), o);
}

}  // namespace

TEST_CASE("stand run writes resolved config, log and summary", "[run]") {
  const auto dir = test::scratch_dir("stand_outputs");
  const auto r = run_stand(dir, {"duration_s=2", "log.rate_hz=50"});
  CHECK_FALSE(r.fell);
  CHECK_FALSE(r.diverged);
  const auto summary = nlohmann::json::parse(read(dir / "summary.json"));
  for (const char* key : {"sim_time_s", "wall_time_s", "real_time_factor", "fell", "base_height_mean_m",
                          "base_height_std_m", "max_tilt_rad", "git_revision", "config_path"})
    CHECK(summary.contains(key));
  CHECK(summary["sim_time_s"].get<double>() == Approx(2.0));
  // The process's CPU over the loop: some, and no more than its cores could give in its wall time.
  const double cpu_s = summary.at("cpu_time_s").get<double>();
  CHECK(cpu_s > 0.0);
  CHECK(cpu_s <= summary["wall_time_s"].get<double>() * std::thread::hardware_concurrency() + 0.01);
  // 50 Hz for 2 s: 100 rows (t = 0 .. 1.98 s, the states a control was computed from) plus the header.
  const std::string log = read(dir / "log.csv");
  CHECK(std::count(log.begin(), log.end(), '\n') == 101);
  CHECK(log.rfind("time_s,base_x_m,", 0) == 0);
  // The resolved config is itself a valid config, and resolves to the same text.
  const auto resolved = dir / "config.resolved.yaml";
  const app::RunConfig again = app::load_run_config(resolved);
  const std::string text = read(resolved);
  CHECK(text.substr(text.find('\n') + 1) == config::to_yaml(again));
  CHECK(again.duration_s == 2.0);
  CHECK(again.log.rate_hz == 50.0);
}

TEST_CASE("two identical runs give bit-identical logs", "[run][determinism]") {
  const auto a = test::scratch_dir("determinism_a");
  const auto b = test::scratch_dir("determinism_b");
  run_stand(a, {"duration_s=2", "log.rate_hz=1000"});
  run_stand(b, {"duration_s=2", "log.rate_hz=1000"});
  const std::string la = read(a / "log.csv");
  REQUIRE(la.size() > 100000);
  CHECK(la == read(b / "log.csv"));
}

TEST_CASE("a diverging simulation stops and says when and where", "[run][divergence]") {
  const auto dir = test::scratch_dir("divergence");
  std::ifstream in(test::source_dir() / "robots/laikago/laikago.yaml");
  std::string robot((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  robot.replace(robot.find("urdf: laikago.urdf"), 18, "urdf: " + (test::source_dir() / "robots/laikago/laikago.urdf").string());
  robot.replace(robot.find("torque_limit_Nm: [100.0, 100.0, 100.0]"), 38, "torque_limit_Nm: [1e9, 1e9, 1e9]");
  robot.replace(robot.find("velocity_limit_rps: [100.0, 100.0, 100.0]"), 41, "velocity_limit_rps: [1e9, 1e9, 1e9]");
  std::ofstream(dir / "robot.yaml") << robot;
  // Explicit joint damping far beyond the step's stability limit (kd dt / I >> 2) must blow up.
  std::ofstream(dir / "run.yaml") << "robot: robot.yaml\nduration_s: 2\nphysics: {dt_s: 0.005}\n"
                                     "stand: {kd_Nms_per_rad: [2000, 2000, 2000]}\nevaluation: {stop_on_fall: false}\n";
  app::RunOptions o;
  o.config_path = dir / "run.yaml";
  o.out_dir = dir / "out";
  o.progress = false;
  const auto r = app::run_scenario(app::load_run_config(o.config_path), o);
  REQUIRE(r.diverged);
  CHECK(r.summary["diverged_at_s"].get<double>() < 2.0);
  CHECK_THAT(r.summary["diverged_where"].get<std::string>(), Catch::Contains("joint") || Catch::Contains("base"));
  // What was written stays readable: the summary parses and the log has whole rows.
  CHECK(nlohmann::json::parse(read(o.out_dir / "summary.json"))["diverged"] == true);
  const std::string log = read(o.out_dir / "log.csv");
  CHECK(log.back() == '\n');
}

TEST_CASE("ERRATA 10: the MPC plans 10 steps of 0.025 s (0.25 s), not 10 x 0.25 s", "[errata][mpc]") {
  const app::LocomotionConfig defaults;
  CHECK(defaults.controller.mpc.horizon_steps == 10);
  CHECK(defaults.controller.mpc.dt_s == 0.025);
  const app::RunConfig trot = app::load_run_config(test::source_dir() / "configs/trot.yaml");
  CHECK(trot.locomotion.controller.mpc.horizon_steps * trot.locomotion.controller.mpc.dt_s == Approx(0.25));
}

// Issue 12: events of one physics step (a touchdown flagged early or late, an MPC solve) reach the
// 100 Hz log: a row covers every step since the previous one, so the log counts what the summary counts.
TEST_CASE("the log's event columns count every event, whatever the log rate", "[run][log]") {
  const auto out = test::scratch_dir("run_log_events");
  app::RunOptions o;
  o.config_path = test::source_dir() / "configs/trot.yaml";
  o.out_dir = out;
  o.progress = false;
  const app::RunResult r =
      app::run_scenario(app::load_run_config(o.config_path, {"duration_s=3.001", "locomotion.plots=false",
                                                             // believing the ground 3 mm low makes every foot land
                                                             // ~12 ms early at 0.25 m/s: events to count
                                                             "locomotion.foot_sinkage_m=0"}), o);
  std::istringstream log(read(out / "log.csv"));
  std::string line;
  std::getline(log, line);
  std::vector<std::string> names;
  {
    std::istringstream h(line);
    for (std::string n; std::getline(h, n, ',');) names.push_back(n);
  }
  double solves = 0, early = 0, lost = 0;
  while (std::getline(log, line)) {
    std::istringstream row(line);
    std::string cell;
    for (std::size_t i = 0; i < names.size() && std::getline(row, cell, ','); ++i) {
      const double v = std::stod(cell);
      if (names[i] == "mpc_solves_count") solves += v;
      if (names[i].ends_with("_early_contact_bool")) early += v;
      if (names[i].ends_with("_lost_contact_bool")) lost += v;
    }
  }
  // The summary counts over the whole run; 3001 steps make the last step a logged row, so the rows cover every step.
  CHECK(solves == r.summary["mpc_solves"].get<double>());
  CHECK(early + lost == r.summary["early_contacts"].get<double>() + r.summary["lost_contacts"].get<double>());
  CHECK(early == r.summary["early_contacts"].get<double>());
  CHECK(early > 0);  // the early touch-downs are flagged in the rows, not lost between them
}
