#include "controllers/mpc/mpc_benchmark.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <sstream>
#include <stdexcept>

#include "controllers/mpc/convex_mpc.h"
#include "controllers/mpc/ipopt_options_memo.h"

namespace quadsim::mpc {
namespace {

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(q * v.size())) - 1);
  return v[i];
}

// One pass over the recording, fresh MPC: the timed problems' times and counts.
struct Pass {
  std::vector<double> solve_ms, solve_cpu_ms, iteration_counts;
  long iterations = 0, variables = 0;
  MpcStats stats;
  bool matches_loop = true;
};

Pass run_pass(const MpcRecording& recording, const MpcParams& params) {
  ConvexMpc mpc(params);
  Pass pass;
  MpcStats before;  // the counts at the first timed problem
  for (std::size_t i = 0; i < recording.inputs.size(); ++i) {
    if (i == recording.first_timed) before = mpc.stats();
    const double cpu0_s = thread_cpu_s();
    const MpcResult result = mpc.solve(recording.inputs[i]);
    const double cpu_ms = 1e3 * (thread_cpu_s() - cpu0_s);
    pass.matches_loop = pass.matches_loop && same_solution(result, recording.loop_results[i]);
    if (i < recording.first_timed) continue;
    pass.solve_cpu_ms.push_back(cpu_ms);
    pass.solve_ms.push_back(1e3 * result.solve_time_s);
    pass.iterations += result.iterations;
    pass.iteration_counts.push_back(result.iterations);
    pass.variables += static_cast<long>(mpc.last_condensed().vars.size()) * kForceDim;
  }
  // The timed problems' counts only.
  pass.stats = mpc.stats();
  pass.stats.fallbacks -= before.fallbacks;
  pass.stats.failures -= before.failures;
  pass.stats.budget_overruns -= before.budget_overruns;
  pass.stats.reoptimizations -= before.reoptimizations;
  pass.stats.unconstrained_starts -= before.unconstrained_starts;
  pass.stats.unconstrained_restarts -= before.unconstrained_restarts;
  return pass;
}

// Per problem, the median over the passes.
std::vector<double> median_over_passes(const std::vector<Pass>& passes, std::vector<double> Pass::*times) {
  std::vector<double> out((passes.front().*times).size());
  std::vector<double> samples(passes.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    for (std::size_t r = 0; r < passes.size(); ++r) samples[r] = (passes[r].*times)[i];
    std::nth_element(samples.begin(), samples.begin() + samples.size() / 2, samples.end());
    out[i] = samples[samples.size() / 2];
  }
  return out;
}

}  // namespace

std::vector<MpcResult> solve_in_sequence(const MpcParams& params, const std::vector<MpcInput>& inputs) {
  ConvexMpc mpc(params);
  std::vector<MpcResult> out;
  out.reserve(inputs.size());
  for (const MpcInput& in : inputs) out.push_back(mpc.solve(in));
  return out;
}

bool same_solution(const MpcResult& a, const MpcResult& b) {
  if (a.status != b.status || a.iterations != b.iterations || a.objective != b.objective || a.plan.size() != b.plan.size())
    return false;
  for (Leg leg : kAllLegs)
    if (a.f_W[index(leg)] != b.f_W[index(leg)]) return false;
  for (std::size_t k = 0; k < a.plan.size(); ++k)
    for (Leg leg : kAllLegs)
      if (a.plan[k][index(leg)] != b.plan[k][index(leg)]) return false;
  return true;
}

MpcBenchmarkReport run_mpc_benchmark(const MpcRecording& recording, const MpcParams& params, int passes) {
  const std::size_t n = recording.inputs.size();
  if (recording.loop_results.size() != n || recording.t_s.size() != n)
    throw std::invalid_argument("run_mpc_benchmark: the recording's inputs, results and times differ in number");
  if (recording.first_timed >= n)
    throw std::invalid_argument("run_mpc_benchmark: no problem to time (" + std::to_string(n) + " recorded, the first " +
                                std::to_string(recording.first_timed) + " untimed)");
  if (passes < 1) throw std::invalid_argument("run_mpc_benchmark: passes must be >= 1, got " + std::to_string(passes));
  const int problems = static_cast<int>(n - recording.first_timed);
  std::vector<Pass> runs;
  const IpoptOptionsMemoCounts reads_before = ipopt_options_memo_counts();
  for (int r = 0; r < passes; ++r) runs.push_back(run_pass(recording, params));
  const IpoptOptionsMemoCounts reads_after = ipopt_options_memo_counts();
  for (const Pass& p : runs) {
    // The passes solve the same problems; anything else would make the medians meaningless.
    if (p.iteration_counts != runs.front().iteration_counts)
      throw std::logic_error("run_mpc_benchmark: passes over the same problems took different iterations");
  }
  const Pass& first = runs.front();
  const std::vector<double> solve_ms = median_over_passes(runs, &Pass::solve_ms);
  const std::vector<double> solve_cpu_ms = median_over_passes(runs, &Pass::solve_cpu_ms);
  double worst_pass_p99 = 0.0;
  for (const Pass& p : runs) worst_pass_p99 = std::max(worst_pass_p99, percentile(p.solve_ms, 0.99));
  const MpcStats& st = first.stats;
  MpcBenchmarkReport j;
  j.problems = problems;
  j.warmup_problems = static_cast<int>(recording.first_timed);
  j.seed = recording.seed;
  j.passes = passes;
  // Over every solve of the passes, the untimed ones included.
  const double solves = static_cast<double>(passes) * static_cast<double>(recording.inputs.size());
  j.option_reads_from_memory_per_solve = (reads_after.answered_from_memory - reads_before.answered_from_memory) / solves;
  j.option_reads_by_ipopt_per_solve = (reads_after.asked_ipopt - reads_before.asked_ipopt) / solves;
  j.solve_ms_p50 = percentile(solve_ms, 0.50);
  j.solve_ms_p99 = percentile(solve_ms, 0.99);
  j.solve_ms_max = percentile(solve_ms, 1.0);
  j.solve_ms_p99_worst_pass = worst_pass_p99;
  j.solve_cpu_ms_p50 = percentile(solve_cpu_ms, 0.50);
  j.solve_cpu_ms_p99 = percentile(solve_cpu_ms, 0.99);
  j.iterations_mean = static_cast<double>(first.iterations) / problems;
  j.iterations_p99 = percentile(first.iteration_counts, 0.99);
  j.iterations_max = percentile(first.iteration_counts, 1.0);
  j.variables_mean = static_cast<double>(first.variables) / problems;
  j.fallbacks = st.fallbacks;
  j.failures = st.failures;
  j.budget_overruns = st.budget_overruns;
  j.reoptimizations = st.reoptimizations;
  j.unconstrained_starts = st.unconstrained_starts;
  j.unconstrained_restarts = st.unconstrained_restarts;
  j.matches_loop = std::all_of(runs.begin(), runs.end(), [](const Pass& p) { return p.matches_loop; });
  const IpoptTuning& tuning = params.solver.tuning;
  std::ostringstream form;
  form << "condensed QP (states eliminated), stance-foot forces only, "
       << (params.solver.formulation == QpFormulation::kPyramidBounds
               ? "(mu fz - fx, mu fz - fy, fz) per stance foot, two pyramid faces and fz as variable bounds, 2 pyramid rows"
               : "fz bounds as variable bounds, 4 pyramid rows per stance foot")
       << ", dense Hessian; Ipopt " << (tuning.reoptimize ? "ReOptimizeTNLP on one application" : "OptimizeTNLP")
       << (tuning.reoptimize && tuning.same_structure ? ", its structure kept while the pattern stays" : "")
       << (params.solver.warm_start ? ", warm start from the shifted previous solution" : ", cold start")
       << (params.solver.warm_start && params.solver.unconstrained_start
               ? " (forces from the unconstrained minimiser when no constraint was active)"
               : "")
       << (tuning.mehrotra ? ", mehrotra_algorithm" : "") << (tuning.fast_step ? ", fast_step_computation" : "")
       << (tuning.linear_solver == LinearSolver::kSparseLdl ? ", linear solver: sparse LDL^T (AMD order) as Ipopt's ma27"
                             : tuning.mumps_tuned ? ", linear solver: MUMPS, mumps_pivot_order 0, mumps_mem_percent 100"
                                                  : ", linear solver: MUMPS")
       << (tuning.constant_derivatives ? (tuning.same_structure ? ", constant Jacobian" : ", constant derivatives") : "")
       << (tuning.linear_solver == LinearSolver::kMumps && tuning.mumps_no_scaling ? ", MUMPS scaling off" : "")
       << (tuning.no_nlp_scaling ? ", no NLP scaling" : "")
       << ", tol " << params.solver.tol;
  j.robot = recording.robot;
  j.formulation = form.str();
  j.linear_solver = tuning.linear_solver == LinearSolver::kSparseLdl ? "sparse_ldl" : "mumps";
  j.mass_kg = params.mass_kg;
  j.sim_from_s = recording.t_s[recording.first_timed];
  j.sim_to_s = recording.t_s.back();
  j.final_vx_mps = recording.inputs.back().x0[kVx];
  double z_err_sq = 0.0;
  for (std::size_t i = recording.first_timed; i < recording.inputs.size(); ++i)
    z_err_sq += std::pow(recording.inputs[i].x0[kPz] - recording.inputs[i].x_ref.front()[kPz], 2);
  j.height_rms_error_m = std::sqrt(z_err_sq / problems);
  return j;
}

}  // namespace quadsim::mpc
