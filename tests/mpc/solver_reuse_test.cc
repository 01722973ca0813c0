// The MPC's Ipopt makes no system call while solving, and the solver reused
// across solves gives the solutions a fresh one gives.
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "controllers/mpc/convex_mpc.h"
#include "controllers/mpc/ipopt_options_memo.h"
#include "mpc_test_problems.h"

using namespace quadsim;
using namespace quadsim::mpc;

namespace {

// getrusage calls in this process: this definition takes the place of libc's
// for every caller (Ipopt's CpuTime()/SysTime() called it through the PLT).
std::atomic<long> g_getrusage_calls{0};

// Ipopt's gradient tolerance (1e-7) over the Hessian's smallest eigenvalue
// (2 x force weight = 2e-5) is 5 mN: two solves from different starting
// points agree to that; 10x margin.
constexpr double kReuseAgreementTol_N = 5e-2;
// Problems in each sequence: more than a trot cycle's contact patterns.
constexpr int kProblems = 30;

// Both solved, in the same iterations, to the same plan bit for bit.
void check_same_bits(const MpcResult& a, const MpcResult& b, int horizon_steps) {
  REQUIRE(a.status == MpcStatus::kSolved);
  REQUIRE(b.status == MpcStatus::kSolved);
  CHECK(a.iterations == b.iterations);
  for (int k = 0; k < horizon_steps; ++k) {
    for (Leg leg : kAllLegs) CHECK(a.plan[k][index(leg)] == b.plan[k][index(leg)]);
  }
}

}  // namespace

extern "C" int getrusage(int who, struct rusage* usage) {
  ++g_getrusage_calls;
  return static_cast<int>(::syscall(SYS_getrusage, who, usage));
}

TEST_CASE("MPC: a solve makes no getrusage call (Ipopt's timers read no clock)", "[mpc][syscalls]") {
  const MpcParams params = testing::laikago_params();
  ConvexMpc mpc(params);
  // The interposer above is live: a direct call counts.
  rusage u{};
  const long before_self = g_getrusage_calls;
  ::getrusage(RUSAGE_SELF, &u);
  REQUIRE(g_getrusage_calls == before_self + 1);

  const std::vector<MpcInput> problems = testing::trot_sequence(params, kProblems, 3);
  long iterations = 0;
  const long before = g_getrusage_calls;
  for (const MpcInput& in : problems) {
    const MpcResult r = mpc.solve(in);
    REQUIRE(r.status == MpcStatus::kSolved);
    iterations += r.iterations;
  }
  CHECK(iterations > 0);
  CHECK(g_getrusage_calls - before == 0);
}

TEST_CASE("MPC: the reused solver gives a fresh solver's solutions on a sequence of problems", "[mpc][reuse]") {
  MpcParams params = testing::laikago_params();
  ConvexMpc reused(params);
  const std::vector<MpcInput> problems = testing::trot_sequence(params, kProblems, 4);
  long reoptimized = 0;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const MpcResult r = reused.solve(problems[i]);
    reoptimized += reused.last_qp_result().reoptimized;
    // A fresh MPC: new Ipopt application, cold start, no remembered structure.
    MpcParams cold = params;
    cold.solver.warm_start = false;
    ConvexMpc fresh(cold);
    const MpcResult f = fresh.solve(problems[i]);
    INFO("problem " << i);
    REQUIRE(r.status == MpcStatus::kSolved);
    REQUIRE(f.status == MpcStatus::kSolved);
    double worst = 0.0;
    for (int k = 0; k < params.horizon_steps; ++k) {
      for (Leg leg : kAllLegs) worst = std::max(worst, (r.plan[k][index(leg)] - f.plan[k][index(leg)]).norm());
    }
    CHECK(worst < kReuseAgreementTol_N);
  }
  // The sequence did exercise the reuse (same pattern, ReOptimizeTNLP).
  CHECK(reoptimized > 0);
}

TEST_CASE("MPC: Ipopt's option look-ups are answered from memory from the second solve on, same solutions bit for bit",
          "[mpc][reuse][options]") {
  MpcParams remembering = testing::laikago_params();
  MpcParams asking = remembering;
  asking.solver.tuning.remember_options = false;
  ConvexMpc with_memory(remembering), without(asking);
  const std::vector<MpcInput> problems = testing::trot_sequence(remembering, kProblems, 5);
  long memory_answers = 0;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const IpoptOptionsMemoCounts before = ipopt_options_memo_counts();
    const MpcResult a = with_memory.solve(problems[i]);
    const IpoptOptionsMemoCounts middle = ipopt_options_memo_counts();
    const MpcResult b = without.solve(problems[i]);
    const IpoptOptionsMemoCounts after = ipopt_options_memo_counts();
    INFO("problem " << i);
    check_same_bits(a, b, remembering.horizon_steps);
    // The solver that does not remember leaves the counts alone.
    CHECK(after.answered_from_memory == middle.answered_from_memory);
    CHECK(after.asked_ipopt == middle.asked_ipopt);
    if (i > 0) memory_answers += middle.answered_from_memory - before.answered_from_memory;
  }
  // Each solve after the first reads its options (about 180 look-ups a solve) from memory.
  CHECK(memory_answers > 100 * static_cast<long>(problems.size() - 1));
}

namespace {

// A 3-variable QP with one row, x0 + x1 + x2 in [-1, 1], x in [-10, 10]:
// H either every lower entry (as to_qp_problem writes it) or its diagonal only.
QpProblem three_variable_qp(bool full_lower_triangle) {
  QpProblem qp;
  qp.n = 3;
  qp.m = 1;
  const Eigen::Matrix3d H = full_lower_triangle ? (Eigen::Matrix3d() << 4, 1, 0.5, 1, 3, 0.2, 0.5, 0.2, 2).finished()
                                                : Eigen::Vector3d(5, 6, 7).asDiagonal().toDenseMatrix();
  for (int col = 0; col < qp.n; ++col) {
    for (int row = col; row < qp.n; ++row) {
      if (!full_lower_triangle && row != col) continue;
      qp.h_row.push_back(row);
      qp.h_col.push_back(col);
      qp.h_val.push_back(H(row, col));
    }
  }
  qp.g = Eigen::Vector3d(1.0, -2.0, 0.5);
  qp.x_l = Eigen::VectorXd::Constant(qp.n, -10.0);
  qp.x_u = Eigen::VectorXd::Constant(qp.n, 10.0);
  qp.a_row = {0, 0, 0};
  qp.a_col = {0, 1, 2};
  qp.a_val = {1.0, 1.0, 1.0};
  qp.c_l = Eigen::VectorXd::Constant(1, -1.0);
  qp.c_u = Eigen::VectorXd::Constant(1, 1.0);
  return qp;
}

// Ipopt's tolerance (1e-7) on a Hessian of eigenvalues ~2..7; a dense H left
// over from the earlier problems would move the solution by ~0.1.
constexpr double kSolutionAgreementTol = 1e-5;

}  // namespace

TEST_CASE("MPC: a diagonal Hessian pattern solved after full lower-triangle ones gives a fresh solver's solution",
          "[mpc][reuse]") {
  const IpoptQpOptions options;
  const QpPoint start{Eigen::Vector3d::Zero(), {}, {}, {}};
  IpoptQpSolver reused(options);
  // Twice the full pattern (the second solve reuses it, its dense H left in place), then the diagonal, then full again.
  const QpProblem full = three_variable_qp(true), diagonal = three_variable_qp(false);
  const QpSolveResult f1 = reused.solve(full, start, {});
  const QpSolveResult f2 = reused.solve(full, start, {});
  const QpSolveResult d = reused.solve(diagonal, start, {});
  const QpSolveResult f3 = reused.solve(full, start, {});
  IpoptQpSolver fresh_diagonal(options), fresh_full(options);
  const QpSolveResult d_fresh = fresh_diagonal.solve(diagonal, start, {});
  const QpSolveResult f_fresh = fresh_full.solve(full, start, {});
  for (const QpSolveResult* r : {&f1, &f2, &d, &f3, &d_fresh, &f_fresh}) REQUIRE(r->status == QpSolveStatus::kSolved);
  CHECK(f2.reoptimized);
  INFO("diagonal: reused " << d.solution.x.transpose() << ", fresh " << d_fresh.solution.x.transpose());
  CHECK((d.solution.x - d_fresh.solution.x).cwiseAbs().maxCoeff() < kSolutionAgreementTol);
  INFO("full: reused " << f3.solution.x.transpose() << ", fresh " << f_fresh.solution.x.transpose());
  CHECK((f3.solution.x - f_fresh.solution.x).cwiseAbs().maxCoeff() < kSolutionAgreementTol);
  CHECK((f1.solution.x - f_fresh.solution.x).cwiseAbs().maxCoeff() < kSolutionAgreementTol);
}

TEST_CASE("MPC: dense_times sums each entry of H x in column order from zero, bit for bit, at every size", "[mpc][reuse]") {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::uniform_int_distribution<int> decade(-8, 8);
  for (int n = 1; n <= 40; ++n) {
    std::vector<double> H(static_cast<std::size_t>(n) * n), x(n), y(n), expected(n);
    // Magnitudes over 16 decades, so that the order of the sums shows in the bits; some signed zeros.
    for (double& h : H) h = value(rng) * std::pow(10.0, decade(rng));
    for (double& v : x) v = value(rng) * std::pow(10.0, decade(rng));
    H[0] = -0.0;
    x[n - 1] = -0.0;
    for (int i = 0; i < n; ++i) {
      double sum = 0.0;
      for (int j = 0; j < n; ++j) sum += H[static_cast<std::size_t>(j) * n + i] * x[j];
      expected[i] = sum;
    }
    dense_times(n, H.data(), x.data(), y.data());
    INFO("n = " << n);
    CHECK(std::memcmp(y.data(), expected.data(), sizeof(double) * n) == 0);
  }
}

TEST_CASE("MPC: keeping Ipopt's structure between solves of one pattern gives the same solutions bit for bit",
          "[mpc][reuse]") {
  MpcParams keeping = testing::laikago_params();
  MpcParams rebuilding = keeping;
  rebuilding.solver.tuning.same_structure = false;
  ConvexMpc with_structure(keeping), without(rebuilding);
  const std::vector<MpcInput> problems = testing::trot_sequence(keeping, kProblems, 6);
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const MpcResult a = with_structure.solve(problems[i]);
    const MpcResult b = without.solve(problems[i]);
    INFO("problem " << i << ", Ipopt status " << with_structure.last_qp_result().ipopt_status);
    check_same_bits(a, b, keeping.horizon_steps);
  }
}
