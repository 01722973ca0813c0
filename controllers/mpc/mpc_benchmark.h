// Timing the MPC on the problems the locomotion loop really solves.
//
// The problems are recorded from a run of the loop (app/scenarios/
// mpc_recording.h: the locomotion scenario on a robot model, its own gait,
// reference and contact code), with what the loop's MPC returned for each.
// The benchmark solves them again in the same order on a fresh MPC, each
// warm-started from the previous as in the loop, and times every solve.
#pragma once

#include <string>
#include <vector>

#include "controllers/mpc/mpc_types.h"

namespace quadsim::mpc {

// A stretch of the loop's MPC problems, in its order.
struct MpcRecording {
  std::string robot;                 // the robot's name (its YAML's stem)
  MpcParams params;                  // as the loop's controller built them from the robot model
  std::vector<double> t_s;           // each problem's planning time, s
  std::vector<MpcInput> inputs;
  std::vector<MpcResult> loop_results;  // what the loop's MPC returned
  // The problems before this one are solved untimed, so that the timed ones
  // start from the warm start the loop had (e.g. the stand before a trot).
  std::size_t first_timed = 0;
  unsigned seed = 0;                 // the run's seed
};

// Solves `inputs` in order on one fresh MPC, each warm-started from the
// previous solve as in the loop.
std::vector<MpcResult> solve_in_sequence(const MpcParams& params, const std::vector<MpcInput>& inputs);

// The same solution bit for bit: status, iterations, objective, every planned force.
bool same_solution(const MpcResult& a, const MpcResult& b);

// What one benchmark run measured. Times are in ms of wall clock (or thread
// CPU); each problem's time is its median over the passes, so a scheduling
// spike hits one pass, not the solver; the worst single pass is kept too.
struct MpcBenchmarkReport {
  int problems = 0;         // timed
  int warmup_problems = 0;  // solved before them, untimed (MpcRecording::first_timed)
  unsigned seed = 0;
  int passes = 0;
  double solve_ms_p50 = 0, solve_ms_p99 = 0, solve_ms_max = 0, solve_ms_p99_worst_pass = 0;
  double solve_cpu_ms_p50 = 0, solve_cpu_ms_p99 = 0;  // less disturbed by other processes
  double iterations_mean = 0, iterations_p99 = 0, iterations_max = 0;
  double variables_mean = 0;
  long fallbacks = 0, failures = 0, budget_overruns = 0, reoptimizations = 0;
  long unconstrained_starts = 0;    // timed solves started from the unconstrained minimiser
  long unconstrained_restarts = 0;  // of those, started again from the previous solution (ConvexMpc::solve)
  // Every solve of every pass returned what the loop's MPC returned, bit for bit.
  bool matches_loop = false;
  std::string robot;          // MpcRecording::robot
  std::string formulation;    // the QP and Ipopt settings, in words
  std::string linear_solver;  // sparse_ldl or mumps
  double mass_kg = 0;         // the MPC body's, from the robot model
  double sim_from_s = 0, sim_to_s = 0;  // the loop's times of the first and last timed problem
  // Ipopt's option look-ups per solve of the passes (the untimed ones included), answered from
  // memory and by Ipopt (ipopt_options_memo.h).
  double option_reads_from_memory_per_solve = 0, option_reads_by_ipopt_per_solve = 0;
  double final_vx_mps = 0;        // sanity of the problems: the robot walks
  double height_rms_error_m = 0;  // and its COM keeps the MPC's reference height
  // Every field by name, for printing (app/bench/bench.cc writes JSON).
  template <class V> void visit(V& v) const {
    v("problems", problems), v("warmup_problems", warmup_problems), v("seed", seed), v("passes", passes);
    v("solve_ms_p50", solve_ms_p50), v("solve_ms_p99", solve_ms_p99), v("solve_ms_max", solve_ms_max);
    v("solve_ms_p99_worst_pass", solve_ms_p99_worst_pass);
    v("solve_cpu_ms_p50", solve_cpu_ms_p50), v("solve_cpu_ms_p99", solve_cpu_ms_p99);
    v("iterations_mean", iterations_mean), v("iterations_p99", iterations_p99), v("iterations_max", iterations_max);
    v("variables_mean", variables_mean);
    v("fallbacks", fallbacks), v("failures", failures), v("budget_overruns", budget_overruns);
    v("reoptimizations", reoptimizations), v("unconstrained_starts", unconstrained_starts);
    v("unconstrained_restarts", unconstrained_restarts);
    v("matches_loop", matches_loop);
    v("robot", robot), v("formulation", formulation), v("linear_solver", linear_solver), v("mass_kg", mass_kg);
    v("sim_from_s", sim_from_s), v("sim_to_s", sim_to_s);
    v("option_reads_from_memory_per_solve", option_reads_from_memory_per_solve);
    v("option_reads_by_ipopt_per_solve", option_reads_by_ipopt_per_solve);
    v("final_vx_mps", final_vx_mps), v("height_rms_error_m", height_rms_error_m);
  }
};

// Solves the recording `passes` times, each on a fresh MPC of `params` (the
// recording's, or the same with other solver settings). Throws
// std::invalid_argument if no problem is timed or passes < 1.
MpcBenchmarkReport run_mpc_benchmark(const MpcRecording& recording, const MpcParams& params, int passes = 3);

}  // namespace quadsim::mpc
