// The MPC problems a run of the locomotion loop solves, recorded for `bench mpc`.
#pragma once

#include <filesystem>

#include "app/config/run_config.h"
#include "app/scenarios/scenario.h"
#include "controllers/mpc/mpc_benchmark.h"

namespace quadsim::app {

// Runs the locomotion scenario of `config` (no outputs written; the MPC
// synchronous) and records every problem its MPC solves, with the result,
// until `problems` problems planned at or after from_s are recorded; those are
// the timed ones (MpcRecording::first_timed). `user` adds observers as a
// Simulation's would. Throws InputError for a config that is not a locomotion
// run or has mpc.async on, std::runtime_error if the run stops first.
mpc::MpcRecording record_mpc_problems(const RunConfig& config, const std::filesystem::path& config_path,
                                      double from_s, int problems, const UserParts& user = {});

}  // namespace quadsim::app
