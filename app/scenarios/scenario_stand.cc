// The stand scenario: the quadruped dropped from the initial height holds its
// standing pose under joint PD (thesis Table 3.1 gains).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/scenarios/observers.h"
#include "app/plant/quadruped_plant.h"
#include "app/scenarios/robot_scenario.h"
#include "app/scenarios/scenario.h"
#include "controllers/stand_controller.h"
#include "core/rotation.h"

namespace quadsim::app {
namespace {

using StandStep = Step<RobotState, Command, StandOutput>;

struct ConstantCommand {
  Command command;
  Command at(double) const { return command; }
};

// Fall, height, tilt and foot slide after evaluation.settle_s.
class StandEvaluator final : public Observer<StandStep> {
 public:
  StandEvaluator(const EvaluationConfig& e, const sim::PhysicsWorld& world) : e_(e), world_(world) {}
  std::optional<Stop> on_step(const StandStep& step) override {
    const RobotState& s = step.truth;
    if (fell_at_s < 0.0 && fallen(s, world_, e_)) {
      fell_at_s = s.time_s;
      if (e_.stop_on_fall) return Stop{Stop::Kind::kFell, "base height or tilt out of bounds"};
    }
    if (s.time_s < e_.settle_s) return std::nullopt;
    height.add(s.base.p_W.z());
    max_tilt_rad = std::max(max_tilt_rad, tilt(s.base.R_WB.toRotationMatrix()));
    for (Leg leg : kAllLegs) {
      const Vec3& p = s.legs[index(leg)].p_foot_W;
      if (!settled_) foot_at_settle_[index(leg)] = p;
      max_foot_slide_m = std::max(max_foot_slide_m, (p - foot_at_settle_[index(leg)]).head<2>().norm());
    }
    settled_ = true;
    return std::nullopt;
  }

  double fell_at_s = -1.0;
  Stats height;
  double max_tilt_rad = 0.0;
  double max_foot_slide_m = 0.0;

 private:
  const EvaluationConfig& e_;
  const sim::PhysicsWorld& world_;
  PerLeg<Vec3> foot_at_settle_ = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  bool settled_ = false;
};

class StandScenario final : public RobotScenario<StandController, StandOutput, ConstantCommand> {
 public:
  StandScenario(const RunConfig& config, const std::filesystem::path& config_path)
      : RobotScenario(config, config_path, load_quadruped(config, sim::Terrain{}), {}),
        controller_(quadruped_->config().standing_pose_rad,
                    StandGains{config.stand.kp_Nm_per_rad.value_or(*quadruped_->config().nominal.stand_kp_Nm_per_rad),
                               config.stand.kd_Nms_per_rad.value_or(*quadruped_->config().nominal.stand_kd_Nms_per_rad)}) {
    reset_to_start(*quadruped_, config_, file_);
  }

  std::string describe() const override {
    const RobotDescription& d = quadruped_->physics().description();
    char buf[256];
    std::snprintf(buf, sizeof buf, "robot %s, %zu links, %d movable joints, %.3f kg",
                  quadruped_->config().source.c_str(), d.links.size(), d.num_movable_joints(), d.total_mass_kg());
    return buf;
  }

  void start(const UserParts& user, const RunOptions* outputs) override {
    begin(user, outputs, controller_, schedule_);
    attach(evaluator_);
    add_outputs(
        outputs, state_channels(), [](const StandStep& s, std::vector<double>& row) { append_state(s.truth, row); }, {},
        [](const StandStep& s) {
          render::OverlayInfo info;
          info.gait = "stand";
          info.command = s.command;
          return info;
        });
    end(user);
  }
  double fell_at_s() const override { return evaluator_.fell_at_s; }
  void add_figures(Summary& s) const override {
    const sim::RobotConfig& robot = quadruped_->config();
    s["base_height_mean_m"] = mean_or_null(evaluator_.height);
    s["base_height_std_m"] = stddev_or_null(evaluator_.height);
    s["max_tilt_rad"] = evaluator_.max_tilt_rad;
    s["max_foot_slide_m"] = evaluator_.max_foot_slide_m;
    s["statistics_from_s"] = config_.evaluation.settle_s;
    s["robot_path"] = robot.source.string();
    s["urdf_path"] = robot.urdf.path.string();
    s["state_source"] = plant_.state_source();
    s["controller"] = user_controller_ ? "the user's, for all four legs" : "built-in: joint PD to the standing pose";
    add_actuation(s);
  }
  bool finish_outputs(Summary& s, const RunOptions* outputs) override { return finish_log_and_video(s, outputs); }
  quadsim::MotionCommand command() const override { return to_public(schedule_.command); }

 private:
  StandController controller_;
  ConstantCommand schedule_;
  StandEvaluator evaluator_{config_.evaluation, quadruped_->physics()};
};

}  // namespace

std::unique_ptr<Scenario> prepare_stand(const RunConfig& config, const std::filesystem::path& config_path) {
  return std::make_unique<StandScenario>(config, config_path);
}

}  // namespace quadsim::app
