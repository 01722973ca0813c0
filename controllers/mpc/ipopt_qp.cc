#include "controllers/mpc/ipopt_qp.h"

#include "controllers/mpc/cpu_affinity.h"
#include "controllers/mpc/ipopt_options_memo.h"
#include "controllers/mpc/sparse_ldl.h"

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>
#include <coin/IpUtils.hpp>

// Ipopt 3.11.9 times every step of its algorithm: TimedTask::Start()/End()
// (inline in IpTimedTask.hpp, so compiled into IpoptAlgorithm, OrigIpoptNLP,
// the KKT solvers, ...) read CpuTime() and SysTime(), each a getrusage system
// call, and WallclockTime(): about 270 system calls a solve. 3.11.9 has no
// option to stop it (timing_statistics and TimingStatistics::DisableTimes
// came with 3.14), and no entry point avoids it, since the timers sit inside
// the algorithm's own classes. But libipopt.so calls these three functions
// through its PLT, so the definitions below take their place in the whole
// process (exported, so also from a -fvisibility=hidden module): Ipopt reads
// no clock. Its timing statistics read 0, and its max_cpu_time can never
// trip (left at its default; our budget is ConvexMpc's own clock).
namespace Ipopt {
__attribute__((visibility("default"))) Number CpuTime() { return 0.0; }
__attribute__((visibility("default"))) Number SysTime() { return 0.0; }
__attribute__((visibility("default"))) Number WallclockTime() { return 0.0; }
}  // namespace Ipopt

namespace quadsim::mpc {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Debian's sequential MUMPS keeps state in a process-wide fake MPI layer, so
// two Ipopt solves must not run at the same time in one process (the sparse
// LDL^T has no such state, but MUMPS remains selectable).
std::mutex& ipopt_mutex() {
  static std::mutex m;
  return m;
}

#if defined(__x86_64__)
using Lanes4 = double __attribute__((vector_size(32)));

// y = H x for the column-major n x n H: y_i = ((0 + H_i0 x_0) + H_i1 x_1) + ...,
// products and sums rounded one by one as the scalar loop rounds them (AVX2
// without FMA: the target enables no fused multiply-add to contract into).
[[gnu::target("avx2")]] void multiply_avx2(int n, const double* H, const double* x, double* y) {
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    Lanes4 a = {0.0, 0.0, 0.0, 0.0}, b = {0.0, 0.0, 0.0, 0.0};
    for (int j = 0; j < n; ++j) {
      Lanes4 h0, h1;
      std::memcpy(&h0, H + static_cast<std::ptrdiff_t>(j) * n + i, sizeof h0);
      std::memcpy(&h1, H + static_cast<std::ptrdiff_t>(j) * n + i + 4, sizeof h1);
      a += h0 * x[j];
      b += h1 * x[j];
    }
    std::memcpy(y + i, &a, sizeof a);
    std::memcpy(y + i + 4, &b, sizeof b);
  }
  for (; i < n; ++i) {
    double sum = 0.0;
    for (int j = 0; j < n; ++j) sum += H[static_cast<std::ptrdiff_t>(j) * n + i] * x[j];
    y[i] = sum;
  }
}
#endif

// The TNLP view of one QpProblem. The problem and the start are borrowed for
// the duration of one solve; the same object is reused so that
// ReOptimizeTNLP (which insists on the same TNLP) can be used.
class QpTnlp final : public Ipopt::TNLP {
 public:
  const QpProblem* qp = nullptr;
  const QpPoint* start = nullptr;
  const std::function<bool()>* keep_going = nullptr;
  QpPoint solution;
  double objective = 0.0;
  Eigen::VectorXd Hx;      // H x at the last new x, shared by eval_f and eval_grad_f
  Eigen::MatrixXd H_full;  // H of the problem being solved, both triangles (storage kept)

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = qp->n;
    m = qp->m;
    nnz_jac_g = static_cast<Index>(qp->a_val.size());
    nnz_h_lag = static_cast<Index>(qp->h_val.size());
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    std::copy_n(qp->x_l.data(), n, x_l);
    std::copy_n(qp->x_u.data(), n, x_u);
    std::copy_n(qp->c_l.data(), m, g_l);
    std::copy_n(qp->c_u.data(), m, g_u);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U, Index m,
                          bool init_lambda, Number* lambda) override {
    const auto fill = [](const Eigen::VectorXd& from, Index size, Number* to) {
      if (from.size() == size) {
        std::copy_n(from.data(), size, to);
      } else {
        std::fill_n(to, size, 0.0);
      }
    };
    if (init_x) fill(start->x, n, x);
    if (init_z) {
      fill(start->z_l, n, z_L);
      fill(start->z_u, n, z_U);
    }
    if (init_lambda) fill(start->lambda, m, lambda);
    return true;
  }

  // H x over the full symmetric H: each H x entry is summed over j in
  // ascending order from zero, as the triplet loop it replaced summed it (so
  // the same bits).
  void update_Hx(const Number* x) {
    Hx.resize(qp->n);
    dense_times(qp->n, H_full.data(), x, Hx.data());
  }

  // The dense H of this solve's problem, both triangles, from its triplets;
  // when they are every lower entry (covers_lower) no entry is left to zero first.
  void load_H(bool covers_lower) {
    H_full.resize(qp->n, qp->n);
    if (!covers_lower) H_full.setZero();
    for (std::size_t k = 0; k < qp->h_val.size(); ++k) {
      H_full(qp->h_row[k], qp->h_col[k]) = qp->h_val[k];
      H_full(qp->h_col[k], qp->h_row[k]) = qp->h_val[k];
    }
  }

  bool eval_f(Index n, const Number* x, bool new_x, Number& obj_value) override {
    if (new_x || Hx.size() != n) update_Hx(x);
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    obj_value = 0.5 * xv.dot(Hx) + qp->g.dot(xv);
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) override {
    if (new_x || Hx.size() != n) update_Hx(x);
    Eigen::Map<Eigen::VectorXd>(grad_f, n) = Hx + qp->g;
    return true;
  }

  bool eval_g(Index n, const Number* x, bool new_x, Index m, Number* g) override {
    std::fill_n(g, m, 0.0);
    for (std::size_t k = 0; k < qp->a_val.size(); ++k) g[qp->a_row[k]] += qp->a_val[k] * x[qp->a_col[k]];
    return true;
  }

  bool eval_jac_g(Index n, const Number* x, bool new_x, Index m, Index nele_jac, Index* iRow, Index* jCol,
                  Number* values) override {
    if (values == nullptr) {
      std::copy(qp->a_row.begin(), qp->a_row.end(), iRow);
      std::copy(qp->a_col.begin(), qp->a_col.end(), jCol);
    } else {
      std::copy(qp->a_val.begin(), qp->a_val.end(), values);
    }
    return true;
  }

  bool eval_h(Index n, const Number* x, bool new_x, Number obj_factor, Index m, const Number* lambda,
              bool new_lambda, Index nele_hess, Index* iRow, Index* jCol, Number* values) override {
    if (values == nullptr) {
      std::copy(qp->h_row.begin(), qp->h_row.end(), iRow);
      std::copy(qp->h_col.begin(), qp->h_col.end(), jCol);
    } else {
      // Linear constraints: the Hessian of the Lagrangian is obj_factor H.
      for (std::size_t k = 0; k < qp->h_val.size(); ++k) values[k] = obj_factor * qp->h_val[k];
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index m, const Number* g, const Number* lambda, Number obj_value,
                         const Ipopt::IpoptData* ip_data, Ipopt::IpoptCalculatedQuantities* ip_cq) override {
    solution.x = Eigen::Map<const Eigen::VectorXd>(x, n);
    solution.z_l = Eigen::Map<const Eigen::VectorXd>(z_L, n);
    solution.z_u = Eigen::Map<const Eigen::VectorXd>(z_U, n);
    solution.lambda = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    objective = obj_value;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj_value, Number inf_pr,
                             Number inf_du, Number mu, Number d_norm, Number regularization_size,
                             Number alpha_du, Number alpha_pr, Index ls_trials, const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override {
    return keep_going == nullptr || !*keep_going || (*keep_going)();
  }
};

void set_option(Ipopt::IpoptApplication& app, const std::string& key, const std::string& value) {
  if (!app.Options()->SetStringValue(key, value)) throw std::runtime_error("Ipopt rejected option " + key + "=" + value);
}
void set_option(Ipopt::IpoptApplication& app, const std::string& key, double value) {
  if (!app.Options()->SetNumericValue(key, value)) {
    throw std::runtime_error("Ipopt rejected option " + key + "=" + std::to_string(value));
  }
}
void set_option(Ipopt::IpoptApplication& app, const std::string& key, int value) {
  if (!app.Options()->SetIntegerValue(key, value)) {
    throw std::runtime_error("Ipopt rejected option " + key + "=" + std::to_string(value));
  }
}

// Whether the Hessian's triplets are each lower-triangle entry once, column by
// column, as to_qp_problem writes them.
bool covers_lower_triangle(const QpProblem& p) {
  if (p.h_row.size() != static_cast<std::size_t>(p.n) * (p.n + 1) / 2 || p.h_col.size() != p.h_row.size()) return false;
  std::size_t k = 0;
  for (int col = 0; col < p.n; ++col)
    for (int row = col; row < p.n; ++row, ++k)
      if (p.h_row[k] != row || p.h_col[k] != col) return false;
  return true;
}

bool same_pattern(const QpProblem& a, const QpProblem& b) {
  return a.n == b.n && a.m == b.m && a.h_row == b.h_row && a.h_col == b.h_col && a.a_row == b.a_row &&
         a.a_col == b.a_col;
}

// What Ipopt's TNLPAdapter makes of each bound pair when it builds its spaces:
// fixed (or an equality row), or which of the two sides are finite. Variables
// first, then constraint rows.
std::vector<unsigned char> bound_kinds(const QpProblem& p) {
  std::vector<unsigned char> kinds;
  kinds.reserve(static_cast<std::size_t>(p.n + p.m));
  const auto kind = [](double lower, double upper) -> unsigned char {
    if (lower == upper) return 4;
    return static_cast<unsigned char>((lower > -kIpoptInfinity ? 1 : 0) | (upper < kIpoptInfinity ? 2 : 0));
  };
  for (int i = 0; i < p.n; ++i) kinds.push_back(kind(p.x_l[i], p.x_u[i]));
  for (int i = 0; i < p.m; ++i) kinds.push_back(kind(p.c_l[i], p.c_u[i]));
  return kinds;
}

}  // namespace

void dense_times(int n, const double* H, const double* x, double* y) {
#if defined(__x86_64__)
  // Eight rows at a time in AVX2 registers: a third of the SSE2 column sweep's instructions.
  static const bool avx2 = cpu_has_avx2();
  if (avx2) {
    multiply_avx2(n, H, x, y);
    return;
  }
#endif
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    for (int j = 0; j < n; ++j) sum += H[static_cast<std::ptrdiff_t>(j) * n + i] * x[j];
    y[i] = sum;
  }
}

struct IpoptQpSolver::Impl {
  IpoptQpOptions options;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<QpTnlp> tnlp;
  QpProblem last_pattern;  // pattern of the last successful solve (values unused)
  bool last_pattern_covers_lower = false;  // covers_lower_triangle(last_pattern)
  std::vector<unsigned char> last_bound_kinds;  // bound_kinds of the last successful solve
  bool same_structure_set = false;  // the application's warm_start_same_structure
  // Ipopt's option look-ups, answered from the second solve on: one memory
  // for each value of warm_start_same_structure (no, yes).
  OptionMemory option_memory[2];
  bool has_solved = false;
};

IpoptQpSolver::IpoptQpSolver(const IpoptQpOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  std::lock_guard<std::mutex> lock(ipopt_mutex());
  if (options.tuning.linear_solver == LinearSolver::kSparseLdl) register_sparse_ldl_with_ipopt();
  impl_->app = IpoptApplicationFactory();
  impl_->tnlp = new QpTnlp();
  auto& app = *impl_->app;
  set_option(app, "sb", "yes");  // no banner
  set_option(app, "print_level", 0);
  set_option(app, "tol", options.tol);
  set_option(app, "max_iter", options.max_iter);
  // Each figure: instructions per MPC solve without the option, against
  // 7.01 M with all of them (callgrind over mpc_bench, docs/design/mpc.md).
  // Mehrotra: without it the warm-started solves hit max_iter (100) every time.
  if (options.tuning.mehrotra) {
    set_option(app, "mehrotra_algorithm", "yes");
    // What Ipopt 3.11.9 sets for Mehrotra in every solve (IpoptAlgorithm::InitializeImpl, on
    // its copy of the list), set once here with the same values, so that its solves only read
    // them; it sets none of them while they are set. Not alpha_for_y: Ipopt's "bound_mult" is
    // no value of that option, its Set fails, and the default stays.
    set_option(app, "adaptive_mu_globalization", "never-monotone-mode");
    set_option(app, "corrector_type", "none");
    set_option(app, "accept_every_trial_step", "yes");
    set_option(app, "bound_push", 10.0);
    set_option(app, "bound_frac", 0.2);
    set_option(app, "bound_mult_init_val", 10.0);
    set_option(app, "constr_mult_init_max", 0.0);
    set_option(app, "least_square_init_primal", "yes");
  }
  // The restoration phase's default, which MinC_1NrmRestorationPhase sets in every solve when unset.
  set_option(app, "resto.theta_max_fact", 1e8);
  // Our sparse LDL^T behind Ipopt's ma27 hook; MUMPS: 28.4 M, same iterations.
  if (options.tuning.linear_solver == LinearSolver::kSparseLdl) set_option(app, "linear_solver", "ma27");
  if (options.tuning.linear_solver == LinearSolver::kMumps && options.tuning.mumps_tuned) {
    // With MUMPS: AMD ordering (vs QAMD/AMF/PORD: +0.2/+3/+8 %), no re-allocation.
    set_option(app, "mumps_pivot_order", 0);
    set_option(app, "mumps_mem_percent", 100);
  }
  // No iterative refinement or residual checks: 8.25 M.
  if (options.tuning.fast_step) set_option(app, "fast_step_computation", "yes");
  if (options.tuning.constant_derivatives) {
    // The QP's derivatives do not depend on x (evaluated once a solve): 7.08 M.
    // Not with the structure kept: Ipopt would keep the last solve's Hessian.
    if (!options.tuning.same_structure) set_option(app, "hessian_constant", "yes");
    set_option(app, "jac_c_constant", "yes");
    set_option(app, "jac_d_constant", "yes");
  }
  if (options.tuning.no_nlp_scaling) set_option(app, "nlp_scaling_method", "none");
  if (options.tuning.linear_solver == LinearSolver::kMumps && options.tuning.mumps_no_scaling) {
    // Measured: +56% instructions a solve (more delayed pivots), so off by default.
    set_option(app, "mumps_permuting_scaling", 0);
    set_option(app, "mumps_scaling", 0);
  }
  for (const auto& [key, value] : options.tuning.extra) {
    // The option's type is not known here: try integer, then real, then text.
    char* end = nullptr;
    const long as_int = std::strtol(value.c_str(), &end, 10);
    if (!value.empty() && *end == '\0' && app.Options()->SetIntegerValue(key, static_cast<int>(as_int))) continue;
    const double as_double = std::strtod(value.c_str(), &end);
    if (!value.empty() && *end == '\0' && app.Options()->SetNumericValue(key, as_double)) continue;
    set_option(app, key, value);
  }
  if (options.warm_start) {
    set_option(app, "warm_start_init_point", "yes");
    // Keep the warm start where it is (ConvexMpc moves it off the constraints
    // itself); as REFERENCE.md found best, though no count changed here.
    set_option(app, "warm_start_bound_push", 1e-6);
    set_option(app, "warm_start_bound_frac", 1e-6);
    set_option(app, "warm_start_slack_bound_push", 1e-6);
    set_option(app, "warm_start_slack_bound_frac", 1e-6);
    set_option(app, "warm_start_mult_bound_push", 1e-6);
  }
  if (app.Initialize() != Ipopt::Solve_Succeeded) throw std::runtime_error("IpoptApplication::Initialize failed");
}

IpoptQpSolver::~IpoptQpSolver() {
  std::lock_guard<std::mutex> lock(ipopt_mutex());
  impl_->tnlp = nullptr;
  impl_->app = nullptr;
}

QpSolveResult IpoptQpSolver::solve(const QpProblem& problem, const QpPoint& start,
                                   const std::function<bool()>& keep_going) {
  QpSolveResult result;
  auto& tnlp = *impl_->tnlp;
  tnlp.qp = &problem;
  tnlp.start = &start;
  tnlp.keep_going = &keep_going;
  tnlp.Hx.resize(0);
  // The loop's problems share one pattern while the contact count stays: compared once, copied
  // and checked only when it changed.
  const bool same_as_last = same_pattern(problem, impl_->last_pattern);
  tnlp.load_H(same_as_last && impl_->last_pattern_covers_lower);
  tnlp.solution = QpPoint{};
  // ReOptimizeTNLP needs the previous structure; it saves the set-up: 7.16 M -> 7.01 M a solve.
  const bool reuse = impl_->options.tuning.reoptimize && impl_->has_solved && same_as_last;
  // The same pattern and the same kinds of bounds give Ipopt the same spaces,
  // KKT pattern and symbolic factorisation: it may keep them.
  std::vector<unsigned char> kinds = bound_kinds(problem);
  const bool same_structure = reuse && impl_->options.tuning.same_structure && kinds == impl_->last_bound_kinds;
  Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
  {
    std::lock_guard<std::mutex> lock(ipopt_mutex());
    try {
      if (same_structure != impl_->same_structure_set) {
        // Inside a solve that remembers nothing, so that no memory learns
        // afresh: each value of the option has a memory of its own below.
        const ScopedOptionMemory unremembered(nullptr);
        const std::string key = "warm_start_same_structure", value = same_structure ? "yes" : "no";
        set_option(*impl_->app, key, value);
        impl_->same_structure_set = same_structure;
      }
      // Every (Re)OptimizeTNLP reads each option again, though none changes after the constructor.
      OptionMemory* const memory = &impl_->option_memory[same_structure ? 1 : 0];
      const ScopedOptionMemory remember(impl_->options.tuning.remember_options ? memory : nullptr);
      status = reuse ? impl_->app->ReOptimizeTNLP(impl_->tnlp) : impl_->app->OptimizeTNLP(impl_->tnlp);
    } catch (...) {
      status = Ipopt::Internal_Error;
    }
    auto stats = impl_->app->Statistics();
    if (Ipopt::IsValid(stats)) result.iterations = stats->IterationCount();
  }
  tnlp.qp = nullptr;
  tnlp.start = nullptr;
  tnlp.keep_going = nullptr;
  result.reoptimized = reuse;
  result.ipopt_status = static_cast<int>(status);
  if (status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level) {
    result.status = QpSolveStatus::kSolved;
  } else if (status == Ipopt::User_Requested_Stop) {
    result.status = QpSolveStatus::kStoppedByCallback;
  } else {
    result.status = QpSolveStatus::kFailed;
  }
  result.solution = std::move(tnlp.solution);
  result.objective = tnlp.objective + problem.objective_constant;
  // A failed solve may leave the application unfit for ReOptimizeTNLP.
  impl_->has_solved = result.status == QpSolveStatus::kSolved;
  if (impl_->has_solved && !same_as_last) {
    impl_->last_pattern.n = problem.n;
    impl_->last_pattern.m = problem.m;
    impl_->last_pattern.h_row = problem.h_row;
    impl_->last_pattern.h_col = problem.h_col;
    impl_->last_pattern.a_row = problem.a_row;
    impl_->last_pattern.a_col = problem.a_col;
    impl_->last_pattern_covers_lower = covers_lower_triangle(problem);
  }
  if (impl_->has_solved) impl_->last_bound_kinds = std::move(kinds);
  return result;
}

}  // namespace quadsim::mpc
