// The locomotion scenario's log.csv: its channels beyond the robot state
// (app/run/run.h state_channels) and how a step fills them.
#pragma once

#include <string>
#include <vector>

#include "controllers/locomotion/locomotion_controller.h"
#include "core/types.h"

namespace quadsim::app {

// The channels after state_channels(): command, references, MPC events, what
// the controller was given, per-leg phases, forces and references, disturbances.
std::vector<std::string> locomotion_channels();

// Events of single steps since the last logged row: at a 100 Hz log and 1 kHz
// physics, a 1 ms contact event or a 40 Hz MPC solve would otherwise show in
// a row only when it falls on a logged step.
struct EventsSinceRow {
  int mpc_solves = 0;
  int mpc_iterations = 0;
  PerLeg<bool> early{};
  PerLeg<bool> lost{};
  Vec3 push_W = Vec3::Zero();  // the push of largest norm
  void add_push(const Vec3& f_W) {
    if (f_W.norm() > push_W.norm()) push_W = f_W;
  }
  void add(const LocomotionDiagnostics& d);
};

// The command, the controller's diagnostics and the events since the last row, in channel order.
void append_diagnostics(const Command& cmd, const RobotState& seen, const LocomotionDiagnostics& d,
                        EventsSinceRow& events, std::vector<double>& row);

}  // namespace quadsim::app
