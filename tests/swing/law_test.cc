// The swing laws as functions: computed torque on the reference, the damped
// operational-space inertia, clamping, and why law (i) as the thesis applied
// it cannot be stable (linearised error dynamics).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "controllers/leg/chain_leg.h"
#include "controllers/leg/thesis_leg.h"
#include "controllers/swing/analytic_leg_plant.h"
#include "controllers/swing/swing_controller.h"
#include "laikago_figures.h"

using namespace quadsim;
using namespace quadsim::swing;

namespace {

// Products of O(1) matrices of the closed-form models: rounding only.
constexpr double kModelTol = 1e-10;

SwingInput on_reference(const LegModel& m, double t) {
  SwingInput in;
  in.ref = circle_reference(m, CircleParams{}, KneeBranch::kBackward, t);
  in.q = in.ref.joint.q;
  in.qd = in.ref.joint.qd;
  return in;
}

// Largest real part of the linearised feedback-only error dynamics
// e'' = -M^-1 (P e + D e') (the exact feed-forward cancels the rest on the reference).
double max_real_eigenvalue(const Mat3& M, const Mat3& P, const Mat3& D) {
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  A.topRightCorner<3, 3>() = Mat3::Identity();
  A.bottomLeftCorner<3, 3>() = -M.inverse() * P;
  A.bottomRightCorner<3, 3>() = -M.inverse() * D;
  return Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>>(A).eigenvalues().real().maxCoeff();
}

}  // namespace

TEST_CASE("swing: on the reference, law (ii) is the inverse dynamics of q''_ref (ERRATA 9)", "[swing][law]") {
  for (auto params : {thesis_leg_params_isotropic(), thesis_leg_params_rod(ThesisDynamicsModel::kExact)}) {
    const ThesisLeg leg(params);
    for (double t : {0.0, 0.13, 0.5, 0.77}) {
      const SwingInput in = on_reference(leg, t);
      const SwingTorque u = proposed_swing_torque(leg, in, ProposedGains{});
      const Vec3 expected = leg.inverse_dynamics(in.q, in.qd, in.ref.joint.qdd, in.g_0);
      INFO("t = " << t << ", tau " << u.tau.transpose() << ", M q''_ref + C q' + G " << expected.transpose());
      CHECK((u.tau - expected).norm() < kModelTol);
      CHECK(u.tau_feedback.norm() < kModelTol);
      CHECK_FALSE(u.near_singular);
      CHECK_FALSE(u.saturated);
    }
  }
}

TEST_CASE("swing: law (ii) works on a Laikago leg too (the locomotion's swing torque)", "[swing][law]") {
  const ChainLeg leg(laikago_leg_params(Leg::RL));
  const CircleParams c{leg.foot_position(Vec3(0.0, 0.07, -0.59)), 0.04, 0.5, 0.0};
  const Vec3 g_H(0.0, 0.0, -kGravity);
  // Closed loop on the exact model from the first reference point at rest.
  LegJointState x{circle_reference(leg, c, KneeBranch::kBackward, 0.0).joint.q, Vec3::Zero()};
  constexpr double kDt_s = 0.001;
  double late_error = 0.0;
  for (int k = 0; k < 2000; ++k) {
    SwingInput in;
    in.q = x.q;
    in.qd = x.qd;
    in.ref = circle_reference(leg, c, KneeBranch::kBackward, k * kDt_s);
    in.g_0 = g_H;
    const SwingTorque u = proposed_swing_torque(leg, in, ProposedGains{});
    if (k * kDt_s >= 1.5) late_error = std::max(late_error, (leg.foot_position(x.q) - in.ref.foot.p_0).norm());
    x = rk4_leg_step(leg, x, u.tau, g_H, kDt_s);
  }
  // The analytic-plant target (measured 0.4 mm: the Laikago leg is 6x heavier
  // and this circle 16x more demanding than the thesis's, on the same Table 3.4 gains).
  constexpr double kLaikagoErrorBound_m = 1e-3;
  INFO("RL foot error over the last 0.5 s: " << late_error << " m");
  CHECK(late_error < kLaikagoErrorBound_m);
}

TEST_CASE("swing: Lambda is (J M^-1 J^T)^-1 away from singularities and damped near them", "[swing][law]") {
  const ThesisLeg leg(thesis_leg_params_isotropic());
  const SwingLawOptions opt;
  const Vec3 q_ok(0.1, -0.6, 1.3);
  const Mat3 J = leg.jacobian(q_ok), M = leg.mass_matrix(q_ok);
  const OperationalInertia ok = operational_space_inertia(J, M, opt);
  CHECK_FALSE(ok.near_singular);
  CHECK((ok.Lambda * (J * M.inverse() * J.transpose()) - Mat3::Identity()).norm() < kModelTol);

  // Straight knee: J loses rank; the undamped inverse would be ~1e12 kg.
  const Vec3 q_straight(0.1, -0.2, 1e-6);
  const OperationalInertia s =
      operational_space_inertia(leg.jacobian(q_straight), leg.mass_matrix(q_straight), opt);
  CHECK(s.near_singular);
  CHECK(s.jacobian_sigma_min_m < opt.singular_sigma_m);
  CHECK(s.Lambda.allFinite());
  // Bounded by 1 / (2 rho) along the lost direction; rho = 1 % of l_max.
  const Mat3 A = leg.jacobian(q_straight) * leg.mass_matrix(q_straight).inverse() * leg.jacobian(q_straight).transpose();
  const double l_max = Eigen::SelfAdjointEigenSolver<Mat3>(A).eigenvalues().maxCoeff();
  CHECK(s.Lambda.norm() <= 1.0 / (2.0 * opt.singular_damping * l_max) * (1.0 + kModelTol));

  SwingInput in = on_reference(leg, 0.0);
  in.q = q_straight;
  const SwingTorque u = proposed_swing_torque(leg, in, ProposedGains{});
  CHECK(u.near_singular);
  CHECK(u.tau.allFinite());
}

TEST_CASE("swing: without exact_sigma_min, law (ii) gives the same torques and near_singular bit for bit, "
          "sigma_min a lower bound", "[swing][law]") {
  // Every Laikago leg from fully stretched (knee in line with the thigh: singular) to
  // folded, and guards from none to wide, so both sides of the guard are crossed.
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> angle(-1.0, 1.0), rate(-8.0, 8.0);
  int near_singular = 0, certified = 0;
  for (Leg which : kAllLegs) {
    const LegChainParams p = laikago_leg_params(which);
    const ChainLeg leg(p);
    const double q3_straight = p.knee_axis_sign * (std::atan2(p.p_knee_to_toe.z(), p.p_knee_to_toe.x()) -
                                                   std::atan2(p.p_pitch_to_knee.z(), p.p_pitch_to_knee.x()));
    for (double guard_m : {0.0, 0.01, 0.05, 0.2}) {
      for (int n = 0; n < 300; ++n) {
        SwingInput in;
        const double knee_offset = std::pow(10.0, -6.0 * std::uniform_real_distribution<double>(0.0, 1.0)(rng));
        in.q = Vec3(0.5 * angle(rng), angle(rng), q3_straight - knee_offset);
        in.qd = Vec3(rate(rng), rate(rng), rate(rng));
        in.ref.joint.q = in.q + 0.05 * Vec3(angle(rng), angle(rng), angle(rng));
        in.ref.joint.qd = Vec3(rate(rng), rate(rng), rate(rng));
        in.ref.foot.a_0 = Vec3(rate(rng), rate(rng), rate(rng));
        in.g_0 = Vec3(0.0, 0.0, -kGravity);
        SwingLawOptions exact;
        exact.singular_sigma_m = guard_m;
        SwingLawOptions bound = exact;
        bound.exact_sigma_min = false;
        const SwingTorque a = proposed_swing_torque(leg, in, ProposedGains{}, exact);
        const SwingTorque b = proposed_swing_torque(leg, in, ProposedGains{}, bound);
        INFO(name(which) << " guard " << guard_m << " q " << in.q.transpose() << " sigma " << a.jacobian_sigma_min_m);
        CHECK((a.tau.array() == b.tau.array()).all());
        CHECK((a.tau_feedforward.array() == b.tau_feedforward.array()).all());
        CHECK(a.near_singular == b.near_singular);
        CHECK(b.jacobian_sigma_min_m <= a.jacobian_sigma_min_m * (1.0 + kModelTol));
        near_singular += a.near_singular;
        certified += b.jacobian_sigma_min_m != a.jacobian_sigma_min_m;
      }
    }
  }
  // Both paths were taken: the bound cleared the guard, and the guard tripped.
  CHECK(near_singular > 0);
  CHECK(certified > 0);
}

TEST_CASE("swing: torques are clamped to the limits and flagged", "[swing][law]") {
  const ThesisLeg leg(thesis_leg_params_isotropic());
  SwingInput in = on_reference(leg, 0.0);
  in.q += Vec3(0.3, -0.3, 0.3);  // a large error
  SwingLawOptions opt;
  opt.torque_limit_Nm = Vec3(1.0, 2.0, 3.0);
  const SwingTorque u = proposed_swing_torque(leg, in, ProposedGains{}, opt);
  CHECK(u.saturated);
  CHECK((u.tau.cwiseAbs() - opt.torque_limit_Nm).maxCoeff() <= 0.0);
  CHECK((u.tau_feedback + u.tau_feedforward).cwiseAbs().maxCoeff() > opt.torque_limit_Nm.maxCoeff());
}

TEST_CASE("swing: law (i) with joint errors through J^T is unstable for either sign; ref. [6]'s form is not",
          "[swing][law][law-i]") {
  // J^T maps the hip-pitch error to abduction torque and the abduction error to
  // hip-pitch torque (J's column 1 is along y0, column 2 along x0 and z0), so
  // J^T Kp is indefinite whatever the sign: a saddle in the error dynamics.
  const ThesisLeg leg(thesis_leg_params_isotropic());
  const JacobianTransposeGains g;
  for (int i = 0; i < 16; ++i) {
    const SwingInput in = on_reference(leg, i / 16.0);
    const Mat3 J = leg.jacobian(in.q), M = leg.mass_matrix(in.q);
    for (double sign : {1.0, -1.0}) {
      const double joint = max_real_eigenvalue(M, sign * J.transpose() * g.kp_N_per_rad.asDiagonal(),
                                               sign * J.transpose() * g.kd_Ns_per_rad.asDiagonal());
      const double cartesian = max_real_eigenvalue(M, sign * J.transpose() * g.kp_N_per_m.asDiagonal() * J,
                                                   sign * J.transpose() * g.kd_Ns_per_m.asDiagonal() * J);
      INFO("t = " << i / 16.0 << " s, sign " << sign << ": max Re(eig) joint-error law " << joint
                  << " 1/s, Cartesian law " << cartesian << " 1/s");
      CHECK(joint > 1.0);  // grows faster than e per second
      if (sign > 0.0) CHECK(cartesian < 0.0);
      else CHECK(cartesian > 1.0);  // the printed sign is positive feedback in any space
    }
  }
}
