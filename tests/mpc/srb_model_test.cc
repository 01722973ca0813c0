// The SRB model: rotations, world inertia, continuous matrices, discretisation.
#include <catch2/catch.hpp>

#include <random>

#include <unsupported/Eigen/MatrixFunctions>

#include "controllers/mpc/srb_model.h"
#include "mpc_test_problems.h"

using namespace quadsim;
using namespace quadsim::mpc;

namespace {

// Rounding of a few 3x3 products of unit-size entries.
constexpr double kRoundingTol = 1e-12;
// asin/atan2 at pitch up to 1.4 rad amplify rounding by about 1/cos(pitch).
constexpr double kEulerRoundTripTol = 1e-9;
// Central finite differences with h = 1e-6: truncation ~h^2, rounding ~1e-16/h.
constexpr double kFiniteDiffTol = 1e-8;
// RK4 with 2500 steps is exact for this polynomial flow (A_c^3 = 0, constant
// input) up to accumulated rounding.
constexpr double kRk4Tol = 1e-10;
// The printed forms differ from the true ones by O(1) for the angles used.
constexpr double kMisprintGap = 1e-2;

const Mat3 kInertia = Eigen::Vector3d(0.07335, 0.25068, 0.25447).asDiagonal();

Vector13 rk4_integrate(const Matrix13& A, const InputMatrix& B, const Vector13& x0, const InputVector& u, double T,
                       int steps) {
  const auto f = [&](const Vector13& x) -> Vector13 { return A * x + B * u; };
  Vector13 x = x0;
  const double h = T / steps;
  for (int i = 0; i < steps; ++i) {
    const Vector13 k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

}  // namespace

TEST_CASE("MPC: R_y has the usual sin signs (eq. 2.49 is printed as R_y(-theta), ERRATA 4)", "[mpc][model]") {
  for (double theta : {0.3, -0.7, 1.2}) {
    const Mat3 expected = Eigen::AngleAxisd(theta, Vec3::UnitY()).toRotationMatrix();
    CHECK((rot_y(theta) - expected).cwiseAbs().maxCoeff() < kRoundingTol);
    Mat3 printed;  // eq. 2.49 as printed
    printed << std::cos(theta), 0, -std::sin(theta), 0, 1, 0, std::sin(theta), 0, std::cos(theta);
    CHECK((printed - expected).cwiseAbs().maxCoeff() > kMisprintGap);
  }
  // Positive pitch (nose down about +y) moves the body x axis downwards.
  CHECK(rot_y(0.2) * Vec3::UnitX() == Vec3(std::cos(0.2), 0, -std::sin(0.2)));
}

TEST_CASE("MPC: rotation_from_rpy is R_z R_y R_x and inverts", "[mpc][model]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.4, 1.4);
  for (int i = 0; i < 50; ++i) {
    const Vec3 rpy(u(rng), u(rng), 2 * u(rng));
    const Mat3 expected = (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
                           Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
                              .toRotationMatrix();
    CHECK((rotation_from_rpy(rpy) - expected).cwiseAbs().maxCoeff() < kRoundingTol);
    CHECK((rpy_from_rotation(expected) - rpy).cwiseAbs().maxCoeff() < kEulerRoundTripTol);
  }
}

TEST_CASE("MPC: World inverse inertia is R_z I_B^-1 R_z^T (eq. 2.59 prints I_W, ERRATA 5)", "[mpc][model]") {
  for (double yaw : {0.0, 0.4, -2.0}) {
    const Mat3 I_W = world_inertia(kInertia, yaw);
    const Mat3 I_W_inv = world_inertia_inverse(kInertia, yaw);
    CHECK((I_W * I_W_inv - Mat3::Identity()).cwiseAbs().maxCoeff() < kRoundingTol);
    // Eq. 2.59 as printed, with the body inertias in place of their inverses.
    const double Ixx = kInertia(0, 0), Iyy = kInertia(1, 1), Izz = kInertia(2, 2), s = std::sin(yaw);
    Mat3 printed;
    printed << Ixx - Ixx * s * s + Iyy * s * s, std::sin(2 * yaw) * (Ixx - Iyy) / 2, 0,
        std::sin(2 * yaw) * (Ixx - Iyy) / 2, Iyy + Ixx * s * s - Iyy * s * s, 0, 0, 0, Izz;
    CHECK((I_W * printed - Mat3::Identity()).cwiseAbs().maxCoeff() > kMisprintGap);
  }
  // The omega rows of B_c are Euler's equation for a yawed body: I_W omega' = r x f.
  const SrbModel model{21.94, kInertia};
  const Vec3 r(0.2, -0.13, -0.42), f(10, -5, 60);
  const double yaw = 0.8;
  const Mat3 R = rot_z(yaw);
  const Vec3 omega_dot = R * kInertia.inverse() * R.transpose() * r.cross(f);
  const auto B = continuous_B_foot(model, r, yaw);
  CHECK((B.middleRows<3>(kWx) * f - omega_dot).cwiseAbs().maxCoeff() < kRoundingTol);
  CHECK((B.middleRows<3>(kVx) * f - f / model.mass_kg).cwiseAbs().maxCoeff() < kRoundingTol);
}

TEST_CASE("MPC: Euler angle rates are R_z(yaw)^T omega at zero roll and pitch", "[mpc][model]") {
  // Appendix G prints R_z(yaw) instead of its transpose; this test tells them apart.
  const double h = 1e-6;
  for (double yaw : {0.0, 0.7, -2.5}) {
    const Vec3 omega_W(0.3, -0.5, 0.2);
    const Mat3 R0 = rotation_from_rpy(Vec3(0, 0, yaw));
    const auto rpy_at = [&](double t) {
      return rpy_from_rotation(Eigen::AngleAxisd(omega_W.norm() * t, omega_W.normalized()).toRotationMatrix() * R0);
    };
    const Vec3 rates = (rpy_at(h) - rpy_at(-h)) / (2 * h);
    const Matrix13 A = continuous_A(yaw);
    CHECK((A.block<3, 3>(kRoll, kWx) * omega_W - rates).cwiseAbs().maxCoeff() < kFiniteDiffTol);
    if (yaw != 0.0) CHECK((rot_z(yaw) * omega_W - rates).cwiseAbs().maxCoeff() > kMisprintGap);
  }
}

TEST_CASE("MPC: Exact discretisation agrees with a fine RK4 integration", "[mpc][model]") {
  const SrbModel model{21.94, kInertia};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    const double yaw = 3 * u(rng);
    PerLeg<Vec3> feet = testing::nominal_feet_W();
    for (Vec3& f : feet) f += 0.05 * Vec3(u(rng), u(rng), u(rng));
    const Matrix13 A = continuous_A(yaw);
    const InputMatrix B = continuous_B(model, feet, yaw);
    const Vector13 x0 = make_state(Vec3(0.1 * u(rng), 0.1 * u(rng), yaw), Vec3(u(rng), u(rng), 0.42),
                                   Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng)));
    InputVector uin;
    for (int i = 0; i < kInputDim; ++i) uin[i] = (i % 3 == 2 ? 60.0 : 0.0) + 10 * u(rng);
    for (double dt : {0.001, 0.025}) {
      const DiscreteSystem d = discretise(A, B, dt);
      const Vector13 expected = rk4_integrate(A, B, x0, uin, dt, 2500);
      CHECK((d.A_d * x0 + d.B_d * uin - expected).cwiseAbs().maxCoeff() < kRk4Tol);
      // The Gamma form gives the same input matrix.
      const DiscreteFlow flow = discretise_flow(A, dt);
      CHECK((flow.A_d - d.A_d).cwiseAbs().maxCoeff() < kRoundingTol);
      CHECK((flow.Gamma * B - d.B_d).cwiseAbs().maxCoeff() < kRoundingTol);
    }
  }
}

TEST_CASE("MPC: discretise_flow of the SRB model is the finite series I + A dt + A^2 dt^2 / 2, exactly", "[mpc][model]") {
  // The SRB model's A is nilpotent (A^3 = 0): its exponential is a finite
  // series, summed in closed form instead of a Pade approximant (which agrees
  // to rounding: the RK4 test above).
  for (double yaw : {0.0, 0.7, -2.9}) {
    for (double dt : {0.001, 0.025}) {
      const Matrix13 A = continuous_A(yaw) * dt;
      const Matrix13 A2 = A * A;
      const DiscreteFlow flow = discretise_flow(continuous_A(yaw), dt);
      CHECK(flow.A_d == Matrix13(Matrix13::Identity() + A + A2 / 2.0));
      CHECK(flow.Gamma == Matrix13(dt * (Matrix13::Identity() + 0.5 * A) + dt * A2 / 6.0));
    }
  }
}

TEST_CASE("MPC: discretise_flow of an A that is not nilpotent is the matrix exponential", "[mpc][model]") {
  Matrix13 A = continuous_A(0.4);
  A(kVx, kVx) = -3.0;  // drag: no power of A vanishes
  const double dt = 0.025;
  const InputMatrix B = InputMatrix::Identity();  // picks Gamma's first kInputDim columns
  const DiscreteSystem d = discretise(A, B, dt);
  const DiscreteFlow flow = discretise_flow(A, dt);
  CHECK((flow.A_d - d.A_d).cwiseAbs().maxCoeff() < kRoundingTol);
  CHECK((flow.Gamma.leftCols<kInputDim>() - d.B_d).cwiseAbs().maxCoeff() < kRoundingTol);
}

TEST_CASE("MPC: State packing and gravity state", "[mpc][model]") {
  BaseState base;
  base.p_W = Vec3(1, 2, 0.4);
  base.R_WB = Quat(rotation_from_rpy(Vec3(0.1, -0.2, 0.3)));
  base.omega_W = Vec3(0.5, 0.6, 0.7);
  base.v_W = Vec3(-1, -2, -3);
  const Vector13 x = state_from_base(base);
  CHECK((x.segment<3>(kRoll) - Vec3(0.1, -0.2, 0.3)).cwiseAbs().maxCoeff() < kEulerRoundTripTol);
  CHECK(x.segment<3>(kPx) == base.p_W);
  CHECK(x.segment<3>(kWx) == base.omega_W);
  CHECK(x.segment<3>(kVx) == base.v_W);
  CHECK(x[kGravityState] == -kGravity);
  // Free fall: v_z' = -g.
  const Vector13 xdot = continuous_A(0.3) * x;
  CHECK(xdot[kVz] == -kGravity);
}
