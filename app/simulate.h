// The one simulation loop (MuJoCo's mj_step, Drake's Simulator with a
// monitor): it steps any plant under any controller and hands every step to
// observers (the CSV log, the video, the statistics, the progress line).
//
// A plant provides
//   State state() const;                                  // the truth, with its time_s
//   std::optional<std::string> divergence(const State&) const;  // non-finite or exploding: where
//   State sense(const State& truth);                      // what the controller is given
//   void step(const Torques& torques);                    // one physics step
// a schedule provides `Command at(double time_s) const`, and the controller
// `Output compute(const State&, const Command&)` with Output::torques
// (controllers/controller.h). An observer may stop the run (a fall, a foot
// far off its reference) by returning a Stop from on_step.
#pragma once

#include <chrono>
#include <optional>
#include <span>
#include <string>

namespace quadsim::app {

// Why a run ended before its last step.
struct Stop {
  enum class Kind { kFell, kDiverged, kInterrupted } kind = Kind::kFell;  // kInterrupted: a stop signal
  std::string where;
};

// One step as observers see it: all of it refers to this step's state.
template <class State, class Command, class Output>
struct Step {
  long index = 0;
  const State& truth;
  const State& seen;       // what the controller was given (truth plus any sensor noise)
  const Command& command;
  const Output& output;    // torques and the controller's diagnostics
};

template <class StepT>
class Observer {
 public:
  virtual ~Observer() = default;
  virtual std::optional<Stop> on_step(const StepT& step) = 0;
};

// Wall time per part of the loop, s.
struct LoopTiming {
  double controller_s = 0.0;
  double plant_s = 0.0;
  double observers_s = 0.0;
};

struct LoopResult {
  long steps = 0;          // physics steps taken
  double sim_time_s = 0.0; // time of the last state seen
  std::optional<Stop> stop;
  LoopTiming timing;
};

// Steps until `steps` physics steps have been taken or something stops the
// run. Observers see each state a control was computed from (steps of them);
// the final state is checked for divergence only.
template <class Plant, class Schedule, class Controller, class StepT>
LoopResult simulate(Plant& plant, const Schedule& schedule, Controller& controller, long steps,
                    std::span<Observer<StepT>* const> observers) {
  using Clock = std::chrono::steady_clock;
  auto lap = [](Clock::time_point& t0) {
    const Clock::time_point t1 = Clock::now();
    const double s = std::chrono::duration<double>(t1 - t0).count();
    t0 = t1;
    return s;
  };
  LoopResult result;
  for (long k = 0;; ++k) {
    Clock::time_point t0 = Clock::now();
    const auto truth = plant.state();
    result.sim_time_s = truth.time_s;
    if (auto where = plant.divergence(truth)) {
      result.stop = Stop{Stop::Kind::kDiverged, *where};
      break;
    }
    if (k == steps) break;  // the final state is checked, not controlled
    const auto command = schedule.at(truth.time_s);
    const auto seen = plant.sense(truth);
    const auto output = controller.compute(seen, command);
    result.timing.controller_s += lap(t0);
    const StepT step{k, truth, seen, command, output};
    for (Observer<StepT>* o : observers)
      if (auto stop = o->on_step(step); stop && !result.stop) result.stop = std::move(stop);
    result.timing.observers_s += lap(t0);
    if (result.stop) break;
    plant.step(output.torques);
    result.timing.plant_s += lap(t0);
    result.steps = k + 1;
  }
  return result;
}

}  // namespace quadsim::app
