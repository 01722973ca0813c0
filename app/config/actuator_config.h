// The scenario's `actuators` section: what stands between the controller's
// command and the joints (sim/actuator.h). The defaults are today's ideal
// actuator with no delay, so existing runs are unchanged.
#pragma once

#include <optional>

#include "core/schema.h"
#include "core/types.h"

namespace quadsim::app {

// ideal: the robot's torque_limit_Nm and velocity_limit_rps clamp the command
// (sim::Quadruped::limited); motor: the robot YAML's motor section (its curve,
// current limit and gearbox friction, sim::motor_output_torque).
enum class ActuatorModel { kIdeal, kMotor };
inline const config::Names<ActuatorModel> kActuatorModelNames{
    {{ActuatorModel::kIdeal, "ideal"}, {ActuatorModel::kMotor, "motor"}}};

struct ActuatorsConfig {
  ActuatorModel model = ActuatorModel::kIdeal;
  // The command reaches the motors this much later: round(latency_s / physics.dt_s) physics steps.
  double latency_s = 0.0;
  // The low-level loop (the hybrid command's PD) runs at this rate, holding its
  // torque between ticks; unset: every physics step. It cannot run faster than
  // the physics (it sees no state in between): 1 / rate_hz must be a whole number of physics steps.
  std::optional<double> loop_rate_hz;
  // motor only: replaces the robot's motor torque_limit_Nm (the current limit), per joint.
  std::optional<Vec3> torque_limit_Nm;
  template <class V> void visit(V& v) {
    v("model", model, kActuatorModelNames, "ideal: the robot's limits clamp the command; motor: the robot's motor section");
    v("latency_s", latency_s, config::between(0.0, 1.0), "the command reaches the motors this much later (rounded to physics steps)");
    v("loop_rate_hz", loop_rate_hz, config::between(1.0, 1e5), "rate of the low-level PD loop; unset: every physics step");
    v("torque_limit_Nm", torque_limit_Nm, config::positive(), "motor: replaces the robot's motor torque_limit_Nm, per joint");
  }
};

}  // namespace quadsim::app
