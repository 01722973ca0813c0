#include "app/scenarios/swing_leg_setup.h"

#include <optional>
#include <stdexcept>

#include "app/config/config_io.h"
#include "app/plant/quadruped_plant.h"
#include "controllers/swing/analytic_leg_plant.h"
#include "core/input_error.h"
#include "sim/physics.h"
#include "sim/urdf.h"

namespace quadsim::app {
namespace {

// M q'' + C q' + G = tau of the leg's exact rigid-body model, RK4 (eq. 3.3).
class AnalyticPlant final : public SwingPlant {
 public:
  AnalyticPlant(const ThesisLegParams& params, double dt_s) : model_(params), dt_s_(dt_s) {}
  void reset(const Vec3& q) override { x_ = {q, Vec3::Zero()}; }
  void step(const Vec3& tau) override { x_ = swing::rk4_leg_step(model_, x_, tau, kThesisGravity_0, dt_s_); }
  swing::LegJointState state() const override { return x_; }
  Vec3 foot_position_0() const override { return model_.foot_position(x_.q); }

 private:
  ThesisLeg model_;
  double dt_s_;
  swing::LegJointState x_;
};

// The leg's URDF in a fixed-base Bullet world; the base frame is frame 0.
class BulletPlant final : public SwingPlant {
 public:
  BulletPlant(const RobotDescription& description, const sim::PhysicsOptions& options,
              std::array<int, kJointsPerLeg> joints, int foot_link)
      : world_(description, options), joints_(joints), foot_link_(foot_link) {}
  void reset(const Vec3& q) override {
    Eigen::VectorXd q_all = Eigen::VectorXd::Zero(world_.num_joints());
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) q_all[joints_[k]] = q[static_cast<int>(k)];
    world_.reset(Eigen::Isometry3d::Identity(), q_all);
  }
  void step(const Vec3& tau) override {
    Eigen::VectorXd t = Eigen::VectorXd::Zero(world_.num_joints());
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) t[joints_[k]] = tau[static_cast<int>(k)];
    world_.set_joint_torques(t);
    world_.step();
  }
  swing::LegJointState state() const override {
    const Eigen::VectorXd q = world_.joint_positions();
    const Eigen::VectorXd qd = world_.joint_velocities();
    swing::LegJointState s;
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      s.q[static_cast<int>(k)] = q[joints_[k]];
      s.qd[static_cast<int>(k)] = qd[joints_[k]];
    }
    return s;
  }
  Vec3 foot_position_0() const override { return world_.link_pose(foot_link_).translation(); }

 private:
  sim::PhysicsWorld world_;
  std::array<int, kJointsPerLeg> joints_;
  int foot_link_;
};

// PhysicsWorld's index of a movable joint: movable joints counted in description order.
int movable_joint_index(const RobotDescription& d, const std::string& name) {
  int k = 0;
  for (const JointDescription& j : d.joints) {
    if (j.type == JointDescription::Type::kFixed) continue;
    if (j.name == name) return k;
    ++k;
  }
  return -1;
}

}  // namespace

std::string law_name(const SwingLegConfig& c) {
  const swing::SwingParams& law = c.law;
  std::string s = law.law == swing::SwingLaw::kProposed
                      ? "law (ii) proposed"
                      : std::string("law (i) J^T, ") + swing::kErrorSpaceNames(law.jacobian_transpose.error_space) + " errors";
  if (law.options.feedback_sign == swing::FeedbackSign::kPrinted) s += ", printed sign";
  if (law.options.feedforward == swing::Feedforward::kPrinted) s += ", printed J q''";
  return s;
}

SwingSetup load_swing_setup(const RunConfig& config, const std::filesystem::path& config_file) {
  const SwingLegConfig& c = config.swing_leg;
  const std::string file = config_file.string();
  SwingSetup s;
  // The section's own rules (SwingLegConfig::check: the URDF and joints named, the circle
  // within reach) held in app::prepare, the one way here. What is checked here needs the URDF.
  s.controller_model = std::make_unique<ThesisLeg>(swing_leg_params(c.inertia, c.controller_dynamics));
  s.circle = c.reference.circle;
  s.branch = c.reference.knee_branch;
  s.law = c.law;

  if (c.plant == SwingPlantKind::kAnalytic) {
    // The plant is the exact rigid-body model (equal to the appendix model for isotropic inertias).
    s.plant = std::make_unique<AnalyticPlant>(swing_leg_params(c.inertia, ThesisDynamicsModel::kExact), config.physics.dt_s);
  } else {
    const RobotDescription description = sim::load_urdf(c.urdf.path);
    sim::PhysicsOptions o(config.physics);
    o.fixed_base = true;
    o.ground = false;
    o.gravity_W = kThesisGravity_0;
    const int foot = description.find_link(c.foot_link);
    if (foot < 0)
      throw input_error(file, "swing_leg.foot_link", "value '" + c.foot_link + "' is not a link of " + c.urdf.path.string());
    std::array<int, kJointsPerLeg> joints{};
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      joints[k] = movable_joint_index(description, c.joints[k]);
      if (joints[k] < 0)
        throw input_error(file, "swing_leg.joints[" + std::to_string(k) + "]",
                          "value '" + c.joints[k] + "' is not a movable joint of " + c.urdf.path.string());
    }
    s.plant = std::make_unique<BulletPlant>(description, o, joints, foot);
  }
  char title[256];
  std::snprintf(title, sizeof title, "%s: %s, %s plant, %s inertia, r = %.1f cm, T = %.2f s",
                std::filesystem::path(file).filename().c_str(), law_name(c).c_str(), kSwingPlantNames(c.plant),
                kInertiaNames(c.inertia), 100.0 * c.reference.circle.radius_m, c.reference.circle.period_s);
  s.title = title;
  return s;
}

}  // namespace quadsim::app
