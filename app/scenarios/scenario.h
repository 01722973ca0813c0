// A scenario is its setup and its summary; app/plant/simulate.h is the loop and
// quadsim::Simulation (include/quadsim/simulation.h) drives it.
//
// prepare() loads and checks every input of a config (robot, URDF, meshes,
// gaits, references) and builds the plant and the controller without writing
// anything; `quadsim validate` is prepare() plus describe(), `quadsim run` is
// a Simulation stepped to the end, so every check one makes the other makes.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/run/run.h"
#include "app/plant/simulate.h"
#include "quadsim/controller.h"
#include "quadsim/simulation.h"

namespace quadsim::app {

// What a Simulation's user adds to a scenario: controllers and observers of
// the public API (include/quadsim/), and who asks the loop to stop.
struct UserParts {
  std::shared_ptr<quadsim::Controller> controller;
  std::shared_ptr<quadsim::SwingController> swing_controller;
  std::vector<std::shared_ptr<quadsim::Observer>> observers;
  std::function<std::optional<std::string>()> interrupted;  // why to stop now, or nothing
  bool progress = false;  // the progress line on stderr
};

class Scenario {
 public:
  virtual ~Scenario() = default;
  // One line for `validate`: what would run.
  virtual std::string describe() const = 0;
  // More lines for `validate`, each printed as it is (e.g. a locomotion run's command segments).
  virtual std::vector<std::string> details() const { return {}; }

  // Puts the world at its start and wires the loop: the evaluator, the user's
  // parts, and with options the out directory's outputs (it is created and
  // locked, config.resolved.yaml written; log.csv, the video and the progress
  // line attached). Called once, before the first step.
  virtual void start(const UserParts& user, const RunOptions* outputs) = 0;
  // After start(): one more observer of the user's, after the others.
  virtual void add_user_observer(std::shared_ptr<quadsim::Observer> observer) = 0;
  // One step of the loop (app/plant/simulate.h).
  virtual std::optional<Stop> step() = 0;
  // The divergence check of the state reached.
  virtual std::optional<Stop> check() = 0;
  virtual const LoopResult& loop() const = 0;
  virtual double time_s() const = 0;
  // Fell: the time it first fell, < 0 if it did not.
  virtual double fell_at_s() const { return -1.0; }
  // The scenario's own figures of the run so far into the summary.
  virtual void add_figures(Summary& summary) const = 0;
  // Ends the progress line; with outputs, makes what comes at the end (plots,
  // the video), their keys into the summary. Returns whether a video was asked
  // for and failed.
  virtual bool finish_outputs(Summary& summary, const RunOptions* outputs) = 0;

  // The robot scenarios' state and commands (stand, locomotion); the others
  // throw InputError saying what they have instead.
  virtual RobotState truth() const;
  virtual quadsim::MotionCommand command() const;
  virtual void set_command(const quadsim::MotionCommand& command);
  virtual void apply_push(const Vec3& force_W, double duration_s, const Vec3& point_B);
  virtual void set_state(const RobotState& state);
  virtual const sim::Quadruped& quadruped() const;
};

// Throws InputError for any bad input (RunConfig::check() first); nothing is written.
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
