// A scenario is its setup and its summary; app/simulate.h is the loop.
//
// prepare() loads and checks every input of a config (robot, URDF, meshes,
// gaits, references) and builds the plant and the controller without writing
// anything; `quadsim validate` is prepare() plus describe(), `quadsim run` is
// prepare() plus run(), so every check one makes the other makes.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "app/run.h"

namespace quadsim::app {

class Scenario {
 public:
  virtual ~Scenario() = default;
  // One line for `validate`: what would run.
  virtual std::string describe() const = 0;
  // More lines for `validate`, each printed as it is (e.g. a locomotion run's command segments).
  virtual std::vector<std::string> details() const { return {}; }
  // Steps the loop, writes the out directory (config.resolved.yaml, log.csv,
  // plots, summary.json last) and returns the summary.
  virtual RunResult run(const RunOptions& options) = 0;
};

// Throws InputError for any bad input; nothing is written.
std::unique_ptr<Scenario> prepare(const RunConfig& config, const std::filesystem::path& config_path);

// The scenario kinds, each in app/scenario_<kind>.cc (app/CMakeLists.txt
// compiles every such file): a new kind is its file plus one line here.
using PrepareFn = std::unique_ptr<Scenario> (*)(const RunConfig&, const std::filesystem::path&);
std::unique_ptr<Scenario> prepare_stand(const RunConfig& config, const std::filesystem::path& config_path);
std::unique_ptr<Scenario> prepare_locomotion(const RunConfig& config, const std::filesystem::path& config_path);
std::unique_ptr<Scenario> prepare_swing_leg(const RunConfig& config, const std::filesystem::path& config_path);
// Whether a kind has a world to film: the swing-leg experiment (a leg on a
// fixed base, possibly no Bullet at all) records no video, frames or
// snapshots, and refuses them rather than ignoring them (issue 13).
inline constexpr bool records_video(ScenarioKind kind) { return kind != ScenarioKind::kSwingLeg; }
inline constexpr std::pair<ScenarioKind, PrepareFn> kScenarioKinds[] = {
    {ScenarioKind::kStand, prepare_stand},
    {ScenarioKind::kLocomotion, prepare_locomotion},
    {ScenarioKind::kSwingLeg, prepare_swing_leg},
};

}  // namespace quadsim::app
