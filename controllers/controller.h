// The one controller contract, shared by the stand controller, the
// locomotion controller and the single-leg swing experiment:
//
//   Output out = controller.compute(state, command);
//
// The state is what the controller may know (with its time), the command is
// everything it is told at this step (core/types.h), and the output carries
// the joint torques in `torques` plus what the controller did at this step
// (its diagnostics), which observers read. A controller reads no clock and no
// globals; it may keep internal state between calls (filters, warm starts),
// so the same sequence of inputs always gives the same outputs.
#pragma once

#include <concepts>

namespace quadsim {

template <class C, class State, class Cmd>
concept ControllerFor = requires(C c, const State& state, const Cmd& command) {
  c.compute(state, command).torques;
};

}  // namespace quadsim
