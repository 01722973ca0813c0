// The QP handed to Ipopt and where its solve starts: the two pyramid
// formulations and the warm start from the unconstrained minimiser.
#include <catch2/catch.hpp>

#include <random>

#include <Eigen/Cholesky>

#include "controllers/mpc/convex_mpc.h"
#include "mpc_test_problems.h"

using namespace quadsim;
using namespace quadsim::mpc;

namespace {

// Rounding of a change of variables with entries of order 1 on forces of order 100 N.
constexpr double kTransformTol = 1e-9;
// Two formulations under the same Ipopt iterates in exact arithmetic: their
// rounding differs (T^T H T), and H's weak directions (its smallest
// eigenvalue is 2e-5) amplify it; measured 4.3e-5 N, 50x below the solver's tolerance, N.
constexpr double kSameIteratesTol_N = 1e-3;
// Two starts of one QP end within Ipopt's tolerance of its optimum: tol 1e-7
// over H's smallest eigenvalue (2e-5) is 5 mN; 10x margin (as convex_mpc_test.cc).
constexpr double kSolverToleranceForce_N = 5e-2;
constexpr double kRelativeObjectiveTol = 1e-6;
// The unconstrained minimiser against Eigen's LDL^T of the same H, relative.
constexpr double kMinimiserTol = 1e-9;

MpcParams with_formulation(QpFormulation f) {
  MpcParams p = testing::laikago_params();
  p.solver.formulation = f;
  return p;
}

double largest_plan_difference(const MpcResult& a, const MpcResult& b) {
  double worst = 0.0;
  for (std::size_t k = 0; k < a.plan.size(); ++k)
    for (Leg leg : kAllLegs) worst = std::max(worst, (a.plan[k][index(leg)] - b.plan[k][index(leg)]).cwiseAbs().maxCoeff());
  return worst;
}

}  // namespace

TEST_CASE("MPC: kPyramidBounds's variables are the slacks of the faces fx <= mu fz and fy <= mu fz", "[mpc][formulation]") {
  const MpcParams p = with_formulation(QpFormulation::kPyramidBounds);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    const double fz = 50.0 + 40.0 * u(rng);
    const Vec3 f(p.mu * fz * u(rng), p.mu * fz * u(rng), fz);
    const Vec3 v = solution_from_force(p, f);
    CHECK(std::abs(v.x() - (p.mu * f.z() - f.x())) <= kTransformTol * fz);
    CHECK(std::abs(v.y() - (p.mu * f.z() - f.y())) <= kTransformTol * fz);
    CHECK(v.z() == f.z());
    CHECK((pyramid_bounds_transform(p.mu) * v - f).cwiseAbs().maxCoeff() <= kTransformTol * fz);
    Eigen::VectorXd x(3);
    x = v;
    CHECK((force_from_solution(p, x, 0) - f).cwiseAbs().maxCoeff() <= kTransformTol * fz);
  }
}

TEST_CASE("MPC: kPyramidBounds's QP is the force QP in other variables: same cost, its bounds and rows the four faces",
          "[mpc][formulation]") {
  const MpcParams p = with_formulation(QpFormulation::kPyramidBounds);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  CondensedQp c;
  QpProblem qp;
  for (const MpcInput& in : testing::trot_sequence(p, 6, 11)) {
    condense(p, in, &c);
    to_qp_problem(p, c, &qp);
    const int nf = static_cast<int>(c.vars.size());
    REQUIRE(qp.n == kForceDim * nf);
    REQUIRE(qp.m == 2 * nf);
    Eigen::MatrixXd H, A;
    testing::dense_qp_matrices(qp, &H, &A);
    const Eigen::MatrixXd H_force = c.H.selfadjointView<Eigen::Lower>();
    // A random point inside the pyramids, in both sets of variables.
    Eigen::VectorXd x(qp.n), f(qp.n);
    for (int i = 0; i < nf; ++i) {
      const double fz = 60.0 + 30.0 * u(rng);
      const Vec3 force(p.mu * fz * u(rng), p.mu * fz * u(rng), fz);
      f.segment<3>(kForceDim * i) = force;
      x.segment<3>(kForceDim * i) = solution_from_force(p, force);
    }
    const double cost_force = 0.5 * f.dot(H_force * f) + c.g.dot(f);
    const double cost_qp = 0.5 * x.dot(H * x) + qp.g.dot(x);
    CHECK(std::abs(cost_qp - cost_force) <= kTransformTol * std::max(1.0, std::abs(cost_force)));
    const Eigen::VectorXd rows = A * x;
    for (int i = 0; i < nf; ++i) {
      const Vec3 force = f.segment<3>(kForceDim * i);
      // Bounds: a = mu fz - fx >= 0, b = mu fz - fy >= 0, fz in [fz_min, fz_max].
      CHECK(qp.x_l.segment<3>(kForceDim * i) == Vec3(0.0, 0.0, p.fz_min_N));
      CHECK(qp.x_u[kForceDim * i + 2] == p.fz_max_N);
      CHECK(qp.x_u[kForceDim * i] >= kIpoptInfinity);
      // Rows <= 0: -fx - mu fz and -fy - mu fz.
      CHECK(std::abs(rows[2 * i] - (-force.x() - p.mu * force.z())) <= kTransformTol * force.z());
      CHECK(std::abs(rows[2 * i + 1] - (-force.y() - p.mu * force.z())) <= kTransformTol * force.z());
    }
    CHECK((qp.c_u.array() == 0.0).all());
    CHECK((qp.c_l.array() <= -kIpoptInfinity).all());
  }
}

TEST_CASE("MPC: both pyramid formulations take the same Ipopt iterations to the same plans along a trot",
          "[mpc][formulation][optimality]") {
  // The same barrier problem: a bound a >= 0 and a row fx - mu fz <= 0 with
  // its slack give Ipopt the same Newton steps and step lengths.
  ConvexMpc rows(with_formulation(QpFormulation::kPyramidRows)), bounds(with_formulation(QpFormulation::kPyramidBounds));
  double worst_N = 0.0;
  for (const MpcInput& in : testing::trot_sequence(testing::laikago_params(), 40, 5)) {
    const MpcResult a = rows.solve(in), b = bounds.solve(in);
    REQUIRE(a.status == MpcStatus::kSolved);
    REQUIRE(b.status == MpcStatus::kSolved);
    CHECK(a.iterations == b.iterations);
    worst_N = std::max(worst_N, largest_plan_difference(a, b));
  }
  INFO("largest force difference " << worst_N << " N");
  CHECK(worst_N < kSameIteratesTol_N);
  CHECK(rows.stats().unconstrained_starts == bounds.stats().unconstrained_starts);
}

TEST_CASE("MPC: solve_unconstrained is -H^-1 g, and refuses an H that is not positive definite", "[mpc][warm_start]") {
  const MpcParams p = testing::laikago_params();
  CondensedQp c;
  UnconstrainedSolve s;
  for (const MpcInput& in : testing::trot_sequence(p, 4, 2)) {
    condense(p, in, &c);
    REQUIRE(solve_unconstrained(c.H, c.g, &s));
    const Eigen::MatrixXd H = c.H.selfadjointView<Eigen::Lower>();
    const Eigen::VectorXd expected = -H.ldlt().solve(c.g);
    CHECK((s.u - expected).cwiseAbs().maxCoeff() <= kMinimiserTol * expected.cwiseAbs().maxCoeff());
  }
  Eigen::MatrixXd indefinite = Eigen::MatrixXd::Identity(12, 12);
  indefinite(5, 5) = -1.0;
  CHECK_FALSE(solve_unconstrained(indefinite, Eigen::VectorXd::Ones(12), &s));
}

TEST_CASE("MPC: the start from the unconstrained minimiser ends at the same plans to the solver's tolerance, in fewer iterations",
          "[mpc][warm_start][optimality]") {
  MpcParams off = testing::laikago_params();
  off.solver.unconstrained_start = false;
  ConvexMpc with(testing::laikago_params()), without(off);
  double worst_N = 0.0;
  long iterations_with = 0, iterations_without = 0;
  for (const MpcInput& in : testing::trot_sequence(off, 60, 8)) {
    const MpcResult a = with.solve(in), b = without.solve(in);
    REQUIRE(a.status == MpcStatus::kSolved);
    REQUIRE(b.status == MpcStatus::kSolved);
    worst_N = std::max(worst_N, largest_plan_difference(a, b));
    CHECK(std::abs(a.objective - b.objective) <= kRelativeObjectiveTol * std::max(1.0, std::abs(b.objective)));
    iterations_with += a.iterations;
    iterations_without += b.iterations;
  }
  INFO("largest force difference " << worst_N << " N; iterations " << iterations_with << " against " << iterations_without);
  CHECK(worst_N < kSolverToleranceForce_N);
  CHECK(with.stats().unconstrained_starts > 30);  // of the 59 warm-started solves
  CHECK(without.stats().unconstrained_starts == 0);
  CHECK(iterations_with < iterations_without);
  CHECK(with.stats().unconstrained_restarts == 0);
}

TEST_CASE("MPC: no start from the unconstrained minimiser after a solution with an active constraint", "[mpc][warm_start]") {
  // Little friction and a sideways command: the feet push at the pyramid's faces.
  MpcParams p = testing::laikago_params();
  p.mu = 0.05;
  ConvexMpc mpc(p);
  MpcInput in = testing::standing_problem(p);
  for (Vector13& x : in.x_ref) x[kVy] = 1.0;
  const MpcResult first = mpc.solve(in);
  REQUIRE(first.status == MpcStatus::kSolved);
  const QpPoint& s = mpc.last_qp_result().solution;
  const double largest = std::max({s.z_l.maxCoeff(), s.z_u.maxCoeff(), s.lambda.maxCoeff()});
  REQUIRE(largest > 1e-3);  // an active constraint (kActiveMultiplier)
  const MpcResult second = mpc.solve(in);
  REQUIRE(second.status == MpcStatus::kSolved);
  CHECK(mpc.stats().unconstrained_starts == 0);
}

TEST_CASE("MPC: a solve from the unconstrained minimiser that has not converged in time starts again from the previous solution",
          "[mpc][warm_start]") {
  // With a cap of one iteration every such solve is abandoned and solved
  // again from the shifted previous solution: the plans are those of an MPC
  // without the unconstrained start, and each restart took one iteration more.
  MpcParams capped = testing::laikago_params(), off = testing::laikago_params();
  capped.solver.unconstrained_start_max_iter = 1;
  off.solver.unconstrained_start = false;
  ConvexMpc a(capped), b(off);
  for (const MpcInput& in : testing::trot_sequence(off, 20, 8)) {
    const MpcResult ra = a.solve(in), rb = b.solve(in);
    REQUIRE(ra.status == MpcStatus::kSolved);
    REQUIRE(rb.status == MpcStatus::kSolved);
    CHECK(largest_plan_difference(ra, rb) < kSolverToleranceForce_N);
  }
  CHECK(a.stats().unconstrained_starts > 5);
  CHECK(a.stats().unconstrained_restarts == a.stats().unconstrained_starts);
  CHECK(a.stats().total_iterations == b.stats().total_iterations + a.stats().unconstrained_restarts);
  CHECK(a.stats().fallbacks == 0);
}

TEST_CASE("MPC: unconstrained_start_max_iter is validated", "[mpc][warm_start]") {
  MpcParams p = testing::laikago_params();
  p.solver.unconstrained_start_max_iter = 0;
  CHECK_THROWS_WITH(validate(p), Catch::Contains("unconstrained_start_max_iter"));
}
