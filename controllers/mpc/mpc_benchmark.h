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

// Runs the sequence `passes` times with a fresh MPC (the same solves each
// time) and returns {solve_ms_p50, solve_ms_p99, solve_ms_max} over each
// problem's median time, solve_ms_p99_worst_pass, iterations_mean,
// fallbacks, failures, budget_overruns, reoptimizations, problems, passes,
// variables_mean, formulation, linear_solver, closed-loop sanity figures}.
// Throws std::invalid_argument if problems < 1 or passes < 1.
nlohmann::json run_mpc_benchmark(int problems, unsigned seed);
nlohmann::json run_mpc_benchmark(int problems, unsigned seed, const MpcParams& params, int passes = 3);

}  // namespace quadsim::mpc
