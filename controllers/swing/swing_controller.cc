#include "controllers/swing/swing_controller.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace quadsim::swing {
namespace {

double sign_of(FeedbackSign s) { return s == FeedbackSign::kCorrected ? 1.0 : -1.0; }

// Adds the feedback, clamps, flags saturation.
SwingTorque finish(SwingTorque out, const Vec3& tau_feedback, const SwingLawOptions& options) {
  out.tau_feedback = tau_feedback;
  const Vec3 raw = out.tau_feedback + out.tau_feedforward;
  out.tau = raw.cwiseMax(-options.torque_limit_Nm).cwiseMin(options.torque_limit_Nm);
  out.saturated = (out.tau.array() != raw.array()).any();
  return out;
}

// sigma_min(J) >= 2 |det J| / |J|_F^2: the eigenvalues l of J^T J multiply
// to det(J)^2, and the two larger ones to at most (trace / 2)^2, trace = |J|_F^2.
// Trusted only this far (times the trace, m^2) above the guard's threshold:
// the eigen solver's rounding is a few eps of l_max, the bound's a few eps of the trace.
constexpr double kBoundMargin = 1e-12;

double sigma_min_lower_bound(const Mat3& J) {
  const double trace = J.squaredNorm();
  return trace > 0.0 ? 2.0 * std::abs(J.determinant()) / trace : 0.0;
}

}  // namespace

OperationalInertia operational_space_inertia(const Mat3& J, const Mat3& M, const SwingLawOptions& options) {
  OperationalInertia out;
  const double bound = options.exact_sigma_min ? 0.0 : sigma_min_lower_bound(J);
  const double threshold_sq = options.singular_sigma_m * options.singular_sigma_m;
  if (!options.exact_sigma_min && bound * bound >= threshold_sq + kBoundMargin * J.squaredNorm()) {
    // Far from singular, as the eigenvalues would also say: skip them (a third of this function).
    out.jacobian_sigma_min_m = bound;
  } else {
    // sigma_min(J) = sqrt(l_min(J^T J)).
    const Eigen::SelfAdjointEigenSolver<Mat3> jtj(J.transpose() * J, Eigen::EigenvaluesOnly);
    out.jacobian_sigma_min_m = std::sqrt(std::max(0.0, jtj.eigenvalues().minCoeff()));
  }
  const Mat3 A = J * M.llt().solve(J.transpose());
  if (out.jacobian_sigma_min_m >= options.singular_sigma_m) {
    out.Lambda = A.llt().solve(Mat3::Identity());
    return out;
  }
  // Damped inverse: bounded as an eigenvalue of A goes to zero.
  out.near_singular = true;
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(0.5 * (A + A.transpose()));
  const Vec3 l = eig.eigenvalues();
  const double rho = options.singular_damping * l.cwiseAbs().maxCoeff();
  const Vec3 inv = l.array() / (l.array().square() + rho * rho);
  out.Lambda = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
  return out;
}

namespace {

// FFT from the leg's terms at (q, q').
SwingTorque feedforward_from(const LegTerms& t, const SwingInput& in, const SwingLawOptions& options) {
  const OperationalInertia oi = operational_space_inertia(t.J, t.M, options);
  // ERRATA 9: the operational-space bias is J' q'; eq. 3.5 prints J q''.
  const Vec3 bias = options.feedforward == Feedforward::kCorrected ? Vec3(t.J_dot * in.qd) : Vec3(t.J * in.qdd_measured);
  SwingTorque out;
  out.tau_feedforward = t.J.transpose() * oi.Lambda * (in.ref.foot.a_0 - bias) + t.C_qd + t.G;
  out.jacobian_sigma_min_m = oi.jacobian_sigma_min_m;
  out.near_singular = oi.near_singular;
  return out;
}

}  // namespace

SwingTorque swing_feedforward(const LegModel& model, const SwingInput& in, const SwingLawOptions& options) {
  return feedforward_from(model.terms(in.q, in.qd, in.g_0), in, options);
}

SwingTorque proposed_swing_torque(const LegModel& model, const SwingInput& in, const ProposedGains& gains,
                                  const SwingLawOptions& options) {
  // One evaluation of the leg's terms serves the feed-forward and the feedback's M.
  const LegTerms t = model.terms(in.q, in.qd, in.g_0);
  SwingTorque out = feedforward_from(t, in, options);
  const Vec3 e = in.ref.joint.q - in.q;
  const Vec3 ed = in.ref.joint.qd - in.qd;
  // ERRATA 8: eq. 3.4 prints M (-Kp e - Kd e'), positive feedback.
  const Vec3 pd = gains.kp_per_s2.cwiseProduct(e) + gains.kd_per_s.cwiseProduct(ed);
  return finish(out, sign_of(options.feedback_sign) * (t.M * pd), options);
}

SwingTorque jacobian_transpose_swing_torque(const LegModel& model, const SwingInput& in,
                                            const JacobianTransposeGains& gains, const SwingLawOptions& options) {
  const LegTerms t = model.terms(in.q, in.qd, in.g_0);
  SwingTorque out = feedforward_from(t, in, options);
  const Mat3& J = t.J;
  Vec3 force = Vec3::Zero();
  if (gains.error_space == ErrorSpace::kJoint) {
    // As the thesis applied it: joint errors mapped through J^T.
    force = gains.kp_N_per_rad.cwiseProduct(in.ref.joint.q - in.q) +
            gains.kd_Ns_per_rad.cwiseProduct(in.ref.joint.qd - in.qd);
  } else {
    // As ref. [6] defines it: a Cartesian spring-damper on the foot.
    force = gains.kp_N_per_m.cwiseProduct(in.ref.foot.p_0 - model.foot_position(in.q)) +
            gains.kd_Ns_per_m.cwiseProduct(in.ref.foot.v_0 - J * in.qd);
  }
  return finish(out, sign_of(options.feedback_sign) * (J.transpose() * force), options);
}

SwingTorque swing_torque(const LegModel& model, const SwingInput& in, const SwingParams& params) {
  if (params.law == SwingLaw::kProposed) return proposed_swing_torque(model, in, params.proposed, params.options);
  return jacobian_transpose_swing_torque(model, in, params.jacobian_transpose, params.options);
}

}  // namespace quadsim::swing
