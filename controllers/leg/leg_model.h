// One leg with a fixed hip: kinematics and Lagrangian dynamics behind one interface.
//
// Frame 0 is the leg's hip frame: for the Laikago, body axes with the origin
// at the abduction joint (`_H`); for the thesis leg, the thesis's frame 0.
// Joint order: abduction, hip pitch, knee. The base's motion is ignored (the
// hip frame is treated as inertial, as in the thesis). SI units throughout.
//
// Dynamics: M(q) q'' + C(q, q') q' + G(q) = tau, with C built from the
// Christoffel symbols of M, so M' - 2C is skew-symmetric.
#pragma once

#include <stdexcept>
#include <string>

#include <Eigen/LU>

#include "core/types.h"

namespace quadsim {

// Which of the two inverse-kinematics solutions. Defined geometrically, the
// same for every leg: looking at the leg's sagittal plane (the plane of thigh
// and calf, after abduction), with the foot below the hip,
//   kBackward: the knee lies behind (-x side of) the line hip-pitch joint -> foot,
//   kForward:  the knee lies in front of it.
// Thesis leg: kBackward <=> q3 in (0, pi). Laikago (all four legs): kBackward
// <=> q3 in (-2.63, 0.51) rad, which holds the whole joint range [-2.164, 0].
enum class KneeBranch { kBackward, kForward };

// Thrown by inverse_kinematics for a target the leg cannot reach. The message
// names the target and the reach.
class UnreachableError : public std::runtime_error {
 public:
  explicit UnreachableError(const std::string& what) : std::runtime_error(what) {}
};

struct LegDynamics {
  Mat3 M;  // mass matrix, kg m^2
  Mat3 C;  // Coriolis/centrifugal matrix, C q' in N m
  Vec3 G;  // gravity torque, N m
};

// A swing law's inputs at one (q, q'): the dynamics with the foot Jacobian and its
// rate. The law needs C only as C q', which costs a tenth of C.
struct LegTerms {
  Mat3 M;      // mass matrix, kg m^2
  Vec3 C_qd;   // C(q, q') q', N m
  Vec3 G;      // gravity torque, N m
  Mat3 J;      // foot Jacobian, m/rad
  Mat3 J_dot;  // dJ/dt along q', m/s per rad
};

// Joint rates and accelerations of a foot reference (see joint_rates_and_accelerations).
struct JointRates {
  Vec3 qd;   // rad/s
  Vec3 qdd;  // rad/s^2
};

// Gravity as the thesis uses it: -z of frame 0, m/s^2.
inline const Vec3 kThesisGravity_0{0.0, 0.0, -kGravity};

class LegModel {
 public:
  virtual ~LegModel() = default;

  // Foot point (toe sphere centre for the Laikago) in frame 0, m.
  virtual Vec3 foot_position(const Vec3& q) const = 0;
  // Hip-pitch and knee joint positions in frame 0, m.
  virtual Vec3 hip_pitch_position(const Vec3& q) const = 0;
  virtual Vec3 knee_position(const Vec3& q) const = 0;
  // J = d foot_position / d q, m/rad.
  virtual Mat3 jacobian(const Vec3& q) const = 0;
  // dJ/dt along q' (rad/s), exact.
  virtual Mat3 jacobian_dot(const Vec3& q, const Vec3& qd) const = 0;
  // The branch the configuration q is on (see KneeBranch).
  virtual KneeBranch knee_branch(const Vec3& q) const = 0;
  // Closed-form inverse of foot_position on the given knee branch; the solution
  // keeps the foot below the abduction axis and returns angles in (-pi, pi].
  // Throws UnreachableError for a target out of reach.
  virtual Vec3 inverse_kinematics(const Vec3& p_0, KneeBranch branch) const = 0;

  virtual Mat3 mass_matrix(const Vec3& q) const = 0;
  virtual Mat3 coriolis(const Vec3& q, const Vec3& qd) const = 0;
  // G = dU/dq for the gravity vector g_0 (m/s^2) expressed in frame 0.
  virtual Vec3 gravity_torque(const Vec3& q, const Vec3& g_0) const = 0;
  // U = -sum_i m_i g_0 . c_i(q), J; zero when every centre of mass is at the origin.
  virtual double potential_energy(const Vec3& q, const Vec3& g_0) const = 0;

  // 1/2 q'^T M q', J.
  double kinetic_energy(const Vec3& q, const Vec3& qd) const;
  LegDynamics dynamics(const Vec3& q, const Vec3& qd, const Vec3& g_0) const;
  // dynamics (C q' for C), jacobian and jacobian_dot at once, the same numbers
  // (C q' to rounding); a leg may override it to share its kinematics between them.
  virtual LegTerms terms(const Vec3& q, const Vec3& qd, const Vec3& g_0) const;
  // q'' = M^-1 (tau - C q' - G), rad/s^2.
  Vec3 forward_dynamics(const Vec3& q, const Vec3& qd, const Vec3& tau, const Vec3& g_0) const;
  // tau = M q'' + C q' + G, N m.
  Vec3 inverse_dynamics(const Vec3& q, const Vec3& qd, const Vec3& qdd, const Vec3& g_0) const;

  // Exact time derivatives of an inverse-kinematics reference: q' = J^-1 v and
  // q'' = J^-1 (a - J' q') for a foot velocity v (m/s) and acceleration a
  // (m/s^2). Throws std::domain_error at a kinematic singularity.
  Vec3 joint_rates_from_foot_velocity(const Vec3& q, const Vec3& v_0) const;
  Vec3 joint_accelerations(const Vec3& q, const Vec3& qd, const Vec3& a_0) const;
  // Both, with one Jacobian and one factorisation: the same numbers as the two calls
  // (joint_rates_from); a leg may override it to share its kinematics between J and J'.
  virtual JointRates joint_rates_and_accelerations(const Vec3& q, const Vec3& v_0, const Vec3& a_0) const;
};

// J's factorisation at q; throws std::domain_error when J is singular.
Eigen::PartialPivLU<Mat3> factor_leg_jacobian(const Mat3& J, const Vec3& q);

// joint_rates_and_accelerations from J at q and `jacobian_dot(qd)`, J' at q along qd.
template <class JacobianDot>
JointRates joint_rates_from(const Mat3& J, const Vec3& q, const Vec3& v_0, const Vec3& a_0,
                            const JacobianDot& jacobian_dot) {
  const Eigen::PartialPivLU<Mat3> lu = factor_leg_jacobian(J, q);
  JointRates out;
  out.qd = lu.solve(v_0);
  out.qdd = lu.solve(a_0 - jacobian_dot(out.qd) * out.qd);
  return out;
}

}  // namespace quadsim
