#include "app/scenarios/scenario.h"

#include "core/input_error.h"

namespace quadsim::app {

std::unique_ptr<Scenario> prepare(const RunConfig& config, const std::filesystem::path& config_path) {
  // The rules across fields, again: a config built or changed in code has not been through load_run_config.
  config.check();
  for (const auto& [kind, prepare_kind] : kScenarioKinds)
    if (kind == config.scenario) return prepare_kind(config, config_path);
  throw std::logic_error("scenario kind without an entry in kScenarioKinds (app/scenarios/scenario.h)");
}

namespace {

InputError no_robot(const char* what) {
  return input_error("scenario", what, "scenario swing_leg is one leg on a fixed base; a robot's state and commands need scenario stand or locomotion");
}

}  // namespace

RobotState Scenario::truth() const { throw no_robot("state"); }
quadsim::MotionCommand Scenario::command() const { throw no_robot("command"); }
void Scenario::set_command(const quadsim::MotionCommand&) { throw input_error("set_command", "scenario", "a stand takes no commands; expected scenario locomotion"); }
void Scenario::apply_push(const Vec3&, double, const Vec3&) { throw no_robot("apply_push"); }
void Scenario::set_state(const RobotState&) { throw no_robot("set_state"); }
const sim::Quadruped& Scenario::quadruped() const { throw no_robot("robot"); }

}  // namespace quadsim::app
