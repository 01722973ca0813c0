// What the robot scenarios (stand, locomotion) share beside the loop: the
// public API's state and command (include/quadsim/state.h) from and to the
// app's, the user's observers in a loop, and the user's controller in place
// of the built-in one.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "app/simulate.h"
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
    out.torques = from_public(user_->compute(to_public(state), to_public(command)));
    return out;
  }

 private:
  Builtin& builtin_;
  quadsim::Controller* user_;
};

}  // namespace quadsim::app
