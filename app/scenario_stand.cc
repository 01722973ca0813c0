// The stand scenario: the quadruped dropped from the initial height holds its
// standing pose under joint PD (thesis Table 3.1 gains).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/observers.h"
#include "app/quadruped_plant.h"
#include "app/robot_scenario.h"
#include "app/scenario.h"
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

class StandScenario final : public Scenario {
 public:
  StandScenario(const RunConfig& config, const std::filesystem::path& config_path)
      : config_(config),
        file_(config_path.string()),
        quadruped_(load_quadruped(config, sim::Terrain{})),
        plant_(*quadruped_, {}, config.estimation, config.seed),
        controller_(quadruped_->config().standing_pose_rad,
                    StandGains{config.stand.kp_Nm_per_rad.value_or(quadruped_->config().nominal.stand_kp_Nm_per_rad),
                               config.stand.kd_Nms_per_rad.value_or(quadruped_->config().nominal.stand_kd_Nms_per_rad)}) {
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
    if (outputs) {
      out_lock_.emplace(prepare_out_dir(config_, *outputs));
      recorder_ = std::make_unique<render::Recorder>(config_.video, outputs->out_dir, quadruped_->physics(), config_.duration_s);
    }
    reset_to_start(*quadruped_, config_, file_);
    slot_ = std::make_unique<Slot>(controller_, user.controller.get());
    user_controller_ = user.controller != nullptr;
    loop_ = std::make_unique<StandLoop>(plant_, schedule_, *slot_);
    loop_->set_interrupt_check(user.interrupted);
    if (outputs) {
      log_ = std::make_unique<LogObserver<StandStep>>(outputs->out_dir / "log.csv", state_channels(),
                                                      log_decimation(config_.log.rate_hz, config_.physics.dt_s),
                                                      [](const StandStep& s, std::vector<double>& row) { append_state(s.truth, row); });
      video_ = std::make_unique<VideoObserver<StandStep>>(*recorder_, *quadruped_, [](const StandStep& s) {
        render::OverlayInfo info;
        info.gait = "stand";
        info.command = s.command;
        return info;
      });
      loop_->add(log_.get());
      loop_->add(video_.get());
    }
    loop_->add(&evaluator_);
    if (user.progress) {
      progress_ = std::make_unique<Progress>(true, config_.duration_s);
      progress_line_ = std::make_unique<ProgressObserver<StandStep>>(*progress_);
      loop_->add(progress_line_.get());
    }
    for (const auto& o : user.observers) add_user_observer(o);
  }
  void add_user_observer(std::shared_ptr<quadsim::Observer> observer) override {
    user_observers_.push_back(std::make_unique<UserObserver<StandStep>>(std::move(observer)));
    loop_->add(user_observers_.back().get());
  }
  std::optional<Stop> step() override { return loop_->step(); }
  std::optional<Stop> check() override { return loop_->check(); }
  const LoopResult& loop() const override { return loop_->result(); }
  double time_s() const override { return quadruped_->time_s(); }
  double fell_at_s() const override { return evaluator_.fell_at_s; }

  void add_figures(Summary& s) const override {
    const sim::RobotConfig& robot = quadruped_->config();
    s["base_height_mean_m"] = mean_or_null(evaluator_.height);
    s["base_height_std_m"] = stddev_or_null(evaluator_.height);
    s["max_tilt_rad"] = evaluator_.max_tilt_rad;
    s["max_foot_slide_m"] = evaluator_.max_foot_slide_m;
    s["statistics_from_s"] = config_.evaluation.settle_s;
    s["robot_path"] = robot.source.string();
    s["urdf_path"] = robot.urdf.string();
    s["state_source"] = plant_.state_source();
    s["controller"] = user_controller_ ? "the user's, for all four legs" : "built-in: joint PD to the standing pose";
  }
  bool finish_outputs(Summary& s, const RunOptions* outputs) override {
    if (progress_) progress_->done();
    if (!outputs) return false;
    s["video"] = recorder_->finish();
    return recorder_->video_failed();
  }

  RobotState truth() const override { return quadruped_->state(); }
  quadsim::MotionCommand command() const override { return to_public(schedule_.command); }
  void apply_push(const Vec3& force_W, double duration_s, const Vec3& point_B) override {
    plant_.add_push({quadruped_->time_s(), duration_s, force_W, point_B});
  }
  void set_state(const RobotState& state) override { quadruped_->set_state(state); }
  const sim::Quadruped& quadruped() const override { return *quadruped_; }

 private:
  using Slot = ControllerSlot<StandController, StandOutput>;
  using StandLoop = Loop<QuadrupedPlant, ConstantCommand, Slot, StandStep>;
  RunConfig config_;
  std::string file_;
  std::unique_ptr<sim::Quadruped> quadruped_;
  QuadrupedPlant plant_;
  StandController controller_;
  ConstantCommand schedule_;
  StandEvaluator evaluator_{config_.evaluation, quadruped_->physics()};
  std::optional<OutDirLock> out_lock_;
  std::unique_ptr<render::Recorder> recorder_;
  std::unique_ptr<Slot> slot_;
  std::unique_ptr<StandLoop> loop_;
  std::unique_ptr<LogObserver<StandStep>> log_;
  std::unique_ptr<VideoObserver<StandStep>> video_;
  std::unique_ptr<Progress> progress_;
  std::unique_ptr<ProgressObserver<StandStep>> progress_line_;
  std::vector<std::unique_ptr<UserObserver<StandStep>>> user_observers_;
  bool user_controller_ = false;
};

}  // namespace

std::unique_ptr<Scenario> prepare_stand(const RunConfig& config, const std::filesystem::path& config_path) {
  return std::make_unique<StandScenario>(config, config_path);
}

}  // namespace quadsim::app
