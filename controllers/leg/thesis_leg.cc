#include "controllers/leg/thesis_leg.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/rotation.h"

namespace quadsim {

namespace {

// Reach tests allow this much rounding in cos(q3) at full extension or full fold.
constexpr double kCosKneeSlack = 1e-12;

// A point a distance l1 down the hip link, then l2 along the thigh and l3 along
// the calf: eq. 2.16 with (L1, L2, L3) -> (l1, l2, l3). Gives the foot
// (L1, L2, L3) and the centres of mass of eqs. 2.26-2.28 (L1/2, 0, 0),
// (L1, L2/2, 0) and (L1, L2, L3/2).
struct ChainPoint {
  double l1, l2, l3;
};

struct Trig {
  double s1, c1, s2, c2, s23, c23;
  explicit Trig(const Vec3& q)
      : s1(std::sin(q[0])), c1(std::cos(q[0])), s2(std::sin(q[1])), c2(std::cos(q[1])),
        s23(std::sin(q[1] + q[2])), c23(std::cos(q[1] + q[2])) {}
};

Vec3 point_position(const ChainPoint& p, const Trig& t) {
  const double h = p.l1 + p.l2 * t.c2 + p.l3 * t.c23;  // distance from the abduction axis
  return {p.l2 * t.s2 + p.l3 * t.s23, t.s1 * h, -t.c1 * h};
}

// d point / d q; for the foot this is eq. 2.19 with entry (3,2) corrected (ERRATA 2).
Mat3 point_jacobian(const ChainPoint& p, const Trig& t) {
  const double h = p.l1 + p.l2 * t.c2 + p.l3 * t.c23;
  const double e = p.l2 * t.s2 + p.l3 * t.s23;  // = Px
  Mat3 J;
  J << 0.0, p.l2 * t.c2 + p.l3 * t.c23, p.l3 * t.c23,
       t.c1 * h, -t.s1 * e, -t.s1 * p.l3 * t.s23,
       t.s1 * h, t.c1 * e, t.c1 * p.l3 * t.s23;
  return J;
}

// Time derivative of point_jacobian along q'.
Mat3 point_jacobian_dot(const ChainPoint& p, const Trig& t, const Vec3& qd) {
  const double q23d = qd[1] + qd[2];
  const double h = p.l1 + p.l2 * t.c2 + p.l3 * t.c23;
  const double e = p.l2 * t.s2 + p.l3 * t.s23;
  const double hd = -(p.l2 * t.s2 * qd[1] + p.l3 * t.s23 * q23d);
  const double ed = p.l2 * t.c2 * qd[1] + p.l3 * t.c23 * q23d;
  const double s1d = t.c1 * qd[0];
  const double c1d = -t.s1 * qd[0];
  Mat3 Jd;
  Jd << 0.0, hd, -p.l3 * t.s23 * q23d,
        c1d * h + t.c1 * hd, -(s1d * e + t.s1 * ed), -p.l3 * (s1d * t.s23 + t.s1 * t.c23 * q23d),
        s1d * h + t.s1 * hd, c1d * e + t.c1 * ed, p.l3 * (c1d * t.s23 + t.c1 * t.c23 * q23d);
  return Jd;
}

void require_positive(double value, const char* name) {
  if (!(value > 0.0)) {
    std::ostringstream msg;
    msg << "ThesisLegParams." << name << " = " << value << " must be > 0";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

ThesisLegParams thesis_leg_params_isotropic(ThesisDynamicsModel model) {
  ThesisLegParams p;
  p.inertia_diag = {Vec3::Constant(p.m1 * p.L1 * p.L1 / 12.0), Vec3::Constant(p.m2 * p.L2 * p.L2 / 12.0),
                    Vec3::Constant(p.m3 * p.L3 * p.L3 / 12.0)};
  p.model = model;
  return p;
}

ThesisLegParams thesis_leg_params_rod(ThesisDynamicsModel model) {
  ThesisLegParams p = thesis_leg_params_isotropic(model);
  for (Vec3& I : p.inertia_diag) I.z() = 0.0;
  return p;
}

ThesisLeg::ThesisLeg(const ThesisLegParams& params) : params_(params) {
  const ThesisLegParams& p = params_;
  require_positive(p.L1, "L1");
  require_positive(p.L2, "L2");
  require_positive(p.L3, "L3");
  require_positive(p.m1, "m1");
  require_positive(p.m2, "m2");
  require_positive(p.m3, "m3");
  for (std::size_t i = 0; i < 3; ++i) {
    if (!(p.inertia_diag[i].minCoeff() >= 0.0)) {
      std::ostringstream msg;
      msg << "ThesisLegParams.inertia_diag[" << i << "] = (" << p.inertia_diag[i].transpose()
          << ") kg m^2 must be >= 0";
      throw std::invalid_argument(msg.str());
    }
  }
  // The same leg as a general chain: joint 1 about +x0, joints 2-3 about -y, links along -z.
  const Vec3 kMinusY(0.0, -1.0, 0.0);
  chain_.joint_origin = {Vec3::Zero(), Vec3(0.0, 0.0, -p.L1), Vec3(0.0, 0.0, -p.L2)};
  chain_.joint_axis = {Vec3::UnitX(), kMinusY, kMinusY};
  chain_.foot = Vec3(0.0, 0.0, -p.L3);
  const std::array<double, 3> lengths = {p.L1, p.L2, p.L3};
  const std::array<double, 3> masses = {p.m1, p.m2, p.m3};
  for (std::size_t i = 0; i < 3; ++i) {
    chain_.links[i].mass = masses[i];
    chain_.links[i].com = Vec3(0.0, 0.0, -lengths[i] / 2.0);  // eqs. 2.26-2.28
    chain_.links[i].inertia = p.inertia_diag[i].asDiagonal();
  }
}

Vec3 ThesisLeg::foot_position(const Vec3& q) const {
  return point_position({params_.L1, params_.L2, params_.L3}, Trig(q));
}

Vec3 ThesisLeg::hip_pitch_position(const Vec3& q) const {
  return point_position({params_.L1, 0.0, 0.0}, Trig(q));
}

Vec3 ThesisLeg::knee_position(const Vec3& q) const {
  return point_position({params_.L1, params_.L2, 0.0}, Trig(q));
}

Mat3 ThesisLeg::jacobian(const Vec3& q) const {
  return point_jacobian({params_.L1, params_.L2, params_.L3}, Trig(q));
}

Mat3 ThesisLeg::jacobian_dot(const Vec3& q, const Vec3& qd) const {
  return point_jacobian_dot({params_.L1, params_.L2, params_.L3}, Trig(q), qd);
}

KneeBranch ThesisLeg::knee_branch(const Vec3& q) const {
  // ((foot - hip pitch) x (knee - hip pitch)) . (R1 y0) = L2 L3 s3: positive when the knee trails.
  return std::sin(q[2]) >= 0.0 ? KneeBranch::kBackward : KneeBranch::kForward;
}

Vec3 ThesisLeg::inverse_kinematics(const Vec3& p_0, KneeBranch branch) const {
  const double L1 = params_.L1, L2 = params_.L2, L3 = params_.L3;
  // Abduction: Py / -Pz = s1 / c1 with the foot below the abduction axis (h + L1 > 0).
  const double radial = std::hypot(p_0.y(), p_0.z());
  const double q1 = radial > 0.0 ? std::atan2(p_0.y(), -p_0.z()) : 0.0;
  // In the leg plane: Px = L2 s2 + L3 s23 and h = L2 c2 + L3 c23, a planar two-link arm.
  const double h = radial - L1;
  const double r2 = p_0.x() * p_0.x() + h * h;
  const double c3 = (r2 - L2 * L2 - L3 * L3) / (2.0 * L2 * L3);
  if (std::abs(c3) > 1.0 + kCosKneeSlack) {
    std::ostringstream msg;
    msg << "ThesisLeg: target p_0 = (" << p_0.x() << ", " << p_0.y() << ", " << p_0.z()
        << ") m is out of reach: it is " << std::sqrt(r2) << " m from the hip-pitch joint, reach is ["
        << std::abs(L2 - L3) << ", " << L2 + L3 << "] m";
    throw UnreachableError(msg.str());
  }
  const double q3_abs = std::acos(std::clamp(c3, -1.0, 1.0));
  const double q3 = branch == KneeBranch::kBackward ? q3_abs : -q3_abs;
  const double q2 = std::atan2(p_0.x(), h) - std::atan2(L3 * std::sin(q3), L2 + L3 * std::cos(q3));
  return {wrap_angle(q1), wrap_angle(q2), q3};
}

Mat3 ThesisLeg::mass_matrix(const Vec3& q) const {
  if (params_.model == ThesisDynamicsModel::kAppendix) return thesis::appendix_d_mass_matrix(params_, q);
  return chain_mass_matrix(chain_, chain_frames(chain_, q));
}

Mat3 ThesisLeg::coriolis(const Vec3& q, const Vec3& qd) const {
  if (params_.model == ThesisDynamicsModel::kAppendix) return thesis::appendix_e_coriolis(params_, q, qd);
  return christoffel_coriolis(chain_mass_matrix_derivatives(chain_, chain_frames(chain_, q)), qd);
}

Vec3 ThesisLeg::gravity_torque(const Vec3& q, const Vec3& g_0) const {
  // Eq. 2.41 with U of eq. 2.37, for any gravity direction: G = -sum_i m_i (d r_ic / dq)^T g.
  // For g_0 = (0, 0, -g) this is Appendix F; both dynamics models share it.
  const ThesisLegParams& p = params_;
  const Trig t(q);
  return -(p.m1 * point_jacobian({p.L1 / 2.0, 0.0, 0.0}, t).transpose() +
           p.m2 * point_jacobian({p.L1, p.L2 / 2.0, 0.0}, t).transpose() +
           p.m3 * point_jacobian({p.L1, p.L2, p.L3 / 2.0}, t).transpose()) * g_0;
}

double ThesisLeg::potential_energy(const Vec3& q, const Vec3& g_0) const {
  const ThesisLegParams& p = params_;
  const Trig t(q);
  return -g_0.dot(p.m1 * point_position({p.L1 / 2.0, 0.0, 0.0}, t) +
                  p.m2 * point_position({p.L1, p.L2 / 2.0, 0.0}, t) +
                  p.m3 * point_position({p.L1, p.L2, p.L3 / 2.0}, t));
}

namespace thesis {

Mat3 appendix_d_mass_matrix(const ThesisLegParams& p, const Vec3& q) {
  const double L1 = p.L1, L2 = p.L2, L3 = p.L3, m1 = p.m1, m2 = p.m2, m3 = p.m3;
  const double Ixx1 = p.inertia_diag[0].x(), Ixx2 = p.inertia_diag[1].x(), Ixx3 = p.inertia_diag[2].x();
  const double Iyy2 = p.inertia_diag[1].y(), Iyy3 = p.inertia_diag[2].y();
  const double t2 = q[1], t3 = q[2];
  Mat3 M = Mat3::Zero();  // m12 = m13 = m21 = m31 = 0
  // m11
  M(0, 0) = Ixx1 + Ixx2 + Ixx3 + (L1 * L1 * m1) / 4 + L1 * L1 * m2 + L1 * L1 * m3 + (L2 * L2 * m2) / 8 +
            (L2 * L2 * m3) / 2 + (L3 * L3 * m3) / 8 + (L2 * L2 * m2 * std::cos(2 * t2)) / 8 +
            (L2 * L2 * m3 * std::cos(2 * t2)) / 2 + (L3 * L3 * m3 * std::cos(2 * t2 + 2 * t3)) / 8 +
            L1 * L3 * m3 * std::cos(t2 + t3) + L1 * L2 * m2 * std::cos(t2) + 2 * L1 * L2 * m3 * std::cos(t2) +
            (L2 * L3 * m3 * std::cos(t3)) / 2 + (L2 * L3 * m3 * std::cos(2 * t2 + t3)) / 2;
  // m22
  M(1, 1) = Iyy2 + Iyy3 + (L2 * L2 * m2) / 4 + L2 * L2 * m3 + (L3 * L3 * m3) / 4 + L2 * L3 * m3 * std::cos(t3);
  // m23 = m32
  M(1, 2) = (m3 * L3 * L3) / 4 + (L2 * m3 * std::cos(t3) * L3) / 2 + Iyy3;
  M(2, 1) = M(1, 2);
  // m33
  M(2, 2) = (m3 * L3 * L3) / 4 + Iyy3;
  return M;
}

Mat3 appendix_e_coriolis(const ThesisLegParams& p, const Vec3& q, const Vec3& qd) {
  const double L1 = p.L1, L2 = p.L2, L3 = p.L3, m2 = p.m2, m3 = p.m3;
  const double t2 = q[1], t3 = q[2];
  const double d1 = qd[0], d2 = qd[1], d3 = qd[2];
  // The bracket shared by c11, c12 and c21 (-1/2 dm11/dq2).
  const double a = (L2 * L2 * m2 * std::sin(2 * t2)) / 8 + (L2 * L2 * m3 * std::sin(2 * t2)) / 2 +
                   (L3 * L3 * m3 * std::sin(2 * t2 + 2 * t3)) / 8 + (L1 * L3 * m3 * std::sin(t2 + t3)) / 2 +
                   (L1 * L2 * m2 * std::sin(t2)) / 2 + L1 * L2 * m3 * std::sin(t2) +
                   (L2 * L3 * m3 * std::sin(2 * t2 + t3)) / 2;
  // The bracket shared by c11, c13 and c31 (times L3 m3 / 8: -1/2 dm11/dq3).
  const double b = L3 * std::sin(2 * t2 + 2 * t3) + 4 * L1 * std::sin(t2 + t3) + 2 * L2 * std::sin(t3) +
                   2 * L2 * std::sin(2 * t2 + t3);
  Mat3 C;
  C(0, 0) = -d2 * a - (L3 * m3 * d3 * b) / 8;                     // c11
  C(0, 1) = -d1 * a;                                              // c12
  C(0, 2) = -(L3 * m3 * d1 * b) / 8;                              // c13
  C(1, 0) = d1 * a;                                               // c21
  C(1, 1) = -(L2 * L3 * m3 * d3 * std::sin(t3)) / 2;              // c22
  C(1, 2) = -(L2 * L3 * m3 * std::sin(t3) * (d2 + d3)) / 2;       // c23
  C(2, 0) = (L3 * m3 * d1 * b) / 8;                               // c31
  C(2, 1) = (L2 * L3 * m3 * d2 * std::sin(t3)) / 2;               // c32
  C(2, 2) = 0.0;                                                  // c33
  return C;
}

Vec3 appendix_f_gravity(const ThesisLegParams& p, const Vec3& q, double g) {
  const double L1 = p.L1, L2 = p.L2, L3 = p.L3, m1 = p.m1, m2 = p.m2, m3 = p.m3;
  const double t1 = q[0], t2 = q[1], t3 = q[2];
  return {
      // G1
      (g * std::sin(t1) * (L1 * m1 + 2 * L1 * m2 + 2 * L1 * m3 + L3 * m3 * std::cos(t2 + t3) +
                           L2 * m2 * std::cos(t2) + 2 * L2 * m3 * std::cos(t2))) / 2,
      // G2
      (g * std::cos(t1) * (L2 * m2 * std::sin(t2) + 2 * L2 * m3 * std::sin(t2) + L3 * m3 * std::sin(t2 + t3))) / 2,
      // G3
      (L3 * g * m3 * std::sin(t2 + t3) * std::cos(t1)) / 2,
  };
}

double appendix_c_potential(const ThesisLegParams& p, const Vec3& q, double g) {
  const double L1 = p.L1, L2 = p.L2, L3 = p.L3, m1 = p.m1, m2 = p.m2, m3 = p.m3;
  const double t1 = q[0], t2 = q[1], t3 = q[2];
  const double U1 = -(L1 * g * m1 * std::cos(t1)) / 2;  // printed with + (see header)
  const double U2 = -g * m2 * (L1 * std::cos(t1) + (L2 * std::cos(t1) * std::cos(t2)) / 2);
  const double U3 = -(g * m3 * std::cos(t1) * (2 * L1 + L3 * std::cos(t2 + t3) + 2 * L2 * std::cos(t2))) / 2;
  return U1 + U2 + U3;
}

Mat3 eq_2_19_jacobian(const ThesisLegParams& p, const Vec3& q) {
  const double L1 = p.L1, L2 = p.L2, L3 = p.L3;
  const Trig t(q);
  Mat3 J;
  J << 0.0, L2 * t.c2 + L3 * t.c23, L3 * t.c23,
       L1 * t.c1 + L2 * t.c1 * t.c2 + L3 * t.c1 * t.c23, -L2 * t.s1 * t.s2 - L3 * t.s1 * t.s23, -L3 * t.s1 * t.s23,
       L1 * t.s1 + L2 * t.s1 * t.c2 + L3 * t.s1 * t.c23, L2 * t.c1 * t.s2 + L3 * t.c1 * t.s23, L3 * t.c1 * t.s23;
  return J;
}

Eigen::Matrix4d eq_2_15_transform(const ThesisLegParams& p, const Vec3& q, double a12_entry_22) {
  const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  const double c3 = std::cos(q[2]), s3 = std::sin(q[2]);
  Eigen::Matrix4d A01, A12, A23, A34;
  A01 << 0, 0, 1, 0,  0, 1, 0, 0,  -1, 0, 0, 0,  0, 0, 0, 1;                                      // eq. 2.11
  A12 << c1, 0, s1, p.L1 * c1,  s1, a12_entry_22, -c1, p.L1 * s1,  0, 1, 0, 0,  0, 0, 0, 1;        // eq. 2.12
  A23 << c2, -s2, 0, p.L2 * c2,  s2, c2, 0, p.L2 * s2,  0, 0, 1, 0,  0, 0, 0, 1;                   // eq. 2.13
  A34 << c3, -s3, 0, p.L3 * c3,  s3, c3, 0, p.L3 * s3,  0, 0, 1, 0,  0, 0, 0, 1;                   // eq. 2.14
  return A01 * A12 * A23 * A34;                                                                     // eq. 2.15
}

}  // namespace thesis

}  // namespace quadsim
