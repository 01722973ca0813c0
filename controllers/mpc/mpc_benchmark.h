// A fixed, seeded sequence of realistic trot problems for timing the MPC.
//
// The problems come from running the MPC in closed loop on the SRB model
// itself (exact discretisation at 1 ms, MPC every 25 ms) under a trot
// schedule (stance 0.3 s, duty 0.6, diagonal pairs), vx command 0.5 m/s,
// small seeded state perturbations every MPC step, and feet placed by a
// Raibert heuristic around the Laikago hips.
#pragma once

#include <nlohmann/json.hpp>

#include "controllers/mpc/mpc_types.h"

namespace quadsim::mpc {

// Returns {solve_ms_p50, solve_ms_p99, solve_ms_max, iterations_mean,
// fallbacks, failures, budget_overruns, reoptimizations, problems,
// variables_mean, formulation, closed-loop sanity figures}.
// Throws std::invalid_argument if problems < 1.
nlohmann::json run_mpc_benchmark(int problems, unsigned seed);
nlohmann::json run_mpc_benchmark(int problems, unsigned seed, const MpcParams& params);

}  // namespace quadsim::mpc
