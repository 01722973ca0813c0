// The thesis's 3-DOF leg (Sect. 2.2.1, Table 2.2, eqs. 2.11-2.19; dynamics
// Sect. 2.5, Appendices B-F; dimensions Table 3.3).
//
// Frame 0 is the thesis's frame 0 at the abduction ("horizontal hip") joint.
// At q = 0 hip link L1, thigh L2 and calf L3 hang straight down along -z0.
// Positive q1 (abduction, about +x0) swings the foot towards +y0; positive q2
// (hip pitch) and q3 (knee) swing it towards +x0. Foot position (eq. 2.16):
//   Px = L2 s2 + L3 s23,  Py = s1 (L1 + L2 c2 + L3 c23),  Pz = -c1 (L1 + L2 c2 + L3 c23).
//
// Link frames (used for the inertias and by robots/thesis_leg/*.urdf): link i's
// frame sits at joint i and is parallel to frame 0 at q = 0; the link runs
// along its -z axis and its centre of mass is at (0, 0, -L_i / 2) (eqs.
// 2.26-2.28). Joint axes: joint 1 about +x of frame 0, joints 2 and 3 about
// -y of their parent link (this is the sense of eq. 2.16).
#pragma once

#include <array>

#include "controllers/leg/leg_model.h"
#include "controllers/leg/rigid_chain.h"

namespace quadsim {

// Which Lagrangian model the leg evaluates.
enum class ThesisDynamicsModel {
  kAppendix,  // Appendices D-F as printed: rotational energy only of link 1 about x and links 2-3 about y
  kExact,     // full rigid-body rotational energy with the given inertia diagonals
};

struct ThesisLegParams {
  // Table 3.3.
  double L1 = 0.08;  // hip link, m
  double L2 = 0.2;   // thigh, m
  double L3 = 0.2;   // calf, m
  double m1 = 0.1;   // kg
  double m2 = 0.5;   // kg
  double m3 = 0.5;   // kg
  // Principal inertias (Ixx, Iyy, Izz) of each link about its centre of mass,
  // in link axes (z along the link), kg m^2. Default: eq. 2.35, m L^2 / 12 about all axes.
  std::array<Vec3, 3> inertia_diag = {Vec3::Constant(0.1 * 0.08 * 0.08 / 12.0),
                                      Vec3::Constant(0.5 * 0.2 * 0.2 / 12.0),
                                      Vec3::Constant(0.5 * 0.2 * 0.2 / 12.0)};
  ThesisDynamicsModel model = ThesisDynamicsModel::kAppendix;
};

// Table 3.3 with the isotropic inertias of eq. 2.35 (the appendix model is exact for these).
ThesisLegParams thesis_leg_params_isotropic(ThesisDynamicsModel model = ThesisDynamicsModel::kAppendix);
// Table 3.3 as thin rods: m L^2 / 12 about x and y, 0 about the rod's own z axis.
ThesisLegParams thesis_leg_params_rod(ThesisDynamicsModel model = ThesisDynamicsModel::kExact);

class ThesisLeg final : public LegModel {
 public:
  // Throws std::invalid_argument for a non-positive length or mass or a negative inertia.
  explicit ThesisLeg(const ThesisLegParams& params = {});

  const ThesisLegParams& params() const { return params_; }
  // The same leg as a general rigid chain (exact dynamics for any inertia).
  const ChainGeometry& chain() const { return chain_; }

  Vec3 foot_position(const Vec3& q) const override;
  Vec3 hip_pitch_position(const Vec3& q) const override;
  Vec3 knee_position(const Vec3& q) const override;
  Mat3 jacobian(const Vec3& q) const override;
  Mat3 jacobian_dot(const Vec3& q, const Vec3& qd) const override;
  KneeBranch knee_branch(const Vec3& q) const override;
  Vec3 inverse_kinematics(const Vec3& p_0, KneeBranch branch) const override;

  Mat3 mass_matrix(const Vec3& q) const override;
  Mat3 coriolis(const Vec3& q, const Vec3& qd) const override;
  Vec3 gravity_torque(const Vec3& q, const Vec3& g_0) const override;
  double potential_energy(const Vec3& q, const Vec3& g_0) const override;

 private:
  ThesisLegParams params_;
  ChainGeometry chain_;
};

// The thesis's printed formulas, one function per appendix, for gravity of
// magnitude g_mps2 along -z0. They use Ixx of link 1 and Ixx, Iyy of links 2-3.
namespace thesis {
Mat3 appendix_d_mass_matrix(const ThesisLegParams& p, const Vec3& q);
Mat3 appendix_e_coriolis(const ThesisLegParams& p, const Vec3& q, const Vec3& qd);
Vec3 appendix_f_gravity(const ThesisLegParams& p, const Vec3& q, double g_mps2);
// Appendix C with U1's sign corrected (printed +L1 g m1 c1 / 2; the centre of
// mass of eq. 2.26 at height -L1 c1 / 2 gives -L1 g m1 c1 / 2, which Appendix F's G1 uses).
double appendix_c_potential(const ThesisLegParams& p, const Vec3& q, double g_mps2);
// Eq. 2.19 with entry (3,2) corrected to c1 (L2 s2 + L3 s23).
Mat3 eq_2_19_jacobian(const ThesisLegParams& p, const Vec3& q);
// Homogeneous transforms of eqs. 2.11-2.14; `a12_entry_22` is entry (2,2) of A12
// (0 is correct; the thesis prints 1).
Eigen::Matrix4d eq_2_15_transform(const ThesisLegParams& p, const Vec3& q, double a12_entry_22 = 0.0);
}  // namespace thesis

}  // namespace quadsim
