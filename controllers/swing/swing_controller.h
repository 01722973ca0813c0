// Swing-leg torque laws of the thesis (Sect. 3.2), written once against
// LegModel so that any leg (the thesis leg, a robot's chain leg) can use them.
//
// One call computes one leg's joint torques from its joint state, its
// reference (joint and Cartesian, see circle_reference.h), its model and the
// gravity vector g_0 in the leg's frame 0. Nothing is kept between calls.
//
// Shared feed-forward (ERRATA 9 corrected; eq. 3.5 prints J q'' where the
// operational-space term is J' q'):
//   FFT = J^T Lambda (x''_ref - J'(q, q') q') + C(q, q') q' + G(q),
//   Lambda = (J M^-1 J^T)^-1  (eq. 3.6; damped near a singularity, below).
//
// (ii) proposed (eqs. 3.4-3.6, ERRATA 8 corrected; eq. 3.4 prints -Kp, -Kd):
//   tau = M(q) (Kp (q_ref - q) + Kd (q'_ref - q')) + FFT
//   Kp in 1/s^2 and Kd in 1/s (they multiply M): Table 3.4 by default.
//   With an exact model and invertible J this is computed torque:
//   J^T Lambda = M J^-1, so e'' + Kd e' + Kp e = 0 for e = q_ref - q.
//
// (i) Jacobian transpose (the thesis's ref. [6], Fig. 3.19):
//   ErrorSpace::kJoint, as the thesis printed and applied it:
//     tau = J^T (Kp (q_ref - q) + Kd (q'_ref - q')) + FFT  (Kp in N/rad, Kd in N s/rad)
//   ErrorSpace::kCartesian, as ref. [6] (MIT Cheetah 3) defines it:
//     tau = J^T (Kp (p_ref - p) + Kd (v_ref - J q')) + FFT  (Kp in N/m, Kd in N s/m)
//
// FeedbackSign::kPrinted flips the feedback term of either law to the sign
// the thesis prints (-Kp, -Kd), positive feedback; Feedforward::kPrinted uses
// eq. 3.5 as printed, x''_ref - J q''_measured, with the plant's last measured
// joint acceleration. Both exist to show the misprints' effect in tests.
//
// Near-singular guard: when the smallest singular value of J drops below
// singular_sigma_m, Lambda is the damped inverse
//   Lambda = V diag(l_i / (l_i^2 + rho^2)) V^T,  A = J M^-1 J^T = V diag(l_i) V^T,
//   rho = singular_damping * l_max,
// instead of A^-1, and the step is flagged near_singular.
// Torques are clamped to +-torque_limit_Nm per joint, flagged saturated.
#pragma once

#include <limits>

#include "controllers/leg/leg_model.h"
#include "controllers/swing/circle_reference.h"
#include "core/schema.h"

namespace quadsim::swing {

enum class SwingLaw { kProposed, kJacobianTranspose };
enum class FeedbackSign { kCorrected, kPrinted };
enum class Feedforward { kCorrected, kPrinted };
enum class ErrorSpace { kJoint, kCartesian };

// Their YAML names (app's swing_leg section).
inline const config::Names<SwingLaw> kSwingLawNames{{{SwingLaw::kProposed, "proposed"}, {SwingLaw::kJacobianTranspose, "jacobian_transpose"}}};
inline const config::Names<FeedbackSign> kFeedbackSignNames{{{FeedbackSign::kCorrected, "corrected"}, {FeedbackSign::kPrinted, "printed"}}};
inline const config::Names<Feedforward> kFeedforwardNames{{{Feedforward::kCorrected, "corrected"}, {Feedforward::kPrinted, "printed"}}};
inline const config::Names<ErrorSpace> kErrorSpaceNames{{{ErrorSpace::kJoint, "joint"}, {ErrorSpace::kCartesian, "cartesian"}}};

// Law (ii): Table 3.4 (horizontal hip, vertical hip, knee).
struct ProposedGains {
  Vec3 kp_per_s2 = Vec3(400.0, 700.0, 350.0);
  Vec3 kd_per_s = Vec3(180.0, 190.0, 250.0);
  template <class V> void visit(V& v) {
    v("kp_per_s2", kp_per_s2, config::non_negative(), "law (ii) position gains per joint (Table 3.4)");
    v("kd_per_s", kd_per_s, config::non_negative(), "law (ii) velocity gains per joint");
  }
};

// Law (i). The thesis gives no gains for it; the joint-space defaults reuse
// the numbers of Table 3.4, the Cartesian ones give the thesis leg's foot
// (about 0.5 kg of operational-space inertia) about 60 rad/s, damping ratio ~0.8.
struct JacobianTransposeGains {
  ErrorSpace error_space = ErrorSpace::kJoint;
  Vec3 kp_N_per_rad = Vec3(400.0, 700.0, 350.0);
  Vec3 kd_Ns_per_rad = Vec3(180.0, 190.0, 250.0);
  Vec3 kp_N_per_m = Vec3::Constant(2000.0);
  Vec3 kd_Ns_per_m = Vec3::Constant(50.0);
  template <class V> void visit(V& v) {
    v("error_space", error_space, kErrorSpaceNames, "joint: errors in joint space (as the thesis); cartesian: foot errors (its ref. [6])");
    v("kp_N_per_rad", kp_N_per_rad, config::non_negative(), "joint: position gains per joint");
    v("kd_Ns_per_rad", kd_Ns_per_rad, config::non_negative(), "joint: velocity gains per joint");
    v("kp_N_per_m", kp_N_per_m, config::non_negative(), "cartesian: position gains per axis");
    v("kd_Ns_per_m", kd_Ns_per_m, config::non_negative(), "cartesian: velocity gains per axis");
  }
};

struct SwingLawOptions {
  FeedbackSign feedback_sign = FeedbackSign::kCorrected;
  Feedforward feedforward = Feedforward::kCorrected;
  double singular_sigma_m = 0.01;  // smallest singular value of J (m/rad) below which the step is near-singular
  double singular_damping = 0.01;  // rho / l_max of the damped inverse, dimensionless
  Vec3 torque_limit_Nm = Vec3::Constant(std::numeric_limits<double>::infinity());
  // Not a YAML key: false lets jacobian_sigma_min_m be a lower bound, not the
  // exact value, where that bound already clears singular_sigma_m (the
  // locomotion loop reads near_singular only); the torques are the same bits.
  bool exact_sigma_min = true;
};

// A config section reads its swing law straight into this, in two runs of
// keys so that it can put its own between them (app's swing_leg puts its
// reference there): the law and its variants, then its gains, limit and
// guard. Two keys are not the fields' names: `controller` selects the law,
// `gains` are law (ii)'s.
struct SwingParams {
  SwingLaw law = SwingLaw::kProposed;
  ProposedGains proposed;
  JacobianTransposeGains jacobian_transpose;
  SwingLawOptions options;
  template <class V> void visit_law(V& v) {
    v("controller", law, kSwingLawNames, "the swing law: proposed (law ii) or jacobian_transpose (law i)");
    v("feedback_sign", options.feedback_sign, kFeedbackSignNames, "corrected, or printed (eqs. 3.4 / Fig. 3.19: -Kp, -Kd)");
    v("feedforward", options.feedforward, kFeedforwardNames, "corrected (J' q'), or printed (eq. 3.5: J q'')");
  }
  template <class V> void visit_gains(V& v) {
    v("gains", proposed, "proposed: the law's gains");
    v("jacobian_transpose", jacobian_transpose, "jacobian_transpose: the law's error space and gains");
    v("torque_limit_Nm", options.torque_limit_Nm, config::positive(), "joint torque limit per joint");
    v("singular_sigma_m", options.singular_sigma_m, config::non_negative(), "a step with the Jacobian's smallest singular value below this is near-singular");
    v("singular_damping", options.singular_damping, config::between(1e-6, 1.0), "damping of the Lambda inverse there, relative to its largest eigenvalue");
  }
};

// One leg's inputs at one control step.
struct SwingInput {
  Vec3 q = Vec3::Zero();              // joint angles, rad
  Vec3 qd = Vec3::Zero();             // joint rates, rad/s
  SwingReference ref;                 // joint and foot reference, frame 0
  Vec3 g_0 = kThesisGravity_0;        // gravity in frame 0, m/s^2
  Vec3 qdd_measured = Vec3::Zero();   // last measured q'', rad/s^2; only Feedforward::kPrinted reads it
};

// Torques and what produced them.
struct SwingTorque {
  Vec3 tau = Vec3::Zero();              // applied: feedback + feed-forward, clamped, N m
  Vec3 tau_feedback = Vec3::Zero();     // before clamping, N m
  Vec3 tau_feedforward = Vec3::Zero();  // FFT, before clamping, N m
  double jacobian_sigma_min_m = 0.0;    // smallest singular value of J(q), m/rad (see exact_sigma_min)
  bool near_singular = false;           // the damped inverse was used
  bool saturated = false;               // some joint hit its torque limit
};

// The operational-space inertia Lambda = (J M^-1 J^T)^-1, kg, with the guard above.
struct OperationalInertia {
  Mat3 Lambda = Mat3::Zero();
  double jacobian_sigma_min_m = 0.0;
  bool near_singular = false;
};
OperationalInertia operational_space_inertia(const Mat3& J, const Mat3& M, const SwingLawOptions& options);

// FFT of eq. 3.5 (corrected unless options say otherwise), with the guard's diagnostics.
SwingTorque swing_feedforward(const LegModel& model, const SwingInput& in, const SwingLawOptions& options);

// Law (ii), the proposed law. This is the per-leg swing torque for locomotion.
SwingTorque proposed_swing_torque(const LegModel& model, const SwingInput& in, const ProposedGains& gains,
                                  const SwingLawOptions& options = {});
// Law (i).
SwingTorque jacobian_transpose_swing_torque(const LegModel& model, const SwingInput& in,
                                            const JacobianTransposeGains& gains, const SwingLawOptions& options = {});
// Whichever law params.law selects.
SwingTorque swing_torque(const LegModel& model, const SwingInput& in, const SwingParams& params);

}  // namespace quadsim::swing
