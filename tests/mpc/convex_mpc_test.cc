// The convex MPC: standing, constraints, optimality against independent solves.
#include <catch2/catch.hpp>

#include <random>

#include <Eigen/Cholesky>

#include "controllers/mpc/convex_mpc.h"
#include "controllers/mpc/reference_trajectory.h"
#include "mpc_test_problems.h"

using namespace quadsim;
using namespace quadsim::mpc;
using testing::nominal_feet_W;

namespace {

// Settled standing after 5 s: fz matches m g to 1e-3 N, but a slow vx-pitch
// mode (vx weight 1, x weight 0) is still decaying with |fx| ~0.1 N (0.05% of m g).
constexpr double kStandingForceTol_N = 0.5;
// Same, for the moment on lever arms of about 0.4 m.
constexpr double kStandingMomentTol_Nm = 0.04;
// Steady height offset the force regularisation (1e-5 / N^2) buys against the z weight.
constexpr double kStandingHeightTol_m = 0.03;
// Constraint satisfaction after the final clamp: exact up to rounding of fz_max.
constexpr double kConstraintTol_N = 1e-9;
// Ipopt's gradient tolerance (1e-7) over the Hessian's smallest eigenvalue
// (2 x force weight = 2e-5) is 5 mN; 10x margin for the other solve's scaling.
constexpr double kForceAgreementTol_N = 5e-2;
// Two linear solvers under the same Ipopt iterations: rounding only (measured 2e-11 N), N.
constexpr double kSolverAgreementTol_N = 1e-6;
// Objectives agree to Ipopt's tolerance relative to the cost itself.
constexpr double kRelativeObjectiveTol = 1e-6;
// KKT residuals in Ipopt's units (tol 1e-7, multipliers of order 1e-3).
constexpr double kKktTol = 1e-6;
// A constraint counts as active below this slack (Ipopt ends ~1e-8 from an active bound), N.
constexpr double kActiveSlack_N = 1e-5;
// Position integration of the reference (exact for a constant heading).
constexpr double kReferenceTol = 1e-12;

Vec3 total_force(const PerLeg<Vec3>& f) {
  Vec3 s = Vec3::Zero();
  for (const Vec3& fi : f) s += fi;
  return s;
}

Vec3 total_moment(const PerLeg<Vec3>& f, const PerLeg<Vec3>& r) {
  Vec3 s = Vec3::Zero();
  for (std::size_t i = 0; i < kNumLegs; ++i) s += r[i].cross(f[i]);
  return s;
}

}  // namespace

TEST_CASE("MPC: Standing at rest: forces carry the weight with no moment", "[mpc]") {
  // Closed loop on the SRB model (exact discretisation at 1 ms, MPC every
  // 25 ms), four feet fixed on the ground, desired state = standing at rest.
  // The force regularisation makes the robot settle slightly below the
  // desired height; once settled, it is at rest, so the forces must balance
  // gravity and have no moment about the COM.
  const MpcParams params = testing::laikago_params();
  ConvexMpc mpc(params);
  const SrbModel model{params.mass_kg, params.inertia_B};
  MpcInput in = testing::standing_problem(params);
  const Vector13 x_des = in.x0;
  const PerLeg<Vec3> feet_W = [&] {
    PerLeg<Vec3> f = nominal_feet_W();
    for (Vec3& p : f) p += x_des.segment<3>(kPx);
    return f;
  }();
  Vector13 x = x_des;
  MpcResult r;
  for (int step = 0; step < 200; ++step) {  // 5 s
    in.x0 = x;
    for (Leg leg : kAllLegs) {
      for (int k = 0; k < params.horizon_steps; ++k) {
        in.r_foot_W[k][index(leg)] = feet_W[index(leg)] - x.segment<3>(kPx);
      }
    }
    r = mpc.solve(in);
    REQUIRE(r.status == MpcStatus::kSolved);
    InputVector u;
    for (Leg leg : kAllLegs) u.segment<3>(3 * index(leg)) = r.f_W[index(leg)];
    for (int s = 0; s < 25; ++s) {
      const DiscreteSystem d = discretise(continuous_A(x[kYaw]), continuous_B(model, in.r_foot_W[0], x[kYaw]), 0.001);
      x = d.A_d * x + d.B_d * u;
    }
  }
  const Vec3 F = total_force(r.f_W);
  INFO("sum f = " << F.transpose() << ", m g = " << params.mass_kg * kGravity << ", height error "
                  << x[kPz] - x_des[kPz] << " m, pitch " << x[kPitch] << " rad, vx " << x[kVx] << " m/s");
  CHECK(std::abs(F.z() - params.mass_kg * kGravity) < kStandingForceTol_N);
  CHECK(std::abs(F.x()) < kStandingForceTol_N);
  CHECK(std::abs(F.y()) < kStandingForceTol_N);
  const Vec3 M = total_moment(r.f_W, in.r_foot_W[0]);
  INFO("moment = " << M.transpose());
  CHECK(M.cwiseAbs().maxCoeff() < kStandingMomentTol_Nm);
  CHECK(std::abs(x[kPz] - x_des[kPz]) < kStandingHeightTol_m);
  CHECK(mpc.stats().reoptimizations == 199);
  CHECK(mpc.stats().fallbacks == 0);
}

TEST_CASE("MPC: Every solution satisfies its constraints (random batch)", "[mpc]") {
  const MpcParams params = testing::laikago_params();
  ConvexMpc mpc(params);
  std::mt19937 rng(11);
  int solved = 0;
  for (int i = 0; i < 60; ++i) {
    const MpcInput in = testing::random_problem(params, rng);
    const MpcResult r = mpc.solve(in);
    REQUIRE(r.plan.size() == static_cast<std::size_t>(params.horizon_steps));
    solved += r.status == MpcStatus::kSolved;
    INFO("problem " << i << " status " << to_string(r.status));
    CHECK(constraint_violation(params, in.contact, r.plan) <= kConstraintTol_N);
    for (Leg leg : kAllLegs) {
      CHECK(r.f_W[index(leg)].allFinite());
      if (!in.contact[0][index(leg)]) CHECK(r.f_W[index(leg)].isZero(0.0));
    }
  }
  CHECK(solved == 60);
}

TEST_CASE("MPC: Equality-only problem matches the closed-form solve of the condensed QP", "[mpc][optimality]") {
  // Standing with a small height and pitch change, loose bounds: no bound or pyramid row is active.
  MpcParams params = testing::laikago_params();
  params.fz_min_N = 1.0;
  params.mu = 5.0;
  ConvexMpc mpc(params);
  MpcInput in = testing::standing_problem(params);
  for (Vector13& x : in.x_ref) {
    x[kPz] += 0.003;
    x[kPitch] = 0.01;
  }
  const MpcResult r = mpc.solve(in);
  REQUIRE(r.status == MpcStatus::kSolved);
  const CondensedQp& c = mpc.last_condensed();
  const Eigen::MatrixXd H = c.H.selfadjointView<Eigen::Lower>();
  const Eigen::VectorXd u_star = H.ldlt().solve(-c.g);
  for (std::size_t i = 0; i < c.vars.size(); ++i) {
    const Vec3 f_star = u_star.segment<3>(3 * i);
    const Vec3 f = r.plan[c.vars[i].step][index(c.vars[i].leg)];
    // The closed-form optimum is strictly inside the constraints.
    REQUIRE(f_star.z() > params.fz_min_N);
    REQUIRE(std::abs(f_star.x()) < params.mu * f_star.z());
    REQUIRE(std::abs(f_star.y()) < params.mu * f_star.z());
    CHECK((f - f_star).cwiseAbs().maxCoeff() < kForceAgreementTol_N);
  }
  const double J_star = 0.5 * u_star.dot(H * u_star) + c.g.dot(u_star) + c.constant;
  CHECK(std::abs(r.objective - J_star) <= kRelativeObjectiveTol * J_star);
  // The condensing agrees with a forward simulation of the plan.
  CHECK(std::abs(plan_cost(params, in, r.plan) - r.objective) <= kRelativeObjectiveTol * r.objective);
}

TEST_CASE("MPC: KKT conditions hold with Ipopt's multipliers (re-optimised sequence)", "[mpc][optimality]") {
  const MpcParams params = testing::laikago_params();
  ConvexMpc mpc(params);
  int active_seen = 0;
  std::vector<MpcInput> problems = testing::trot_sequence(params, 15, 5);
  std::mt19937 rng(17);
  for (int i = 0; i < 15; ++i) problems.push_back(testing::random_problem(params, rng));
  for (const MpcInput& in : problems) {
    const MpcResult r = mpc.solve(in);
    REQUIRE(r.status == MpcStatus::kSolved);
    const QpProblem& qp = mpc.last_qp();
    const QpPoint& s = mpc.last_qp_result().solution;
    // Rebuild H and A from the triplets handed to Ipopt.
    Eigen::MatrixXd H, A;
    testing::dense_qp_matrices(qp, &H, &A);
    const Eigen::VectorXd stationarity = H * s.x + qp.g + A.transpose() * s.lambda - s.z_l + s.z_u;
    CHECK(stationarity.cwiseAbs().maxCoeff() < kKktTol);
    const Eigen::VectorXd Ax = A * s.x;
    for (int i = 0; i < qp.n; ++i) {
      CHECK(s.z_l[i] >= 0);
      CHECK(s.z_u[i] >= 0);
      if (qp.x_l[i] > -kIpoptInfinity) {
        CHECK(s.z_l[i] * (s.x[i] - qp.x_l[i]) < kKktTol);
        active_seen += s.x[i] - qp.x_l[i] < kActiveSlack_N;
      }
      if (qp.x_u[i] < kIpoptInfinity) CHECK(s.z_u[i] * (qp.x_u[i] - s.x[i]) < kKktTol);
    }
    for (int j = 0; j < qp.m; ++j) {
      CHECK(s.lambda[j] >= -kKktTol);  // rows are c(x) <= 0: lambda >= 0
      CHECK(s.lambda[j] * (qp.c_u[j] - Ax[j]) < kKktTol);
      active_seen += qp.c_u[j] - Ax[j] < kActiveSlack_N;
    }
  }
  INFO("active bounds and rows: " << active_seen);
  CHECK(active_seen > 0);  // the problems exercise active constraints
  CHECK(mpc.stats().reoptimizations > 0);
}

TEST_CASE("MPC: Condensed and sparse (states as variables) formulations agree", "[mpc][optimality]") {
  const MpcParams params = testing::laikago_params();
  ConvexMpc mpc(params);
  std::mt19937 rng(21);
  for (int i = 0; i < 6; ++i) {
    const MpcInput in = testing::random_problem(params, rng);
    const MpcResult r = mpc.solve(in);
    const testing::SparseSolution s = testing::solve_sparse_formulation(params, in);
    REQUIRE(r.status == MpcStatus::kSolved);
    REQUIRE(s.solved);
    INFO("problem " << i << ": condensed J = " << r.objective << ", sparse J = " << s.objective);
    CHECK(std::abs(r.objective - s.objective) <= kRelativeObjectiveTol * std::max(1.0, s.objective));
    for (int k = 0; k < params.horizon_steps; ++k) {
      for (Leg leg : kAllLegs) {
        CHECK((r.plan[k][index(leg)] - s.plan[k][index(leg)]).cwiseAbs().maxCoeff() < kForceAgreementTol_N);
      }
    }
  }
}

TEST_CASE("MPC: the sparse LDL^T and MUMPS give the same plans along a trot", "[mpc][optimality][sparse_ldl]") {
  // Same Ipopt iterations on the same KKT systems; only the factorisation
  // differs, so plans agree far inside Ipopt's own tolerance.
  MpcParams with_ldl = testing::laikago_params(), with_mumps = testing::laikago_params();
  with_mumps.solver.tuning.linear_solver = LinearSolver::kMumps;
  ConvexMpc a(with_ldl), b(with_mumps);
  double worst_N = 0.0;
  for (const MpcInput& in : testing::trot_sequence(with_ldl, 40, 5)) {
    const MpcResult ra = a.solve(in), rb = b.solve(in);
    REQUIRE(ra.status == MpcStatus::kSolved);
    REQUIRE(rb.status == MpcStatus::kSolved);
    CHECK(ra.iterations == rb.iterations);
    for (int k = 0; k < with_ldl.horizon_steps; ++k) {
      for (Leg leg : kAllLegs) {
        worst_N = std::max(worst_N, (ra.plan[k][index(leg)] - rb.plan[k][index(leg)]).cwiseAbs().maxCoeff());
      }
    }
  }
  INFO("largest force difference " << worst_N << " N");
  CHECK(worst_N < kSolverAgreementTol_N);
}

namespace {

// The condensing from its definition: the weighted response rows M of the
// states x_1..x_N to each force (simulated from x0 = 0, one unit force at a
// time) and e of the free response, as in the thesis, dense.
void condense_by_simulation(const MpcParams& p, const MpcInput& in, const std::vector<ForceVariable>& vars,
                            Eigen::MatrixXd* M, Eigen::VectorXd* e) {
  const int N = p.horizon_steps;
  const double yaw = in.x0[kYaw];
  const SrbModel model{p.mass_kg, p.inertia_B};
  const DiscreteFlow flow = discretise_flow(continuous_A(yaw), p.dt_s);
  const Vector13 sqrt_w = p.state_weights.cwiseSqrt();
  const int n = kForceDim * static_cast<int>(vars.size());
  M->setZero(N * kStateDim, n);
  e->resize(N * kStateDim);
  Vector13 x = in.x0;
  for (int k = 0; k < N; ++k) {
    x = flow.A_d * x;
    e->segment<kStateDim>(k * kStateDim) = sqrt_w.cwiseProduct(x - in.x_ref[k]);
  }
  for (int c = 0; c < n; ++c) {
    const ForceVariable& var = vars[c / kForceDim];
    Vector13 xf = Vector13::Zero();
    for (int k = 0; k < N; ++k) {
      InputVector u = InputVector::Zero();
      if (k == var.step) u[kForceDim * static_cast<int>(index(var.leg)) + c % kForceDim] = 1.0;
      xf = flow.A_d * xf + flow.Gamma * (continuous_B(model, in.r_foot_W[k], yaw) * u);
      M->col(c).segment<kStateDim>(k * kStateDim) = sqrt_w.cwiseProduct(xf);
    }
  }
}

}  // namespace

TEST_CASE("MPC: the condensed H, g and constant equal 2 (M^T M + alpha I), 2 M^T e and |e|^2 of the simulated responses along a trot", "[mpc][condense]") {
  // condense() sums per pair of horizon steps in another order than the
  // dense products; they differ by rounding only.
  constexpr double kRelativeRoundingTol = 1e-12;
  const MpcParams params = testing::laikago_params();
  CondensedQp c;
  for (const MpcInput& in : testing::trot_sequence(params, 12, 3)) {
    condense(params, in, &c);
    const int n = static_cast<int>(c.H.rows());
    REQUIRE(n == kForceDim * static_cast<int>(c.vars.size()));
    Eigen::MatrixXd M;
    Eigen::VectorXd e;
    condense_by_simulation(params, in, c.vars, &M, &e);
    Eigen::MatrixXd H_full = 2.0 * M.transpose() * M;
    H_full.diagonal().array() += 2.0 * params.force_weight;
    const Eigen::MatrixXd H_lower = c.H.triangularView<Eigen::Lower>();
    const Eigen::MatrixXd expected_lower = H_full.triangularView<Eigen::Lower>();
    CHECK((H_lower - expected_lower).cwiseAbs().maxCoeff() <= kRelativeRoundingTol * H_full.cwiseAbs().maxCoeff());
    const Eigen::VectorXd g_full = 2.0 * M.transpose() * e;
    CHECK((c.g - g_full).cwiseAbs().maxCoeff() <= kRelativeRoundingTol * std::max(1.0, g_full.cwiseAbs().maxCoeff()));
    CHECK(std::abs(c.constant - e.squaredNorm()) <= kRelativeRoundingTol * std::max(1.0, e.squaredNorm()));
  }
}

TEST_CASE("MPC: Reference from a velocity command", "[mpc]") {
  const Vector13 x0 = make_state(Vec3(0.1, -0.1, 0.5), Vec3(1, 2, 0.4), Vec3(0.3, 0.2, 0.1), Vec3::Zero());
  SECTION("straight, heading frame") {
    const auto ref = make_reference(x0, Command{0.5, 0.2, 0.0}, 0.42, 10, 0.025);
    REQUIRE(ref.size() == 10);
    const Vec3 v_W = rot_z(0.5) * Vec3(0.5, 0.2, 0);
    for (int k = 0; k < 10; ++k) {
      const double t = 0.025 * (k + 1);
      CHECK(ref[k][kRoll] == 0);
      CHECK(ref[k][kPitch] == 0);
      CHECK(ref[k][kYaw] == 0.5);
      CHECK(std::abs(ref[k][kPx] - (1 + v_W.x() * t)) < kReferenceTol);
      CHECK(std::abs(ref[k][kPy] - (2 + v_W.y() * t)) < kReferenceTol);
      CHECK(ref[k][kPz] == 0.42);
      CHECK((ref[k].segment<3>(kVx) - v_W).cwiseAbs().maxCoeff() < kReferenceTol);
      CHECK(ref[k].segment<3>(kWx).isZero(0.0));
      CHECK(ref[k][kGravityState] == -kGravity);
    }
  }
  SECTION("turning") {
    const auto ref = make_reference(x0, Command{0.0, 0.0, 0.8}, 0.42, 10, 0.025);
    CHECK(std::abs(ref[9][kYaw] - (0.5 + 0.8 * 0.25)) < kReferenceTol);
    CHECK(ref[9][kWz] == 0.8);
    CHECK(ref[9][kPx] == 1.0);
  }
  SECTION("from a held heading: yaw and the velocity's direction start there, not at x0's yaw") {
    const double heading = 0.3;
    ReferenceOptions held;
    held.heading_rad = heading;
    const auto ref = make_reference(x0, Command{0.5, 0.2, 0.8}, 0.42, 10, 0.025, held);
    for (int k = 0; k < 10; ++k) {
      const double yaw = heading + 0.8 * 0.025 * (k + 1);
      CHECK(std::abs(ref[k][kYaw] - yaw) < kReferenceTol);
      const Vec3 v_W = rot_z(yaw) * Vec3(0.5, 0.2, 0);
      CHECK((ref[k].segment<3>(kVx) - v_W).cwiseAbs().maxCoeff() < kReferenceTol);
    }
    CHECK(std::abs(ref[0][kPx] - 1.0) < 0.025);  // the position still starts from x0's
  }
  SECTION("a bounded velocity error: the reference starts within the bound of x0's velocity, positions follow") {
    Vector13 fast = x0;
    fast[kVx] = 0.0;
    fast[kVy] = 1.5;  // pushed sideways
    const double bound = 0.2;
    ReferenceOptions bounded;
    bounded.heading_rad = 0.0;
    bounded.max_velocity_error_mps = bound;
    const auto ref = make_reference(fast, Command{0.5, 0.0, 0.0}, 0.42, 10, 0.025, bounded);
    const Eigen::Vector2d v0(0.0, 1.5), want(0.5, 0.0);
    const Eigen::Vector2d v_expected = v0 + (want - v0).normalized() * bound;
    Eigen::Vector2d p(1.0, 2.0);
    for (int k = 0; k < 10; ++k) {
      p += 0.025 * v_expected;
      CHECK(std::abs(ref[k][kVx] - v_expected.x()) < kReferenceTol);
      CHECK(std::abs(ref[k][kVy] - v_expected.y()) < kReferenceTol);
      CHECK(std::abs(ref[k][kPx] - p.x()) < kReferenceTol);
      CHECK(std::abs(ref[k][kPy] - p.y()) < kReferenceTol);
    }
    // Within the bound the command is the reference.
    ReferenceOptions loose;
    loose.max_velocity_error_mps = 10.0;
    const auto near = make_reference(x0, Command{0.5, 0.0, 0.0}, 0.42, 10, 0.025, loose);
    const auto free = make_reference(x0, Command{0.5, 0.0, 0.0}, 0.42, 10, 0.025);
    for (int k = 0; k < 10; ++k) CHECK(near[k] == free[k]);
  }
  SECTION("a commanded body pitch holds over the horizon, roll stays level") {
    ReferenceOptions pitched;
    pitched.pitch_rad = 0.1;
    const auto ref = make_reference(x0, Command{0.5, 0.0, 0.0}, 0.42, 10, 0.025, pitched);
    for (const Vector13& r : ref) {
      CHECK(r[kPitch] == 0.1);
      CHECK(r[kRoll] == 0.0);
      CHECK(r[kWy] == 0.0);
    }
  }
}

TEST_CASE("MPC: Parameters are validated with the field named", "[mpc]") {
  MpcParams p = testing::laikago_params();
  p.mu = -1;
  CHECK_THROWS_WITH(ConvexMpc(p), Catch::Contains("MpcParams.mu"));
  p = testing::laikago_params();
  p.fz_max_N = p.fz_min_N;
  CHECK_THROWS_WITH(ConvexMpc(p), Catch::Contains("fz_max_N"));
  p = testing::laikago_params();
  p.inertia_B(0, 0) = -1;
  CHECK_THROWS_WITH(ConvexMpc(p), Catch::Contains("inertia_B"));
}

TEST_CASE("MPC: the robot's mass, inertia and force bounds have no default, and validate names the one unset", "[mpc]") {
  CHECK_THROWS_WITH(ConvexMpc(MpcParams{}), Catch::Contains("MpcParams.mass_kg is unset"));
  const MpcParams robot = testing::laikago_params();
  MpcParams p = robot;
  p.inertia_B = MpcParams{}.inertia_B;
  CHECK_THROWS_WITH(ConvexMpc(p), Catch::Contains("MpcParams.inertia_B is unset"));
  p = robot;
  p.fz_min_N = MpcParams{}.fz_min_N;
  CHECK_THROWS_WITH(ConvexMpc(p), Catch::Contains("MpcParams.fz_min_N is unset"));
  p = robot;
  p.fz_max_N = MpcParams{}.fz_max_N;
  CHECK_THROWS_WITH(ConvexMpc(p), Catch::Contains("MpcParams.fz_max_N is unset"));
  // with_robot_body sets all four from the robot: the bounds as multiples of its weight.
  const MpcParams set = with_robot_body(MpcParams{}, 12.5, Mat3::Identity(), 0.2, 5.0);
  CHECK_NOTHROW(validate(set));
  CHECK(set.fz_min_N == 0.2 * 12.5 * kGravity);
  CHECK(set.fz_max_N == 5.0 * 12.5 * kGravity);
}
