#include "controllers/leg/leg_model.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <sstream>

namespace quadsim {

namespace {

// Below this reciprocal condition number J is treated as singular: the rates
// it would give are dominated by rounding.
constexpr double kMinJacobianRcond = 1e-9;

// rcond_1(J) = 1 / (|J|_1 |J^-1|_1) from the exact 3x3 inverse (cofactors over
// det). Eigen's rcond() estimates |J^-1|_1 from below, so its rcond is at
// least this; trusted this factor above the threshold, far beyond either
// computation's rounding (relative cond(J) eps <= 1e-6 there).
constexpr double kRcondBoundFactor = 1e3;

double reciprocal_condition(const Mat3& J) {
  const Mat3 inverse = J.inverse();
  return 1.0 / (J.cwiseAbs().colwise().sum().maxCoeff() * inverse.cwiseAbs().colwise().sum().maxCoeff());
}

}  // namespace

Eigen::PartialPivLU<Mat3> factor_leg_jacobian(const Mat3& J, const Vec3& q) {
  Eigen::PartialPivLU<Mat3> lu(J);
  // Well conditioned, as nearly every swing step: settled without Eigen's estimate (NaN falls through).
  if (reciprocal_condition(J) >= kRcondBoundFactor * kMinJacobianRcond) return lu;
  const double rcond = lu.rcond();
  if (!(rcond > kMinJacobianRcond)) {
    std::ostringstream msg;
    msg << "leg Jacobian is singular at q = (" << q.x() << ", " << q.y() << ", " << q.z()
        << ") rad (rcond " << rcond << " < " << kMinJacobianRcond << ")";
    throw std::domain_error(msg.str());
  }
  return lu;
}

namespace {

Vec3 solve_jacobian(const Mat3& J, const Vec3& rhs, const Vec3& q) { return factor_leg_jacobian(J, q).solve(rhs); }

}  // namespace

double LegModel::kinetic_energy(const Vec3& q, const Vec3& qd) const {
  return 0.5 * qd.dot(mass_matrix(q) * qd);
}

LegDynamics LegModel::dynamics(const Vec3& q, const Vec3& qd, const Vec3& g_0) const {
  return {mass_matrix(q), coriolis(q, qd), gravity_torque(q, g_0)};
}

LegTerms LegModel::terms(const Vec3& q, const Vec3& qd, const Vec3& g_0) const {
  const LegDynamics d = dynamics(q, qd, g_0);
  return {d.M, d.C * qd, d.G, jacobian(q), jacobian_dot(q, qd)};
}

Vec3 LegModel::forward_dynamics(const Vec3& q, const Vec3& qd, const Vec3& tau, const Vec3& g_0) const {
  const LegDynamics d = dynamics(q, qd, g_0);
  return d.M.llt().solve(tau - d.C * qd - d.G);
}

Vec3 LegModel::inverse_dynamics(const Vec3& q, const Vec3& qd, const Vec3& qdd, const Vec3& g_0) const {
  const LegDynamics d = dynamics(q, qd, g_0);
  return d.M * qdd + d.C * qd + d.G;
}

Vec3 LegModel::joint_rates_from_foot_velocity(const Vec3& q, const Vec3& v_0) const {
  return solve_jacobian(jacobian(q), v_0, q);
}

Vec3 LegModel::joint_accelerations(const Vec3& q, const Vec3& qd, const Vec3& a_0) const {
  return solve_jacobian(jacobian(q), a_0 - jacobian_dot(q, qd) * qd, q);
}

JointRates LegModel::joint_rates_and_accelerations(const Vec3& q, const Vec3& v_0, const Vec3& a_0) const {
  return joint_rates_from(jacobian(q), q, v_0, a_0, [&](const Vec3& qd) { return jacobian_dot(q, qd); });
}

}  // namespace quadsim
