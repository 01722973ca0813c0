// The one controller interface: state, command and time in; joint torques out.
//
// A controller reads no clock and no globals; everything it needs comes in as
// arguments. It may keep internal state between calls (filters, warm starts),
// so the same sequence of inputs always gives the same outputs.
#pragma once

#include "core/types.h"

namespace quadsim {

class Controller {
 public:
  virtual ~Controller() = default;
  // Called once per physics step. time_s equals state.time_s in normal use.
  virtual RobotCommand compute(const RobotState& state, const Command& command, double time_s) = 0;
};

}  // namespace quadsim
