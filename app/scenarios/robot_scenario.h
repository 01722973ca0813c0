// What the robot scenarios (stand, locomotion) share beside the loop: the
// public API's state and command (include/quadsim/state.h) from and to the
// app's, the user's observers in a loop, and the user's controller in place
// of the built-in one.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/scenarios/observers.h"
#include "app/plant/quadruped_plant.h"
#include "app/run/run_common.h"
#include "app/scenarios/scenario.h"
#include "app/plant/simulate.h"
#include "core/types.h"
#include "quadsim/controller.h"
#include "quadsim/observer.h"
#include "quadsim/state.h"

namespace quadsim::app {

quadsim::State to_public(const RobotState& state);
// The base and the joints of a public state (the rest are outputs of a step).
RobotState from_public(const quadsim::State& state);
quadsim::MotionCommand to_public(const Command& command);
RobotCommand from_public(const Vector12& torques);
// A user's hybrid command (throws InputError naming the field and joint of a non-finite or negative-gain entry).
RobotCommand from_public(const quadsim::JointCommand& command);

// A user's observer seeing a loop's steps; its true return stops the loop.
template <class StepT>
class UserObserver final : public Observer<StepT> {
 public:
  explicit UserObserver(std::shared_ptr<quadsim::Observer> observer) : observer_(std::move(observer)) {}
  std::optional<Stop> on_step(const StepT& step) override {
    if (observer_->on_step(to_public(step.truth), to_public(step.command)))
      return Stop{Stop::Kind::kObserver, "an observer asked to stop"};
    return std::nullopt;
  }

 private:
  std::shared_ptr<quadsim::Observer> observer_;
};

// The loop's controller: the scenario's built-in one, or the user's for all
// four legs (whose output has the torques and no diagnostics of the built-in's).
template <class Builtin, class Output>
class ControllerSlot {
 public:
  ControllerSlot(Builtin& builtin, quadsim::Controller* user) : builtin_(builtin), user_(user) {}
  Output compute(const RobotState& state, const Command& command) {
    if (!user_) return builtin_.compute(state, command);
    Output out{};
    out.torques = from_public(user_->command(to_public(state), to_public(command)));
    return out;
  }

 private:
  Builtin& builtin_;
  quadsim::Controller* user_;
};

// A robot scenario's loop and the parts every such scenario wires the same
// way: the quadruped and its plant, the controller slot, the out directory,
// the video recorder, the progress line and the user's observers. A scenario
// derives from it and adds its setup, its evaluator, its log rows and its
// summary (app/scenarios/scenario_stand.cc, app/scenarios/scenario_locomotion.cc).
template <class ControllerT, class OutputT, class ScheduleT>
class RobotScenario : public Scenario {
 public:
  using StepT = Step<RobotState, Command, OutputT>;

  RobotScenario(const RunConfig& config, const std::filesystem::path& config_path, std::unique_ptr<sim::Quadruped> quadruped,
                std::vector<PushConfig> pushes)
      : config_(config),
        file_(config_path.string()),
        quadruped_(std::move(quadruped)),
        plant_(*quadruped_, std::move(pushes), sensing_setup(config), config.seed, config.actuators, config.faults, file_) {}

  void add_user_observer(std::shared_ptr<quadsim::Observer> observer) override {
    attach(std::make_unique<UserObserver<StepT>>(std::move(observer)));
  }
  std::optional<Stop> step() override { return loop_->step(); }
  std::optional<Stop> check() override { return loop_->check(); }
  const LoopResult& loop() const override { return loop_->result(); }
  double time_s() const override { return quadruped_->time_s(); }
  RobotState truth() const override { return quadruped_->state(); }
  void apply_push(const Vec3& force_W, double duration_s, const Vec3& point_B) override {
    plant_.add_push({quadruped_->time_s(), duration_s, force_W, point_B});
  }
  void set_state(const RobotState& state) override {
    quadruped_->set_state(state);
    plant_.restart_sensing();  // the estimator starts from the state set, not from a jump
  }
  const sim::Quadruped& quadruped() const override { return *quadruped_; }

 protected:
  using Append = typename LogObserver<StepT>::Append;
  using Latch = typename LogObserver<StepT>::Latch;
  using Overlay = typename VideoObserver<StepT>::Overlay;

  // The first part of start(): the out directory (locked, config.resolved.yaml
  // written) and the recorder, the robot at its start, the loop.
  void begin(const UserParts& user, const RunOptions* outputs, ControllerT& builtin, ScheduleT& schedule) {
    if (outputs) {
      out_lock_.emplace(prepare_out_dir(config_, *outputs));
      recorder_ = std::make_unique<render::Recorder>(config_.video, outputs->out_dir, quadruped_->physics(), config_.duration_s);
    }
    reset_to_start(*quadruped_, config_, file_);
    user_controller_ = user.controller != nullptr;
    slot_ = std::make_unique<Slot>(builtin, user.controller.get());
    loop_ = std::make_unique<LoopT>(plant_, schedule, *slot_);
    loop_->set_interrupt_check(user.interrupted);
  }
  // With outputs: log.csv at the log rate and the video.
  // A scenario's channels are followed by one per fault (app/config/faults.h), if any.
  void add_outputs(const RunOptions* outputs, std::vector<std::string> channels, Append append, Latch latch, Overlay overlay) {
    if (!outputs) return;
    for (std::string& c : fault_channels(config_.faults)) channels.push_back(std::move(c));
    Append with_faults = [this, append = std::move(append)](const StepT& step, std::vector<double>& row) {
      append(step, row);
      if (config_.faults.empty()) return;
      for (double flag : plant_.take_fault_flags()) row.push_back(flag);
    };
    auto log = std::make_unique<LogObserver<StepT>>(outputs->out_dir / "log.csv", std::move(channels),
                                                    log_decimation(config_.log.rate_hz, config_.physics.dt_s),
                                                    std::move(with_faults), std::move(latch));
    log_ = log.get();
    attach(std::move(log));
    attach(std::make_unique<VideoObserver<StepT>>(*recorder_, *quadruped_, std::move(overlay)));
  }
  // The last part of start(): the progress line and the user's observers.
  void end(const UserParts& user) {
    if (user.progress) {
      progress_ = std::make_unique<Progress>(true, config_.duration_s);
      attach(std::make_unique<ProgressObserver<StepT>>(*progress_));
    }
    for (const auto& o : user.observers) add_user_observer(o);
  }
  void attach(std::unique_ptr<Observer<StepT>> observer) {
    loop_->add(observer.get());
    observers_.push_back(std::move(observer));
  }
  void attach(Observer<StepT>& observer) { loop_->add(&observer); }
  // The summary's `actuators` and `faults` (each fault's target, type and the times it acted).
  void add_actuation(Summary& s) const {
    s["actuators"] = plant_.actuators_summary();
    s["faults"] = faults_summary(plant_.faults(), plant_.fault_records());
  }
  // Ends the progress line and, with outputs, puts the log on disk and ends
  // the video (its keys into the summary).
  bool finish_log_and_video(Summary& s, const RunOptions* outputs) {
    if (progress_) progress_->done();
    if (!outputs) return false;
    if (log_) log_->sync();
    s["video"] = recorder_->finish();
    return recorder_->video_failed();
  }

  RunConfig config_;
  std::string file_;
  std::unique_ptr<sim::Quadruped> quadruped_;
  QuadrupedPlant plant_;
  bool user_controller_ = false;

 private:
  using Slot = ControllerSlot<ControllerT, OutputT>;
  using LoopT = Loop<QuadrupedPlant, ScheduleT, Slot, StepT>;
  std::optional<OutDirLock> out_lock_;
  std::unique_ptr<render::Recorder> recorder_;
  LogObserver<StepT>* log_ = nullptr;  // one of observers_, with outputs
  std::unique_ptr<Slot> slot_;
  std::unique_ptr<LoopT> loop_;
  std::unique_ptr<Progress> progress_;
  std::vector<std::unique_ptr<Observer<StepT>>> observers_;
};

}  // namespace quadsim::app
