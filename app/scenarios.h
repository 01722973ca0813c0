// One runner per scenario kind; run_scenario (run.cc) picks by config.scenario.
#pragma once

#include "app/run.h"
#include "sim/quadruped.h"

namespace quadsim::app {

sim::PhysicsOptions physics_options(const PhysicsConfig& physics);
// Loads the robot YAML and URDF of a config into a simulated quadruped (throws InputError).
sim::Quadruped load_quadruped(const RunConfig& config, sim::RobotConfig& robot);

// The quadruped dropped from the initial height, joint PD to the standing pose.
RunResult run_stand(const RunConfig& config, const RunOptions& options);

// One thesis leg on a fixed base tracks a circle with a swing law (Sect. 3.2);
// plant analytic (RK4) or Bullet. Writes log.csv, plots, summary.json.
RunResult run_swing_leg(const RunConfig& config, const RunOptions& options);
// Loads and checks everything run_swing_leg needs without running; returns a
// one-line description (throws InputError).
std::string validate_swing_leg(const RunConfig& config, const std::filesystem::path& config_file);

// The Laikago walks: gait scheduler, MPC stance, proposed swing law (run_locomotion.cc).
RunResult run_locomotion(const RunConfig& config, const RunOptions& options);
// Loads and checks all of a locomotion run's inputs; returns a one-line description.
std::string validate_locomotion(const RunConfig& config, const std::filesystem::path& config_path);

}  // namespace quadsim::app
