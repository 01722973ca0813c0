#include "harnesses.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include <unistd.h>

#include "app/config/config_io.h"
#include "app/config/run_config.h"
#include "app/sweep/sweep_expr.h"
#include "controllers/locomotion/gait.h"
#include "core/input_error.h"
#include "sim/quadruped.h"
#include "sim/urdf.h"

namespace quadsim::fuzz {
namespace {

// Enough physics steps for contacts, joint limits and the solver to engage.
constexpr int kSteps = 10;
// Gait cycles sampled, and samples per cycle (phase boundaries fall between).
constexpr int kGaitCycles = 3;
constexpr int kGaitSamplesPerCycle = 64;
// --set lines read from one scenario input (more adds nothing but time).
constexpr std::size_t kMaxOverrides = 8;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "quadsim fuzz: check failed: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

// One scratch directory per process: fuzzers and ctest may run side by side.
const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("quadsim-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

void write_file(const std::filesystem::path& file, std::string_view text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) fail("cannot write " + file.string());
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Splits at the first separator: (before, after); after is empty without one.
std::pair<std::string_view, std::string_view> split(std::string_view text, std::string_view separator) {
  const std::size_t at = text.find(separator);
  if (at == std::string_view::npos) return {text, {}};
  return {text.substr(0, at), text.substr(at + separator.size())};
}

}  // namespace

int scenario(const std::uint8_t* data, std::size_t size) {
  const auto [yaml, set_lines] = split({reinterpret_cast<const char*>(data), size}, kSetSeparator);
  std::vector<std::string> overrides;
  std::stringstream lines{std::string(set_lines)};
  for (std::string line; overrides.size() < kMaxOverrides && std::getline(lines, line);) overrides.push_back(line);

  const std::filesystem::path file = scratch() / "scenario.yaml";
  write_file(file, yaml);
  app::RunConfig first;
  try {
    first = app::load_run_config(file, overrides);
  } catch (const InputError&) {
    return 0;
  }
  // As run_common.cc writes config.resolved.yaml (beside the input, so relative paths resolve alike).
  const std::string resolved = config::to_yaml(first);
  const std::filesystem::path resolved_file = scratch() / "config.resolved.yaml";
  write_file(resolved_file, resolved);
  app::RunConfig second;
  try {
    second = app::load_run_config(resolved_file);
  } catch (const InputError& e) {
    fail(std::string("the resolved YAML of an accepted config is rejected: ") + e.what() + "\n" + resolved);
  }
  const std::string again = config::to_yaml(second);
  if (again != resolved) fail("the resolved YAML does not read back to the same values:\n" + resolved + "---\n" + again);
  return 0;
}

int robot(const std::uint8_t* data, std::size_t size) {
  const auto [yaml, urdf] = split({reinterpret_cast<const char*>(data), size}, kUrdfSeparator);
  write_file(scratch() / "robot.urdf", urdf);
  const std::filesystem::path file = scratch() / "robot.yaml";
  write_file(file, yaml);
  try {
    // As app/plant/quadruped_plant.cc's load_quadruped, with default physics.
    const sim::RobotConfig robot = app::load_robot(file);
    const RobotDescription description = sim::load_urdf(robot.urdf.path);
    if (description.find_link(robot.base_link) != 0) return 0;  // load_quadruped's InputError
    sim::Quadruped quadruped(description, robot, sim::PhysicsOptions{});
    quadruped.reset(Vec3(0.0, 0.0, *robot.nominal.drop_height_m), robot.standing_pose_rad);
    for (int i = 0; i < kSteps; ++i) {
      quadruped.step(RobotCommand{});
      (void)quadruped.state();
    }
  } catch (const InputError&) {
    return 0;
  }
  return 0;
}

int gait(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = scratch() / "gait.yaml";
  write_file(file, {reinterpret_cast<const char*>(data), size});
  Gait g;
  try {
    g = app::load_gait(file);
  } catch (const InputError&) {
    return 0;
  }
  try {
    validate(g);
  } catch (const std::invalid_argument& e) {
    fail(std::string("load_gait accepted a gait the scheduler rejects: ") + e.what());
  }
  const GaitScheduler scheduler(g);
  for (Leg leg : kAllLegs) {
    const double dt_s = g.cycle_s(leg) / kGaitSamplesPerCycle;
    if (!(dt_s > 0.0) || !std::isfinite(dt_s)) fail("leg " + std::string(name(leg)) + ": cycle " + std::to_string(g.cycle_s(leg)) + " s");
    for (int k = 0; k < kGaitCycles * kGaitSamplesPerCycle; ++k) {
      const LegSchedule s = scheduler.at(leg, k * dt_s);
      // A leg with duty factor 1 never swings: its stance alone may last forever.
      const bool endless_ok = g.duty_factor[index(leg)] == 1.0 && s.phase == LegPhase::kStance;
      const bool remaining_ok = s.remaining_s >= 0.0 && (std::isfinite(s.remaining_s) || endless_ok);
      if (!std::isfinite(s.elapsed_s) || s.elapsed_s < 0.0 || !remaining_ok)
        fail("leg " + std::string(name(leg)) + " at t " + std::to_string(k * dt_s) + " s: elapsed " +
             std::to_string(s.elapsed_s) + " s, remaining " + std::to_string(s.remaining_s) + " s");
    }
  }
  return 0;
}

int criterion(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // Every message names a column inside the text, or one past its end.
  auto check_message = [&](const app::CriterionError& e) {
    const std::string what = e.what();
    int column = 0;
    if (std::sscanf(what.c_str(), "column %d: ", &column) != 1 || column < 1 ||
        column > static_cast<int>(size) + 1)
      fail("criterion error without a valid column: " + what);
  };
  // A value per key from its first letter: every type, NaN, and a missing key.
  const app::CriterionLookup lookup = [](const std::string& key) -> std::optional<app::Value> {
    switch (key.front()) {
      case 'b': return app::Value(true);
      case 'f': return app::Value(false);
      case 's': return app::Value(std::string("trot"));
      case 'n': return app::Value(std::nan(""));
      case 'i': return app::Value(HUGE_VAL);
      case 'm': return std::nullopt;
      default: return app::Value(0.5);
    }
  };
  std::optional<app::Criterion> parsed;
  try {
    parsed = app::Criterion::parse(text);
  } catch (const app::CriterionError& e) {
    check_message(e);
    return 0;
  }
  const app::Criterion& c = *parsed;
  if (c.text() != text) fail("criterion text() differs from its input");
  for (const std::string& key : c.identifiers())
    if (key.empty() || text.find(key) == std::string_view::npos) fail("criterion identifier not in its text: " + key);
  const app::Criterion again = app::Criterion::parse(text);
  if (again.identifiers() != c.identifiers()) fail("two parses of one criterion list different identifiers");
  // Evaluation outcome as text ("true", "false" or the message), which must not depend on the parse.
  auto outcome = [&](const app::Criterion& criterion) -> std::string {
    try {
      return criterion.evaluate(lookup) ? "true" : "false";
    } catch (const app::CriterionError& e) {
      check_message(e);
      return e.what();
    }
  };
  const std::string first = outcome(c);
  const std::string second = outcome(again);
  if (first != second) fail("criterion evaluated twice: '" + first + "' then '" + second + "'");
  return 0;
}

std::string robot_input(const std::filesystem::path& robot_yaml) {
  // The top-level "urdf: <path>" line, as the shipped robot YAMLs write it.
  std::stringstream in(read_text(robot_yaml));
  std::string yaml, urdf_text;
  constexpr std::string_view kKey = "urdf:";
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(kKey, 0) == 0 && urdf_text.empty()) {
      std::stringstream value(line.substr(kKey.size()));
      std::string path;
      value >> path;
      urdf_text = read_text(robot_yaml.parent_path() / path);
      line = "urdf: robot.urdf";
    }
    yaml += line + "\n";
  }
  if (!yaml.empty()) yaml.pop_back();  // the separator brings its own newline
  return yaml + std::string(kUrdfSeparator) + urdf_text;
}

}  // namespace quadsim::fuzz
