// A convex QP solved with Ipopt through its TNLP interface.
//
//   minimise 0.5 x^T H x + g^T x   s.t.  x_l <= x <= x_u,  c_l <= A x <= c_u
//
// H and A are given as triplets (H: lower triangle only). Ipopt types stay in
// ipopt_qp.cc. One IpoptApplication is initialised once and reused: when the
// sparsity pattern (n, m, triplet indices) equals the previous solve's, the
// solve goes through ReOptimizeTNLP, otherwise OptimizeTNLP.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace quadsim::mpc {

// Ipopt treats |bound| >= this as infinite (its nlp_*_bound_inf default).
inline constexpr double kIpoptInfinity = 1e19;

struct QpProblem {
  int n = 0;  // variables
  int m = 0;  // linear constraints
  std::vector<int> h_row, h_col;  // lower-triangle pattern of H (h_row >= h_col)
  std::vector<double> h_val;
  Eigen::VectorXd g, x_l, x_u;
  std::vector<int> a_row, a_col;
  std::vector<double> a_val;
  Eigen::VectorXd c_l, c_u;
  double objective_constant = 0.0;  // added to the reported objective
};

// Primal-dual point: the warm start going in, the solution coming out.
// Ipopt's sign convention: grad f + A^T lambda - z_l + z_u = 0, z_l, z_u >= 0.
struct QpPoint {
  Eigen::VectorXd x, z_l, z_u, lambda;
};

enum class QpSolveStatus { kSolved, kStoppedByCallback, kFailed };

struct QpSolveResult {
  QpSolveStatus status = QpSolveStatus::kFailed;
  int ipopt_status = 0;     // Ipopt's ApplicationReturnStatus, for messages
  int iterations = 0;
  double objective = 0.0;   // including objective_constant
  bool reoptimized = false; // went through ReOptimizeTNLP
  QpPoint solution;
};

// Ipopt's tuning switches; the defaults are the measured best (docs/design/mpc.md).
// Ipopt's linear solver: our sparse LDL^T (sparse_ldl.h, registered as ma27;
// p50 about 2x faster, docs/design/mpc.md) or Debian's MUMPS.
enum class LinearSolver { kSparseLdl, kMumps };

struct IpoptTuning {
  LinearSolver linear_solver = LinearSolver::kSparseLdl;
  bool mehrotra = true;              // mehrotra_algorithm yes
  bool fast_step = true;             // fast_step_computation yes
  bool mumps_tuned = true;           // mumps_pivot_order 0, mumps_mem_percent 100
  bool constant_derivatives = true;  // hessian_constant, jac_c_constant, jac_d_constant yes
  bool reoptimize = true;            // ReOptimizeTNLP when the pattern is unchanged
  bool same_structure = true;        // and warm_start_same_structure when the bounds' kinds are too
  bool remember_options = true;      // answer Ipopt's option look-ups from memory (ipopt_options_memo.h)
  bool no_nlp_scaling = false;       // nlp_scaling_method none
  bool mumps_no_scaling = false;     // mumps_permuting_scaling 0, mumps_scaling 0
  // Further Ipopt options as key, value text (for measurements); integer,
  // then numeric, then string values are tried.
  std::vector<std::pair<std::string, std::string>> extra;
};

struct IpoptQpOptions {
  double tol = 1e-7;
  int max_iter = 100;
  bool warm_start = true;  // use the given QpPoint as Ipopt's starting point
  IpoptTuning tuning;
};

// y = H x for the column-major n x n H, each y_i = ((0 + H_i0 x_0) + H_i1 x_1) + ...
// rounded step by step, whatever the vector width (AVX2 when the CPU has it).
void dense_times(int n, const double* H, const double* x, double* y);

class IpoptQpSolver {
 public:
  explicit IpoptQpSolver(const IpoptQpOptions& options);
  ~IpoptQpSolver();
  IpoptQpSolver(const IpoptQpSolver&) = delete;
  IpoptQpSolver& operator=(const IpoptQpSolver&) = delete;

  // keep_going is called once per Ipopt iteration; returning false stops the
  // solve (status kStoppedByCallback). start is used when options.warm_start.
  QpSolveResult solve(const QpProblem& problem, const QpPoint& start, const std::function<bool()>& keep_going);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadsim::mpc
