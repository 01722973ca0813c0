// Your own observer of a simulation: a monitor (Drake) that sees each step
// and may stop the run, as quadsim's own outputs do.
#pragma once

#include "quadsim/state.h"

namespace quadsim {

// Sees every step of a simulation: the true state a control was computed
// from and the command in force. Returning true stops the simulation.
class Observer {
 public:
  virtual ~Observer() = default;
  virtual bool on_step(const State& truth, const MotionCommand& command) = 0;
};

}  // namespace quadsim
