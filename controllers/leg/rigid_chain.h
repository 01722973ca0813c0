// Exact kinematics and Lagrangian dynamics of a fixed-base chain of three
// revolute joints, the general formulation both leg models are checked against.
//
// Frames: every link frame is parallel to frame 0 at q = 0 (no rotated joint
// origins). Joint j sits at `joint_origin[j]` in the frame of link j-1 (link -1
// is frame 0) and turns about the unit axis `joint_axis[j]` of that frame; link
// j's frame then sits at joint j and is rotated by R_j = R_{j-1} exp([a_j] q_j).
// The foot point is `foot` in the frame of link 2. SI units.
//
// The dynamics keeps the full rigid-body energy, T = sum_i 1/2 m_i |c_i'|^2 +
// 1/2 w_i^T (R_i I_i R_i^T) w_i, so it is exact for any inertia tensor:
//   M     = sum_i m_i Jv_i^T Jv_i + Jw_i^T W_i Jw_i          (W_i = R_i I_i R_i^T)
//   dM/dq_k from the analytic derivatives of Jv_i, Jw_i and W_i (no differencing)
//   C_kj  = sum_i 1/2 (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k) q'_i  (Christoffel)
//   G     = -sum_i m_i Jv_i^T g                                 (= dU/dq)
#pragma once

#include <array>

#include "core/leg_chain.h"  // RigidBody, combine()
#include "core/types.h"

namespace quadsim {

inline constexpr std::size_t kChainJoints = 3;

struct ChainGeometry {
  std::array<Vec3, kChainJoints> joint_origin;  // m, in the parent link's frame
  std::array<Vec3, kChainJoints> joint_axis;    // unit, in the parent link's frame
  Vec3 foot = Vec3::Zero();                     // m, in the last link's frame
  std::array<RigidBody, kChainJoints> links;    // link j is moved by joints 0..j
};

// Poses of a chain at one configuration, all in frame 0.
struct ChainFrames {
  std::array<Mat3, kChainJoints> R;   // link orientations
  std::array<Vec3, kChainJoints> o;   // joint positions (origins of the link frames), m
  std::array<Vec3, kChainJoints> z;   // joint axes, unit
  std::array<Vec3, kChainJoints> c;   // link centres of mass, m
  Vec3 foot = Vec3::Zero();           // foot point, m
};

ChainFrames chain_frames(const ChainGeometry& geometry, const Vec3& q);

// Foot point kinematics: J = d p_foot / d q and its time derivative.
Mat3 chain_foot_jacobian(const ChainFrames& frames);
Mat3 chain_foot_jacobian_dot(const ChainFrames& frames, const Vec3& qd);

Mat3 chain_mass_matrix(const ChainGeometry& geometry, const ChainFrames& frames);
// dM/dq_k for k = 0..2, exact.
std::array<Mat3, kChainJoints> chain_mass_matrix_derivatives(const ChainGeometry& geometry,
                                                             const ChainFrames& frames);
// C with C_kj = sum_i Gamma_kji q'_i from the given dM/dq_i; M' - 2C is then skew.
Mat3 christoffel_coriolis(const std::array<Mat3, kChainJoints>& dM_dq, const Vec3& qd);
// C(q, q') q', N m, without C: the recursive Newton-Euler torques at q'' = 0 with
// no gravity (the same product as christoffel_coriolis(...) * q' to rounding, about a
// tenth of the work of dM/dq).
Vec3 chain_coriolis_torque(const ChainGeometry& geometry, const ChainFrames& frames, const Vec3& qd);

// Gravity g_0 (m/s^2, frame 0): G = dU/dq and U = -sum m_i g_0 . c_i (zero at the origin).
// The chain's mass, its centre of mass in frame 0 and that point's Jacobian
// (c' = J q'), exact: the mass-weighted sum of the links'.
struct ChainCom {
  double mass_kg = 0.0;
  Vec3 c = Vec3::Zero();  // m, frame 0
  Mat3 J = Mat3::Zero();  // m/rad
};
ChainCom chain_com(const ChainGeometry& geometry, const ChainFrames& frames);

Vec3 chain_gravity_torque(const ChainGeometry& geometry, const ChainFrames& frames, const Vec3& g_0);
double chain_potential_energy(const ChainGeometry& geometry, const ChainFrames& frames, const Vec3& g_0);

// Rotation by angle about a unit axis.
Mat3 axis_rotation(const Vec3& axis, double angle);
// [v]x, so that skew(a) b = a x b.
Mat3 skew(const Vec3& v);

}  // namespace quadsim
