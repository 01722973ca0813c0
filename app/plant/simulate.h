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
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace quadsim::app {

// Why a run ended before its last step.
struct Stop {
  enum class Kind { kFell, kDiverged, kInterrupted, kObserver } kind = Kind::kFell;  // kInterrupted: a stop signal or a request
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

// The loop, one step at a time: the state is observed, checked, controlled
// and stepped. It owns stopping: a divergence, an observer's Stop (a fall, a
// foot far off its reference) or an interrupt (`interrupted` returns why, or
// nothing) ends it, with or without a log.
template <class Plant, class Schedule, class Controller, class StepT>
class Loop {
 public:
  Loop(Plant& plant, Schedule& schedule, Controller& controller) : plant_(plant), schedule_(schedule), controller_(controller) {}

  // Observers see steps in the order added.
  void add(Observer<StepT>* observer) { observers_.push_back(observer); }
  void set_interrupt_check(std::function<std::optional<std::string>()> check) { interrupted_ = std::move(check); }

  // Observes and controls the present state, then steps the plant; a stop
  // found before the step leaves the plant where it is.
  std::optional<Stop> step() {
    using Clock = std::chrono::steady_clock;
    Clock::time_point t0 = Clock::now();
    // One read of the truth serves the divergence check and the step.
    const auto truth = plant_.state();
    if (auto stop = check(truth)) return stop;
    const auto command = schedule_.at(truth.time_s);
    const auto seen = plant_.sense(truth);
    const auto output = controller_.compute(seen, command);
    result_.timing.controller_s += lap(t0);
    const StepT step{result_.steps, truth, seen, command, output};
    std::optional<Stop> stop;
    for (Observer<StepT>* o : observers_)
      if (auto s = o->on_step(step); s && !stop) stop = std::move(s);
    result_.timing.observers_s += lap(t0);
    if (!stop && interrupted_)
      if (auto why = interrupted_()) stop = Stop{Stop::Kind::kInterrupted, *why};
    if (stop) return result_.stop = std::move(stop);
    plant_.step(output.torques);
    result_.timing.plant_s += lap(t0);
    ++result_.steps;
    return std::nullopt;
  }
  // The divergence check of the state reached (a run's last state is checked, not controlled).
  std::optional<Stop> check() { return check(plant_.state()); }
  const LoopResult& result() const { return result_; }

 private:
  template <class State>
  std::optional<Stop> check(const State& truth) {
    result_.sim_time_s = truth.time_s;
    if (auto where = plant_.divergence(truth)) return result_.stop = Stop{Stop::Kind::kDiverged, *where};
    return std::nullopt;
  }
  static double lap(std::chrono::steady_clock::time_point& t0) {
    const auto t1 = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(t1 - t0).count();
    t0 = t1;
    return s;
  }
  Plant& plant_;
  Schedule& schedule_;
  Controller& controller_;
  std::vector<Observer<StepT>*> observers_;
  std::function<std::optional<std::string>()> interrupted_;
  LoopResult result_;
};

// Steps until `steps` physics steps have been taken or something stops the
// run; the final state is checked for divergence only.
template <class Plant, class Schedule, class Controller, class StepT>
LoopResult simulate(Plant& plant, Schedule schedule, Controller& controller, long steps,
                    std::span<Observer<StepT>* const> observers) {
  Loop<Plant, Schedule, Controller, StepT> loop(plant, schedule, controller);
  for (Observer<StepT>* o : observers) loop.add(o);
  while (loop.result().steps < steps)
    if (loop.step()) return loop.result();
  loop.check();
  return loop.result();
}

}  // namespace quadsim::app
