// The joint actuators between a controller's command and the physics: the
// hybrid command of the Unitree SDKs (core/types.h LegCommand), an ideal
// actuator (today's clamp) or a geared DC motor (torque-speed curve, current
// limit, gearbox friction) behind a low-level PD loop, and the command delay.
// No Bullet here: the plant (app/plant/quadruped_plant.cc) feeds the torques to sim::Quadruped.
#pragma once

#include <array>
#include <cstddef>
#include <deque>
#include <optional>
#include <string>

#include "core/schema.h"
#include "core/types.h"

namespace quadsim::sim {

// One joint's motor as seen at the joint (after the gearbox), SI units.
// The DC-motor line: at joint rate qd the windings can give at most
// tau_stall (1 - qd / qd_no_load) in the direction of qd and
// -tau_stall (1 + qd / qd_no_load) against it (the bus voltage minus the back-EMF
// over the winding resistance), and never more than the current limit
// torque_limit either way. Friction then takes viscous qd and Coulomb sgn(qd).
struct MotorParams {
  double stall_torque_Nm = 0.0;      // at qd = 0 with the full bus voltage
  double no_load_speed_rps = 0.0;    // where the curve reaches zero torque
  double torque_limit_Nm = 0.0;      // the current limit times the torque constant and the gear ratio
  double coulomb_friction_Nm = 0.0;  // gearbox dry friction, against the motion
  double viscous_friction_Nms_per_rad = 0.0;
};

// The curve's two ends from the electrical figures (a DC motor with torque
// constant = back-EMF constant in SI units): stall torque N kt V / R, no-load
// speed V / (kt N), both at the joint.
MotorParams motor_from_electrical(double torque_constant_Nm_per_A, double resistance_ohm, double gear_ratio,
                                  double bus_voltage_V, double current_limit_A);

// The robot YAML's `motor` section: a data sheet in one of two forms, the
// curve's ends (stall_torque_Nm, no_load_speed_rps, torque_limit_Nm) or the
// electrical figures (torque_constant_Nm_per_A, resistance_ohm, gear_ratio,
// bus_voltage_V, current_limit_A), which joint_motors() turns into each
// joint's MotorParams (abduction, hip, knee). A sheet, not the model: the
// electrical form has no per-joint curve until converted.
struct MotorSheet {
  std::optional<Vec3> stall_torque_Nm;
  std::optional<Vec3> no_load_speed_rps;
  std::optional<Vec3> torque_limit_Nm;  // the current limit at the joint; with the curve's ends
  std::optional<double> torque_constant_Nm_per_A;
  std::optional<double> resistance_ohm;
  std::optional<Vec3> gear_ratio;
  std::optional<double> bus_voltage_V;
  std::optional<double> current_limit_A;
  Vec3 coulomb_friction_Nm = Vec3::Zero();
  Vec3 viscous_friction_Nms_per_rad = Vec3::Zero();
  template <class V> void visit(V& v) {
    using config::non_negative;
    using config::positive;
    v("stall_torque_Nm", stall_torque_Nm, positive(), "torque at zero speed, per joint (with no_load_speed_rps: the curve's ends)");
    v("no_load_speed_rps", no_load_speed_rps, positive(), "joint speed at zero torque, per joint");
    v("torque_limit_Nm", torque_limit_Nm, positive(), "the current limit as a joint torque, per joint (with the curve's ends)");
    v("torque_constant_Nm_per_A", torque_constant_Nm_per_A, positive(), "motor torque per ampere (electrical figures)");
    v("resistance_ohm", resistance_ohm, positive(), "winding resistance (electrical figures)");
    v("gear_ratio", gear_ratio, positive(), "gearbox ratio, per joint (electrical figures)");
    v("bus_voltage_V", bus_voltage_V, positive(), "supply voltage (electrical figures)");
    v("current_limit_A", current_limit_A, positive(), "drive current limit (electrical figures)");
    v("coulomb_friction_Nm", coulomb_friction_Nm, non_negative(), "gearbox Coulomb friction at the joint, per joint");
    v("viscous_friction_Nms_per_rad", viscous_friction_Nms_per_rad, non_negative(), "gearbox viscous friction at the joint, per joint");
  }
  // Throws InputError "<file>: motor: ..." unless exactly one form is given, complete.
  void check(const std::string& file) const;
  // Each joint's motor (abduction, hip, knee); the sheet has passed check().
  std::array<MotorParams, kJointsPerLeg> joint_motors() const;
};

// The windings' torque range at joint rate qd, before friction: [lower, upper].
struct TorqueRange {
  double lower_Nm = 0.0;
  double upper_Nm = 0.0;
};
TorqueRange winding_torque_range(const MotorParams& motor, double qd_rps);
// The friction torque at qd (negative for qd > 0; zero at rest).
double friction_torque(const MotorParams& motor, double qd_rps);
// The torque at the joint for a desired torque at rate qd: the desired torque
// clamped to the winding range, scaled by `factor` (a torque_factor fault; 1
// otherwise), plus the friction. Every output lies in
// [factor lower + friction, factor upper + friction] of winding_torque_range at qd.
double motor_output_torque(const MotorParams& motor, double tau_desired_Nm, double qd_rps, double factor = 1.0);

// The hybrid command's torque at the present joint state: tau_ff + kp (q_des - q)
// + kd (qd_des - qd), per joint. A joint with kp = kd = 0 gets tau_ff exactly
// (not tau_ff + 0: that would turn a -0 into +0 and a log's bytes with it).
Vec3 hybrid_torque(const LegCommand& command, const Vec3& q, const Vec3& qd);

// The commands' delay line at the physics rate: push() the controller's
// command of this step, get back the one of `delay_steps` steps ago. Until
// that many commands have come in, it gives the zero command (the motors
// have been told nothing yet, as a robot's first milliseconds).
class CommandDelay {
 public:
  explicit CommandDelay(std::size_t delay_steps) : delay_steps_(delay_steps) {}
  RobotCommand push(const RobotCommand& command);
  std::size_t delay_steps() const { return delay_steps_; }

 private:
  std::size_t delay_steps_;
  std::deque<RobotCommand> fifo_;
};

}  // namespace quadsim::sim
