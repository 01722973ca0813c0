#include "controllers/mpc/srb_model.h"

#include <algorithm>
#include <cmath>

#include <unsupported/Eigen/MatrixFunctions>

namespace quadsim::mpc {
namespace {

// discretise_flow sums the series of a nilpotent A up to this power (the SRB
// model needs A^2); beyond it, the matrix exponential.
constexpr int kMaxNilpotentOrder = 4;

}  // namespace

Mat3 rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 R;
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  return R;
}

Mat3 rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 R;
  R << c, 0, s, 0, 1, 0, -s, 0, c;
  return R;
}

Mat3 rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

Mat3 skew(const Vec3& r) {
  Mat3 S;
  S << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return S;
}

Mat3 world_inertia(const Mat3& inertia_B, double yaw) {
  const Mat3 Rz = rot_z(yaw);
  return Rz * inertia_B * Rz.transpose();
}

Mat3 world_inertia_inverse(const Mat3& inertia_B, double yaw) {
  const Mat3 Rz = rot_z(yaw);
  return Rz * inertia_B.inverse() * Rz.transpose();
}

Vector13 make_state(const Vec3& rpy, const Vec3& p_W, const Vec3& omega_W, const Vec3& v_W) {
  Vector13 x;
  x << rpy, p_W, omega_W, v_W, kGravityStateValue;
  return x;
}

Vector13 state_from_base(const BaseState& base) {
  return make_state(rpy_from_rotation(base.R_WB.toRotationMatrix()), base.p_W, base.omega_W, base.v_W);
}

Matrix13 continuous_A(double yaw) {
  Matrix13 A = Matrix13::Zero();
  A.block<3, 3>(kRoll, kWx) = rot_z(yaw).transpose();
  A.block<3, 3>(kPx, kVx) = Mat3::Identity();
  A(kVz, kGravityState) = 1.0;
  return A;
}

Eigen::Matrix<double, kStateDim, kForceDim> continuous_B_foot(const SrbModel& model, const Vec3& r_W,
                                                             double yaw) {
  Eigen::Matrix<double, kStateDim, kForceDim> B = Eigen::Matrix<double, kStateDim, kForceDim>::Zero();
  B.block<3, 3>(kWx, 0) = world_inertia_inverse(model.inertia_B, yaw) * skew(r_W);
  B.block<3, 3>(kVx, 0) = Mat3::Identity() / model.mass_kg;
  return B;
}

InputMatrix continuous_B(const SrbModel& model, const PerLeg<Vec3>& r_foot_W, double yaw) {
  InputMatrix B;
  for (Leg leg : kAllLegs) {
    B.block<kStateDim, kForceDim>(0, kForceDim * static_cast<int>(index(leg))) =
        continuous_B_foot(model, r_foot_W[index(leg)], yaw);
  }
  return B;
}

DiscreteSystem discretise(const Matrix13& A_c, const InputMatrix& B_c, double dt_s) {
  constexpr int n = kStateDim + kInputDim;
  Eigen::Matrix<double, n, n> M = Eigen::Matrix<double, n, n>::Zero();
  M.topLeftCorner<kStateDim, kStateDim>() = A_c * dt_s;
  M.topRightCorner<kStateDim, kInputDim>() = B_c * dt_s;
  const Eigen::Matrix<double, n, n> E = M.exp();
  return {E.topLeftCorner<kStateDim, kStateDim>(), E.topRightCorner<kStateDim, kInputDim>()};
}

DiscreteFlow discretise_flow(const Matrix13& A_c, double dt_s) {
  // A nilpotent A (the SRB model's: omega feeds the angles, g feeds v, v feeds
  // p, so A^3 = 0) has a finite exponential series, exact and far cheaper
  // than the 26 x 26 Pade exponential: A_d = sum (A dt)^k / k!, Gamma = dt
  // sum (A dt)^k / (k+1)!. Powers are checked for exact zero, so any other A
  // takes the general path.
  const Matrix13 A = A_c * dt_s;
  Matrix13 power = A;
  DiscreteFlow flow{Matrix13::Identity() + A, dt_s * (Matrix13::Identity() + 0.5 * A)};
  double factorial = 1.0;
  for (int k = 2; k <= kMaxNilpotentOrder; ++k) {
    power = (power * A).eval();
    if ((power.array() == 0.0).all()) return flow;
    factorial *= k;
    flow.A_d += power / factorial;
    flow.Gamma += dt_s * power / (factorial * (k + 1));
  }
  constexpr int n = 2 * kStateDim;
  Eigen::Matrix<double, n, n> M = Eigen::Matrix<double, n, n>::Zero();
  M.topLeftCorner<kStateDim, kStateDim>() = A_c * dt_s;
  M.topRightCorner<kStateDim, kStateDim>() = Matrix13::Identity() * dt_s;
  const Eigen::Matrix<double, n, n> E = M.exp();
  return {E.topLeftCorner<kStateDim, kStateDim>(), E.topRightCorner<kStateDim, kStateDim>()};
}

}  // namespace quadsim::mpc
