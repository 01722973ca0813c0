// The `swing_leg` section of a scenario YAML: the single-leg swing experiment
// of thesis Sect. 3.2 (see docs/design/swing_leg.md). Keys equal the fields;
// the law's keys are swing::SwingParams' own visit (controllers/swing).
#pragma once

#include <optional>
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
inline const config::Names<KneeBranch> kKneeBranchNames{{{KneeBranch::kBackward, "backward"}, {KneeBranch::kForward, "forward"}}};

// The circle the foot follows and the inverse kinematics' branch.
struct SwingReferenceConfig {
  swing::CircleParams circle;                      // its own visit: radius_m, period_s, centre_m, start_angle_rad
  KneeBranch knee_branch = KneeBranch::kBackward;  // of the inverse kinematics
  template <class V> void visit(V& v) {
    circle.visit(v);
    v("knee_branch", knee_branch, kKneeBranchNames, "branch of the inverse kinematics");
  }
};

// The experiment's law: swing::SwingParams' defaults but for a torque limit.
inline constexpr double kSwingLegTorqueLimit_Nm = 20.0;
inline swing::SwingParams swing_leg_law_defaults() {
  swing::SwingParams p;
  p.options.torque_limit_Nm = Vec3::Constant(kSwingLegTorqueLimit_Nm);
  return p;
}

struct SwingLegConfig {
  SwingPlantKind plant = SwingPlantKind::kAnalytic;  // analytic: RK4 of M q'' + C q' + G = tau; bullet: the URDF in Bullet
  config::FilePath urdf;                         // the leg, for plant bullet (relative to the config)
  std::vector<std::string> joints = {"joint1", "joint2", "joint3"};  // URDF joints: abduction, hip, knee
  std::string foot_link = "foot";        // URDF link whose origin is the foot point
  ThesisInertia inertia = ThesisInertia::kIsotropic;  // ThesisLeg params: isotropic (eq. 2.35) or rod
  ThesisDynamicsModel controller_dynamics = ThesisDynamicsModel::kAppendix;  // the controller's model: appendix (D-F) or exact
  swing::SwingParams law = swing_leg_law_defaults();  // the law, its gains and options (its own visit)
  SwingReferenceConfig reference;
  double diverged_foot_error_m = 0.1;    // foot error beyond which the run has diverged (stops)
  bool plots = true;                     // run scripts/plot_swing_leg.py on the log at the end
  template <class V> void visit(V& v) {
    v("plant", plant, kSwingPlantNames, "analytic: RK4 of M q'' + C q' + G = tau; bullet: the URDF in Bullet");
    v("urdf", urdf, "bullet: the leg's URDF (relative to the config)");
    v("joints", joints, "bullet: the URDF joints, abduction, hip, knee");
    v("foot_link", foot_link, "bullet: the URDF link whose origin is the foot point");
    v("inertia", inertia, kInertiaNames, "the leg's inertia: isotropic (eq. 2.35) or rod");
    v("controller_dynamics", controller_dynamics, kDynamicsNames, "the controller's model: appendix (D-F) or exact");
    law.visit_law(v);
    v("reference", reference, "the circle the foot follows");
    law.visit_gains(v);
    v("diverged_foot_error_m", diverged_foot_error_m, config::positive(), "a foot error beyond this stops the run as diverged");
    v("plots", plots, "run scripts/plot_swing_leg.py on the log at the end");
  }
  // The rules across keys: plant bullet names its URDF and three joints, and
  // the controller's leg can follow every point of the circle.
  std::optional<config::Problem> check() const;
};

// The thesis leg of these inertias, with the dynamics `model` (the plant's is exact).
ThesisLegParams swing_leg_params(ThesisInertia inertia, ThesisDynamicsModel model);

}  // namespace quadsim::app
