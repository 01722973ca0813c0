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

}  // namespace quadsim::app
