// A fixed, seeded sequence of realistic trot problems for timing the MPC.
//
// The problems come from running the MPC in closed loop on the SRB model
// itself (exact discretisation at 1 ms, MPC every 25 ms) under a trot
// schedule (stance 0.3 s, duty 0.6, diagonal pairs), vx command 0.5 m/s,
// small seeded state perturbations every MPC step, and feet placed by a
// Raibert heuristic around the robot's hips (the Laikago's by default).
#pragma once

#include <string>

#include "controllers/mpc/mpc_types.h"

namespace quadsim::mpc {

// The robot the problems are made for: where its feet stand, body frame,
// and its COM height above the ground (MpcParams carry its mass and inertia).
struct MpcBenchmarkRobot {
  std::string name = "laikago";
  // Laikago abduction joints (x front/rear, y), plus 5 cm lateral foot offset.
  PerLeg<Vec3> foot_nominal_B = {Vec3(0.199095, -0.0817145 - 0.05, 0), Vec3(0.199095, 0.0817145 + 0.05, 0),
                                 Vec3(-0.238195, -0.0817145 - 0.05, 0), Vec3(-0.238195, 0.0817145 + 0.05, 0)};
  double com_height_m = 0.42;
};

// What one benchmark run measured. Times are in ms of wall clock (or thread
// CPU); each problem's time is its median over the passes, so a scheduling
// spike hits one pass, not the solver; the worst single pass is kept too.
struct MpcBenchmarkReport {
  int problems = 0;
  unsigned seed = 0;
  int passes = 0;
  double solve_ms_p50 = 0, solve_ms_p99 = 0, solve_ms_max = 0, solve_ms_p99_worst_pass = 0;
  double solve_cpu_ms_p50 = 0, solve_cpu_ms_p99 = 0;  // less disturbed by other processes
  double iterations_mean = 0, iterations_p99 = 0, iterations_max = 0;
  double variables_mean = 0;
  long fallbacks = 0, failures = 0, budget_overruns = 0, reoptimizations = 0;
  std::string robot;          // MpcBenchmarkRobot::name
  std::string formulation;    // the QP and Ipopt settings, in words
  std::string linear_solver;  // sparse_ldl or mumps
  double final_vx_mps = 0;        // closed-loop sanity of the problems:
  double height_rms_error_m = 0;  // the SRB robot walks and keeps its height
  // Every field by name, for printing (app/bench/bench.cc writes JSON).
  template <class V> void visit(V& v) const {
    v("problems", problems), v("seed", seed), v("passes", passes);
    v("solve_ms_p50", solve_ms_p50), v("solve_ms_p99", solve_ms_p99), v("solve_ms_max", solve_ms_max);
    v("solve_ms_p99_worst_pass", solve_ms_p99_worst_pass);
    v("solve_cpu_ms_p50", solve_cpu_ms_p50), v("solve_cpu_ms_p99", solve_cpu_ms_p99);
    v("iterations_mean", iterations_mean), v("iterations_p99", iterations_p99), v("iterations_max", iterations_max);
    v("variables_mean", variables_mean);
    v("fallbacks", fallbacks), v("failures", failures), v("budget_overruns", budget_overruns);
    v("reoptimizations", reoptimizations);
    v("robot", robot), v("formulation", formulation), v("linear_solver", linear_solver);
    v("final_vx_mps", final_vx_mps), v("height_rms_error_m", height_rms_error_m);
  }
};

// Runs the sequence `passes` times with a fresh MPC (the same solves each
// time). Throws std::invalid_argument if problems < 1 or passes < 1.
MpcBenchmarkReport run_mpc_benchmark(int problems, unsigned seed);
MpcBenchmarkReport run_mpc_benchmark(int problems, unsigned seed, const MpcParams& params, int passes = 3);
MpcBenchmarkReport run_mpc_benchmark(int problems, unsigned seed, const MpcParams& params,
                                     const MpcBenchmarkRobot& robot, int passes = 3);

}  // namespace quadsim::mpc
