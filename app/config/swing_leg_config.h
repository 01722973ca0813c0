// The `swing_leg` section of a scenario YAML: the single-leg swing experiment
// of thesis Sect. 3.2 (see docs/design/swing_leg.md). Keys equal the fields.
#pragma once

#include <string>
#include <vector>

#include "controllers/leg/leg_model.h"
#include "controllers/leg/thesis_leg.h"
#include "controllers/swing/swing_controller.h"
#include "core/schema.h"

namespace quadsim::app {

// The experiment's enumerated options and their YAML names.
enum class SwingPlantKind { kAnalytic, kBullet };
enum class ThesisInertia { kIsotropic, kRod };
inline const config::Names<SwingPlantKind> kSwingPlantNames{{{SwingPlantKind::kAnalytic, "analytic"}, {SwingPlantKind::kBullet, "bullet"}}};
inline const config::Names<ThesisInertia> kInertiaNames{{{ThesisInertia::kIsotropic, "isotropic"}, {ThesisInertia::kRod, "rod"}}};
inline const config::Names<ThesisDynamicsModel> kDynamicsNames{{{ThesisDynamicsModel::kAppendix, "appendix"}, {ThesisDynamicsModel::kExact, "exact"}}};
inline const config::Names<swing::SwingLaw> kLawNames{{{swing::SwingLaw::kProposed, "proposed"}, {swing::SwingLaw::kJacobianTranspose, "jacobian_transpose"}}};
inline const config::Names<swing::FeedbackSign> kFeedbackSignNames{{{swing::FeedbackSign::kCorrected, "corrected"}, {swing::FeedbackSign::kPrinted, "printed"}}};
inline const config::Names<swing::Feedforward> kFeedforwardNames{{{swing::Feedforward::kCorrected, "corrected"}, {swing::Feedforward::kPrinted, "printed"}}};
inline const config::Names<swing::ErrorSpace> kErrorSpaceNames{{{swing::ErrorSpace::kJoint, "joint"}, {swing::ErrorSpace::kCartesian, "cartesian"}}};
inline const config::Names<KneeBranch> kKneeBranchNames{{{KneeBranch::kBackward, "backward"}, {KneeBranch::kForward, "forward"}}};

struct SwingReferenceConfig {
  double radius_m = 0.025;                         // thesis: 2.5 cm
  double period_s = 1.0;                           // thesis: about 1 s
  Vec3 centre_m = Vec3(0.0, 0.0, -0.40);           // frame 0; knee bent 1.29 rad, far from singularities
  double start_angle_rad = -1.5707963267948966;    // -pi/2: the bottom of the circle
  KneeBranch knee_branch = KneeBranch::kBackward;  // of the inverse kinematics
  template <class V> void visit(V& v) {
    v("radius_m", radius_m, config::non_negative(), "radius of the foot's circle (thesis: 2.5 cm)");
    v("period_s", period_s, config::between(0.01, 100.0), "time of one circle (thesis: about 1 s)");
    v("centre_m", centre_m, "centre of the circle, frame 0");
    v("start_angle_rad", start_angle_rad, config::between(-7.0, 7.0), "where on the circle the foot starts (-pi/2: the bottom)");
    v("knee_branch", knee_branch, kKneeBranchNames, "branch of the inverse kinematics");
  }
};

// Law (ii): tau = M (Kp e + Kd e') + FFT; Table 3.4.
struct SwingProposedGainsConfig {
  Vec3 kp_per_s2 = Vec3(400.0, 700.0, 350.0);
  Vec3 kd_per_s = Vec3(180.0, 190.0, 250.0);
  template <class V> void visit(V& v) {
    v("kp_per_s2", kp_per_s2, config::non_negative(), "law (ii) position gains per joint (Table 3.4)");
    v("kd_per_s", kd_per_s, config::non_negative(), "law (ii) velocity gains per joint");
  }
};

// Law (i): tau = J^T (feedback) + FFT, with joint errors (as the thesis) or Cartesian (as its ref. [6]).
struct SwingJacobianTransposeConfig {
  swing::ErrorSpace error_space = swing::ErrorSpace::kJoint;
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

struct SwingLegConfig {
  SwingPlantKind plant = SwingPlantKind::kAnalytic;  // analytic: RK4 of M q'' + C q' + G = tau; bullet: the URDF in Bullet
  config::FilePath urdf;                         // the leg, for plant bullet (relative to the config)
  std::vector<std::string> joints = {"joint1", "joint2", "joint3"};  // URDF joints: abduction, hip, knee
  std::string foot_link = "foot";        // URDF link whose origin is the foot point
  ThesisInertia inertia = ThesisInertia::kIsotropic;  // ThesisLeg params: isotropic (eq. 2.35) or rod
  ThesisDynamicsModel controller_dynamics = ThesisDynamicsModel::kAppendix;  // the controller's model: appendix (D-F) or exact
  swing::SwingLaw controller = swing::SwingLaw::kProposed;  // proposed (law ii) or jacobian_transpose (law i)
  swing::FeedbackSign feedback_sign = swing::FeedbackSign::kCorrected;  // corrected, or printed (eqs. 3.4 / Fig. 3.19: -Kp, -Kd)
  swing::Feedforward feedforward = swing::Feedforward::kCorrected;  // corrected (J' q'), or printed (eq. 3.5: J q'')
  SwingReferenceConfig reference;
  SwingProposedGainsConfig gains;
  SwingJacobianTransposeConfig jacobian_transpose;
  Vec3 torque_limit_Nm = Vec3::Constant(20.0);
  double singular_sigma_m = 0.01;        // smallest singular value of J below which the step is near-singular
  double singular_damping = 0.01;        // damping of the Lambda inverse there, relative to its largest eigenvalue
  double diverged_foot_error_m = 0.1;    // foot error beyond which the run has diverged (stops)
  bool plots = true;                     // run scripts/plot_swing_leg.py on the log at the end
  template <class V> void visit(V& v) {
    v("plant", plant, kSwingPlantNames, "analytic: RK4 of M q'' + C q' + G = tau; bullet: the URDF in Bullet");
    v("urdf", urdf, "bullet: the leg's URDF (relative to the config)");
    v("joints", joints, "bullet: the URDF joints, abduction, hip, knee");
    v("foot_link", foot_link, "bullet: the URDF link whose origin is the foot point");
    v("inertia", inertia, kInertiaNames, "the leg's inertia: isotropic (eq. 2.35) or rod");
    v("controller_dynamics", controller_dynamics, kDynamicsNames, "the controller's model: appendix (D-F) or exact");
    v("controller", controller, kLawNames, "the swing law: proposed (law ii) or jacobian_transpose (law i)");
    v("feedback_sign", feedback_sign, kFeedbackSignNames, "corrected, or printed (eqs. 3.4 / Fig. 3.19: -Kp, -Kd)");
    v("feedforward", feedforward, kFeedforwardNames, "corrected (J' q'), or printed (eq. 3.5: J q'')");
    v("reference", reference, "the circle the foot follows");
    v("gains", gains, "proposed: the law's gains");
    v("jacobian_transpose", jacobian_transpose, "jacobian_transpose: the law's error space and gains");
    v("torque_limit_Nm", torque_limit_Nm, config::positive(), "joint torque limit per joint");
    v("singular_sigma_m", singular_sigma_m, config::non_negative(), "a step with the Jacobian's smallest singular value below this is near-singular");
    v("singular_damping", singular_damping, config::between(1e-6, 1.0), "damping of the Lambda inverse there, relative to its largest eigenvalue");
    v("diverged_foot_error_m", diverged_foot_error_m, config::positive(), "a foot error beyond this stops the run as diverged");
    v("plots", plots, "run scripts/plot_swing_leg.py on the log at the end");
  }
};

}  // namespace quadsim::app
