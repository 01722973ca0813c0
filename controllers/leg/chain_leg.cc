#include "controllers/leg/chain_leg.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/rotation.h"

namespace quadsim {

namespace {

// Reach tests allow this much rounding in cos(knee angle) at full extension or fold.
constexpr double kCosKneeSlack = 1e-12;
// Inertia tensors may be asymmetric by this much (kg m^2) from rounding in a file.
constexpr double kInertiaSymmetrySlack = 1e-12;

std::string format(const Vec3& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

void check_sign(double sign, const char* field) {
  if (sign != 1.0 && sign != -1.0) {
    std::ostringstream msg;
    msg << "LegChainParams." << field << " = " << sign << " must be +1 or -1";
    throw std::invalid_argument(msg.str());
  }
}

void check_body(const RigidBody& body, const char* field) {
  std::ostringstream msg;
  msg << "LegChainParams." << field;
  if (!(body.mass > 0.0)) {
    msg << ".mass = " << body.mass << " kg must be > 0";
    throw std::invalid_argument(msg.str());
  }
  const bool symmetric = (body.inertia - body.inertia.transpose()).cwiseAbs().maxCoeff() <= kInertiaSymmetrySlack;
  const double min_eigenvalue = Eigen::SelfAdjointEigenSolver<Mat3>(body.inertia).eigenvalues().minCoeff();
  if (!symmetric || !(min_eigenvalue >= 0.0)) {
    msg << ".inertia (rows " << format(body.inertia.row(0)) << " " << format(body.inertia.row(1)) << " "
        << format(body.inertia.row(2)) << ") kg m^2 must be symmetric positive semi-definite";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace


ChainLeg::ChainLeg(const LegChainParams& params, std::string name)
    : params_(params), name_(std::move(name)) {
  check_sign(params_.abduction_axis_sign, "abduction_axis_sign");
  check_sign(params_.hip_pitch_axis_sign, "hip_pitch_axis_sign");
  check_sign(params_.knee_axis_sign, "knee_axis_sign");
  check_body(params_.hip_motor, "hip_motor");
  check_body(params_.upper_leg, "upper_leg");
  check_body(params_.lower_leg, "lower_leg");

  chain_.joint_origin = {Vec3::Zero(), params_.p_hip_to_pitch, params_.p_pitch_to_knee};
  chain_.joint_axis = {params_.abduction_axis_sign * Vec3::UnitX(), params_.hip_pitch_axis_sign * Vec3::UnitY(),
                       params_.knee_axis_sign * Vec3::UnitY()};
  chain_.foot = params_.p_knee_to_toe;
  chain_.links = {params_.hip_motor, params_.upper_leg, params_.lower_leg};

  const Vec3& k = params_.p_pitch_to_knee;
  const Vec3& t = params_.p_knee_to_toe;
  thigh_length_ = std::hypot(k.x(), k.z());
  thigh_angle_ = std::atan2(k.z(), k.x());
  calf_length_ = std::hypot(t.x(), t.z());
  calf_angle_ = std::atan2(t.z(), t.x());
  lateral_offset_ = params_.p_hip_to_pitch.y() + k.y() + t.y();
}

Vec3 ChainLeg::foot_position(const Vec3& q) const { return chain_frames(chain_, q).foot; }
Vec3 ChainLeg::hip_pitch_position(const Vec3& q) const { return chain_frames(chain_, q).o[1]; }
Vec3 ChainLeg::knee_position(const Vec3& q) const { return chain_frames(chain_, q).o[2]; }
Mat3 ChainLeg::jacobian(const Vec3& q) const { return chain_foot_jacobian(chain_frames(chain_, q)); }
Mat3 ChainLeg::jacobian_dot(const Vec3& q, const Vec3& qd) const {
  return chain_foot_jacobian_dot(chain_frames(chain_, q), qd);
}

JointRates ChainLeg::joint_rates_and_accelerations(const Vec3& q, const Vec3& v_0, const Vec3& a_0) const {
  // The swing reference's rates at every swing step: LegModel's would evaluate the frames twice.
  const ChainFrames f = chain_frames(chain_, q);
  return joint_rates_from(chain_foot_jacobian(f), q, v_0, a_0,
                          [&](const Vec3& qd) { return chain_foot_jacobian_dot(f, qd); });
}

double ChainLeg::knee_relative_angle(double q3) const {
  // A rotation by theta about +y turns the (x, z)-plane angle atan2(z, x) by -theta.
  return calf_angle_ - params_.knee_axis_sign * q3 - thigh_angle_;
}

KneeBranch ChainLeg::knee_branch(const Vec3& q) const {
  // ((foot - pitch) x (knee - pitch)) . y_1 = |thigh| |calf| sin(psi) in the hip-motor frame.
  return std::sin(knee_relative_angle(q[2])) >= 0.0 ? KneeBranch::kBackward : KneeBranch::kForward;
}

Vec3 ChainLeg::inverse_kinematics(const Vec3& p_H, KneeBranch branch) const {
  // Abduction: in the hip-motor frame the foot is at (x, w, z1) with the fixed
  // lateral offset w; take z1 <= 0 (foot below the abduction axis).
  const double w = lateral_offset_;
  const double radial2 = p_H.y() * p_H.y() + p_H.z() * p_H.z();
  if (radial2 < w * w) {
    std::ostringstream msg;
    msg << name_ << ": target p_H = " << format(p_H) << " m is out of reach: it is " << std::sqrt(radial2)
        << " m from the abduction axis, closer than the lateral offset " << std::abs(w) << " m";
    throw UnreachableError(msg.str());
  }
  const double z1 = -std::sqrt(radial2 - w * w);
  const double phi = std::atan2(p_H.z(), p_H.y()) - std::atan2(z1, w);  // rotation about +x
  const double q1 = params_.abduction_axis_sign * phi;

  // Sagittal plane of the hip-motor frame: a two-link arm from the hip-pitch joint.
  const Vec3& o2 = params_.p_hip_to_pitch;
  const double ux = p_H.x() - o2.x();
  const double uz = z1 - o2.z();
  const double a = thigh_length_, b = calf_length_;
  const double r2 = ux * ux + uz * uz;
  const double cos_psi = (r2 - a * a - b * b) / (2.0 * a * b);
  if (std::abs(cos_psi) > 1.0 + kCosKneeSlack) {
    std::ostringstream msg;
    msg << name_ << ": target p_H = " << format(p_H) << " m is out of reach: it is " << std::sqrt(r2)
        << " m from the hip-pitch joint in the leg plane, reach is [" << std::abs(a - b) << ", " << a + b << "] m";
    throw UnreachableError(msg.str());
  }
  const double psi_abs = std::acos(std::clamp(cos_psi, -1.0, 1.0));
  const double psi = branch == KneeBranch::kBackward ? psi_abs : -psi_abs;
  const double q3 = params_.knee_axis_sign * (calf_angle_ - thigh_angle_ - psi);
  // Pitch -> toe before the hip-pitch rotation, then the rotation that aligns it with the target.
  const double vx = a * std::cos(thigh_angle_) + b * std::cos(thigh_angle_ + psi);
  const double vz = a * std::sin(thigh_angle_) + b * std::sin(thigh_angle_ + psi);
  const double q2 = params_.hip_pitch_axis_sign * (std::atan2(vz, vx) - std::atan2(uz, ux));
  return {wrap_angle(q1), wrap_angle(q2), wrap_angle(q3)};
}

Mat3 ChainLeg::mass_matrix(const Vec3& q) const { return chain_mass_matrix(chain_, chain_frames(chain_, q)); }

Mat3 ChainLeg::coriolis(const Vec3& q, const Vec3& qd) const {
  return christoffel_coriolis(chain_mass_matrix_derivatives(chain_, chain_frames(chain_, q)), qd);
}

Vec3 ChainLeg::gravity_torque(const Vec3& q, const Vec3& g_H) const {
  return chain_gravity_torque(chain_, chain_frames(chain_, q), g_H);
}

LegTerms ChainLeg::terms(const Vec3& q, const Vec3& qd, const Vec3& g_H) const {
  const ChainFrames f = chain_frames(chain_, q);
  return {chain_mass_matrix(chain_, f), chain_coriolis_torque(chain_, f, qd), chain_gravity_torque(chain_, f, g_H),
          chain_foot_jacobian(f), chain_foot_jacobian_dot(f, qd)};
}

Mat3 ChainLeg::jacobian_and_gravity_torque(const Vec3& q, const Vec3& g_H, Vec3* G) const {
  const ChainFrames f = chain_frames(chain_, q);
  *G = chain_gravity_torque(chain_, f, g_H);
  return chain_foot_jacobian(f);
}

ChainCom ChainLeg::center_of_mass(const Vec3& q) const { return chain_com(chain_, chain_frames(chain_, q)); }

double ChainLeg::potential_energy(const Vec3& q, const Vec3& g_H) const {
  return chain_potential_energy(chain_, chain_frames(chain_, q), g_H);
}

}  // namespace quadsim
