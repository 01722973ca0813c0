// The app's own way into a quadsim::Simulation (include/quadsim/simulation.h):
// from a config already loaded (the command line applies --duration and
// --video to it), and the run's outcome the exit code is made of.
#pragma once

#include <filesystem>
#include <memory>

#include "app/run/run.h"
#include "app/config/run_config.h"
#include "quadsim/simulation.h"

namespace quadsim::app {

class Scenario;

// Throws InputError for any bad input; with options.out the out directory is
// created, locked and given config.resolved.yaml (app/run/run_common.h).
// `prepared`: the config's scenario, when the caller has prepared it already.
quadsim::Simulation make_simulation(const RunConfig& config, const std::filesystem::path& config_path,
                                    quadsim::SimulationOptions options, std::unique_ptr<Scenario> prepared = nullptr);
// Simulation::finish(), with what the exit code needs (fell, diverged, video failed).
RunResult finish_run(quadsim::Simulation& simulation);
// A whole run as `quadsim run` makes it, from a loaded config. Throws
// InputError for inputs that only turn out bad once loaded (URDF, robot
// YAML); a diverging simulation is not an exception: it stops, and the
// summary says when and where.
RunResult run_scenario(const RunConfig& config, const RunOptions& options);
// The public summary from the app's JSON.
quadsim::Value to_value(const Summary& summary);

}  // namespace quadsim::app
