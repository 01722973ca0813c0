// Single-rigid-body (SRB) model of the convex MPC (thesis Sects. 2.6-2.8).
//
// State x (13): [roll, pitch, yaw, p_W (3), omega_W (3), v_W (3), g], where
// g is a constant "gravity state" holding the world z acceleration of
// gravity (-kGravity, m/s^2) so that the affine gravity term becomes linear.
// Input u (12): the ground reaction force ON the robot at each foot, world
// axes, N, stacked in leg order FR, FL, RR, RL.
//
// Continuous model, linearised about the current yaw psi (eq. 2.56):
//   d/dt [Theta; p; omega; v; g] = A_c(psi) x + B_c(r_1..r_4, psi) u
//   Theta' = R_z(psi)^T omega              (eq. 2.54; small roll and pitch)
//   p'     = v
//   omega' = I_W^-1 sum_i r_i x f_i,  I_W^-1 = R_z(psi) I_B^-1 R_z(psi)^T
//            (the inverse; eq. 2.59 prints I_W itself, ERRATA item 5)
//   v'     = sum_i f_i / m + [0, 0, g]
// r_i is the foot position relative to the COM, world axes, m.
#pragma once

#include <Eigen/Core>

#include "core/rotation.h"
#include "core/types.h"

namespace quadsim::mpc {

inline constexpr int kStateDim = 13;
inline constexpr int kForceDim = 3;
inline constexpr int kInputDim = kForceDim * static_cast<int>(kNumLegs);

// Named indices into the SRB state.
enum StateIndex : int {
  kRoll = 0, kPitch = 1, kYaw = 2,
  kPx = 3, kPy = 4, kPz = 5,
  kWx = 6, kWy = 7, kWz = 8,
  kVx = 9, kVy = 10, kVz = 11,
  kGravityState = 12,
};
// Value of the gravity state: world z acceleration of gravity, m/s^2.
inline constexpr double kGravityStateValue = -kGravity;

using Vector13 = Eigen::Matrix<double, kStateDim, 1>;
using Matrix13 = Eigen::Matrix<double, kStateDim, kStateDim>;
using InputMatrix = Eigen::Matrix<double, kStateDim, kInputDim>;
using InputVector = Eigen::Matrix<double, kInputDim, 1>;

// Elementary rotations (right-handed, active): R_y(t) = [c 0 s; 0 1 0; -s 0 c].
// Eq. 2.49 prints R_y with the sin signs swapped (ERRATA item 4).
Mat3 rot_x(double angle_rad);
Mat3 rot_y(double angle_rad);
Mat3 rot_z(double angle_rad);
// R_WB = R_z(yaw) R_y(pitch) R_x(roll) (eq. 2.51) and back: the project's one
// Z-Y-X conversion (core/rotation.h).
using quadsim::rotation_from_rpy;
using quadsim::rpy_from_rotation;
// Skew matrix [r]x such that [r]x f = r x f (eq. 2.60).
Mat3 skew(const Vec3& r);

// Yaw-linearised world inertia R_z I_B R_z^T (eq. 2.55) and its inverse.
Mat3 world_inertia(const Mat3& inertia_B, double yaw_rad);
Mat3 world_inertia_inverse(const Mat3& inertia_B, double yaw_rad);

struct SrbModel {
  double mass_kg = 0.0;
  Mat3 inertia_B = Mat3::Identity();  // about the COM, body axes, kg m^2
};

// Packs a state from its parts; the gravity state is set to kGravityStateValue.
Vector13 make_state(const Vec3& rpy, const Vec3& p_W, const Vec3& omega_W, const Vec3& v_W);
// The SRB state of a floating base (orientation converted to ZYX Euler angles).
Vector13 state_from_base(const BaseState& base);

Matrix13 continuous_A(double yaw_rad);
InputMatrix continuous_B(const SrbModel& model, const PerLeg<Vec3>& r_foot_W, double yaw_rad);
// The 13x3 block of B_c for one foot at r_W.
Eigen::Matrix<double, kStateDim, kForceDim> continuous_B_foot(const SrbModel& model, const Vec3& r_W,
                                                             double yaw_rad);

// Zero-order-hold discretisation, exact: exp([A B; 0 0] dt) = [A_d B_d; 0 I].
struct DiscreteSystem {
  Matrix13 A_d;
  InputMatrix B_d;
};
DiscreteSystem discretise(const Matrix13& A_c, const InputMatrix& B_c, double dt_s);

// The same for many input matrices at once: exp([A I; 0 0] dt) = [A_d Gamma; 0 I]
// with Gamma = int_0^dt exp(A s) ds, so that B_d = Gamma B_c for any B_c
// held constant over the step. For a nilpotent A of low order (the SRB
// model's A^3 = 0) the exponential series is summed in closed form.
struct DiscreteFlow {
  Matrix13 A_d;
  Matrix13 Gamma;
};
DiscreteFlow discretise_flow(const Matrix13& A_c, double dt_s);

}  // namespace quadsim::mpc
