// The generated reference (app/cli/schema_doc.h, issue 24.2): each committed page
// docs/reference/<topic>.md is exactly what `quadsim schema <topic>` prints,
// and every key, summary key and log channel carries its line of meaning.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <set>

#include <yaml-cpp/yaml.h>

#include "app/config/config_io.h"
#include "app/config/run_config.h"
#include "app/cli/schema_doc.h"
#include "app/scenarios/summary_schema.h"
#include "quadsim_process.h"
#include "test_paths.h"

namespace quadsim {
namespace {

struct Outcome {
  int exit_code = -1;
  std::string out, err;
};

Outcome run_quadsim(const std::vector<std::string>& args, const std::string& scratch) {
  test::QuadsimProcess p(args, test::scratch_dir(scratch));
  REQUIRE(p.started());
  const int status = p.wait();
  REQUIRE(WIFEXITED(status));
  return {WEXITSTATUS(status), p.out(), p.err()};
}

// The first line where two texts differ, both versions, for a readable failure.
std::string first_difference(const std::string& committed, const std::string& printed) {
  std::istringstream a(committed), b(printed);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool more_a = static_cast<bool>(std::getline(a, la));
    const bool more_b = static_cast<bool>(std::getline(b, lb));
    if (!more_a && !more_b) return "the same lines (a difference in the final newline)";
    if (!more_a || !more_b || la != lb)
      return "line " + std::to_string(line) + ":\n  committed: " + (more_a ? la : "(end of file)") +
             "\n  printed:   " + (more_b ? lb : "(end of output)");
  }
}

void check_current(const std::string& topic) {
  const std::filesystem::path page = test::source_dir() / "docs/reference" / (topic + ".md");
  REQUIRE(std::filesystem::exists(page));
  const Outcome o = run_quadsim({"schema", topic}, "reference_" + topic);
  REQUIRE(o.exit_code == 0);
  CHECK(o.err.empty());
  const std::string committed = test::read_text(page);
  INFO(page.string() << " is stale; run scripts/regenerate_reference.sh. First difference at "
                     << first_difference(committed, o.out));
  CHECK(committed == o.out);
  // The page names the script that rewrites it, on its first line.
  CHECK_THAT(committed.substr(0, committed.find('\n')), Catch::Contains("scripts/regenerate_reference.sh"));
}

}  // namespace

TEST_CASE("docs/reference/config.md is what quadsim schema config prints", "[reference]") { check_current("config"); }
TEST_CASE("docs/reference/summary.md is what quadsim schema summary prints", "[reference]") { check_current("summary"); }
TEST_CASE("docs/reference/log.md is what quadsim schema log prints", "[reference]") { check_current("log"); }
TEST_CASE("docs/reference/cli.md is what quadsim schema cli prints", "[reference]") { check_current("cli"); }

TEST_CASE("every configuration key has a line of meaning beside its declaration", "[reference]") {
  std::vector<std::string> missing;
  const std::vector<app::ConfigKeyDoc> keys = app::config_keys();
  for (const app::ConfigKeyDoc& k : keys)
    if (k.doc.empty()) missing.push_back(k.file + ": " + k.path());
  INFO("keys whose v(...) has no trailing doc string:");
  for (const std::string& m : missing) INFO(m);
  CHECK(missing.empty());
  // All four files are walked, sections and the controller's inline keys included.
  std::set<std::string> files;
  for (const app::ConfigKeyDoc& k : keys) files.insert(k.file);
  CHECK(files == std::set<std::string>{"scenario", "robot", "gait", "sweep"});
  const auto has = [&](const std::string& file, const std::string& path) {
    return std::any_of(keys.begin(), keys.end(), [&](const app::ConfigKeyDoc& k) { return k.file == file && k.path() == path; });
  };
  CHECK(has("scenario", "locomotion.mpc.horizon_steps"));
  CHECK(has("scenario", "locomotion.commands[].vx_mps"));
  CHECK(has("scenario", "faults[].type"));
  CHECK(has("robot", "motor.gear_ratio"));
  CHECK(has("sweep", "axes[].range.scale"));
}

TEST_CASE("the config reference has every key config.resolved.yaml writes, with the struct's default and range", "[reference]") {
  // config.resolved.yaml is ConfigWriter over the same visit(): its keys are the reader's.
  std::set<std::string> documented;
  std::vector<app::ConfigKeyDoc> keys = app::config_keys();
  for (const app::ConfigKeyDoc& k : keys)
    if (k.file == "scenario") documented.insert(k.path());
  std::vector<std::string> undocumented;
  std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& n, const std::string& at) {
    for (const auto& kv : n) {
      const std::string path = at.empty() ? kv.first.Scalar() : at + "." + kv.first.Scalar();
      if (!documented.count(path)) undocumented.push_back(path);
      if (kv.second.IsMap()) walk(kv.second, path);
    }
  };
  walk(YAML::Load(config::to_yaml(app::RunConfig{})), "");
  INFO("written but not in the reference:");
  for (const std::string& u : undocumented) INFO(u);
  CHECK(undocumented.empty());
  CHECK(documented.size() > 200);

  const auto row = [&](const std::string& path) {
    const auto it = std::find_if(keys.begin(), keys.end(), [&](const app::ConfigKeyDoc& k) { return k.file == "scenario" && k.path() == path; });
    REQUIRE(it != keys.end());
    return *it;
  };
  const app::ConfigKeyDoc dt = row("physics.dt_s");
  CHECK(dt.default_value == config::number_text(sim::PhysicsSettings{}.dt_s));
  CHECK(dt.allowed == "[1e-05, 0.01]");
  CHECK(dt.unit == "s");
  CHECK(dt.type == "number");
  const app::ConfigKeyDoc terrain = row("terrain.type");
  CHECK(terrain.default_value == "flat");
  CHECK(terrain.names == std::vector<std::string>{"flat", "heightfield", "step", "slope", "stairs"});
  CHECK(row("initial.base_height_m").default_value == "unset");
  CHECK(row("locomotion.mpc.rate_hz").unit == "Hz");
  CHECK(row("terrain.stairs_count").allowed == "[1, 100]");
}

TEST_CASE("key units follow the name's suffix, the longest suffix first", "[reference]") {
  CHECK(app::unit_of("vx_mps") == "m/s");
  CHECK(app::unit_of("command_accel_mps2") == "m/s²");
  CHECK(app::unit_of("stand_kp_Nm_per_rad") == "N·m/rad");
  CHECK(app::unit_of("stand_kd_Nms_per_rad") == "N·m·s/rad");
  CHECK(app::unit_of("point_B_m") == "m");
  CHECK(app::unit_of("rate_hz") == "Hz");
  CHECK(app::unit_of("noise_density_rps_per_sqrt_hz") == "rad/s/√Hz");
  CHECK(app::unit_of("friction") == "");
  CHECK(app::unit_of("solver_iterations") == "");
}

TEST_CASE("the config reference lists each alternative's keys of a polymorphic section", "[reference]") {
  const std::string page = app::config_reference();
  CHECK_THAT(page, Catch::Contains("- `heightfield`: `amplitude_m`, `spacing_m`, `size_m`, `flat_radius_m`, `ramp_m`, `wavelength_m`"));
  CHECK_THAT(page, Catch::Contains("- `stairs`: `stairs_x_m`, `riser_m`, `tread_m`, `stairs_count`"));
  CHECK_THAT(page, Catch::Contains("- `locomotion`: `video`, `locomotion`, `terrain`"));
  CHECK_THAT(page, Catch::Contains("- `torque_factor`: `joint`, `value`"));
  CHECK_THAT(page, Catch::Contains("- `kalman`: `attitude_gain_per_s`"));
  CHECK_THAT(page, !Catch::Contains("**(no meaning given)**"));
}

TEST_CASE("every summary.json key of every scenario kind has a meaning", "[reference]") {
  std::vector<std::string> missing;
  for (app::ScenarioKind kind : {app::ScenarioKind::kStand, app::ScenarioKind::kLocomotion, app::ScenarioKind::kSwingLeg})
    for (const app::SummaryKey& k : app::summary_keys(kind))
      if (k.meaning.empty()) missing.push_back(std::string(app::kScenarioNames(kind)) + ": " + std::string(k.path));
  INFO("summary keys without a meaning (app/scenarios/summary_schema.cc):");
  for (const std::string& m : missing) INFO(m);
  CHECK(missing.empty());
  const std::string page = app::summary_reference();
  for (const app::SummaryKey& k : app::summary_keys(app::ScenarioKind::kLocomotion))
    CHECK_THAT(page, Catch::Contains("| `" + std::string(k.path) + "` |"));
}

TEST_CASE("every log.csv channel has a meaning and every meaning a channel", "[reference]") {
  std::set<std::string> used;
  std::vector<std::string> missing;
  for (const app::LogGroup& g : app::log_groups())
    for (const std::string& p : g.patterns) {
      used.insert(p);
      if (app::channel_meaning(p).empty()) missing.push_back(g.title + ": " + p);
    }
  INFO("channels without a meaning (app/cli/schema_doc.cc kChannelDocs):");
  for (const std::string& m : missing) INFO(m);
  CHECK(missing.empty());
  std::vector<std::string> stale;
  for (const std::string& p : app::documented_channel_patterns())
    if (!used.count(p)) stale.push_back(p);
  INFO("meanings of channels no scenario writes:");
  for (const std::string& s : stale) INFO(s);
  CHECK(stale.empty());
  CHECK(app::channel_pattern("RL_knee_qd_sensed_rps") == "<leg>_<joint>_qd_sensed_rps");
  CHECK(app::channel_pattern("hip_qdd_ref_rps2") == "<joint>_qdd_ref_rps2");
  CHECK(app::channel_pattern("FR_foothold_x_m") == "<leg>_foothold_x_m");
}

TEST_CASE("quadsim schema with an unknown or missing topic exits 2 with one line and prints nothing", "[reference]") {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"schema", "confg"}, std::vector<std::string>{"schema"}}) {
    const Outcome o = run_quadsim(args, "reference_bad_topic");
    CHECK(o.exit_code == 2);
    CHECK(o.out.empty());
    REQUIRE(!o.err.empty());
    CHECK(std::count(o.err.begin(), o.err.end(), '\n') == 1);
    CHECK_THAT(o.err, Catch::StartsWith("quadsim: error: command line: "));
  }
  const Outcome o = run_quadsim({"schema", "confg"}, "reference_bad_topic");
  CHECK_THAT(o.err, Catch::Contains("confg") && Catch::Contains("config"));
}

}  // namespace quadsim
