#include "sim/actuator.h"

#include <algorithm>
#include <cmath>

#include "core/input_error.h"

namespace quadsim::sim {
namespace {

// The accepted forms of a robot's motor section, for messages.
constexpr const char* kMotorForms =
    "motor: {stall_torque_Nm: [a, h, k], no_load_speed_rps: [a, h, k], torque_limit_Nm: [a, h, k]} or "
    "motor: {torque_constant_Nm_per_A: kt, resistance_ohm: R, gear_ratio: [a, h, k], bus_voltage_V: V, current_limit_A: I} "
    "(abduction, hip, knee; coulomb_friction_Nm and viscous_friction_Nms_per_rad optional with either)";

}  // namespace

void MotorSheet::check(const std::string& file) const {
  const bool curve = stall_torque_Nm || no_load_speed_rps || torque_limit_Nm;
  const bool electrical = torque_constant_Nm_per_A || resistance_ohm || gear_ratio || bus_voltage_V || current_limit_A;
  const bool curve_complete = stall_torque_Nm && no_load_speed_rps && torque_limit_Nm;
  const bool electrical_complete = torque_constant_Nm_per_A && resistance_ohm && gear_ratio && bus_voltage_V && current_limit_A;
  if (curve == electrical || (curve && !curve_complete) || (electrical && !electrical_complete))
    throw input_error(file, "motor", std::string(curve && electrical ? "mixes the two forms" : "is incomplete") +
                                         "; expected " + kMotorForms);
}

std::array<MotorParams, kJointsPerLeg> MotorSheet::joint_motors() const {
  std::array<MotorParams, kJointsPerLeg> out{};
  for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
    const int i = static_cast<int>(k);
    MotorParams& p = out[k];
    if (stall_torque_Nm) {
      p.stall_torque_Nm = (*stall_torque_Nm)[i];
      p.no_load_speed_rps = (*no_load_speed_rps)[i];
      p.torque_limit_Nm = (*torque_limit_Nm)[i];
    } else {
      p = motor_from_electrical(*torque_constant_Nm_per_A, *resistance_ohm, (*gear_ratio)[i], *bus_voltage_V, *current_limit_A);
    }
    p.coulomb_friction_Nm = coulomb_friction_Nm[i];
    p.viscous_friction_Nms_per_rad = viscous_friction_Nms_per_rad[i];
  }
  return out;
}

MotorParams motor_from_electrical(double kt_Nm_per_A, double resistance_ohm, double gear_ratio, double bus_voltage_V,
                                  double current_limit_A) {
  MotorParams m;
  m.stall_torque_Nm = gear_ratio * kt_Nm_per_A * bus_voltage_V / resistance_ohm;
  m.no_load_speed_rps = bus_voltage_V / (kt_Nm_per_A * gear_ratio);
  m.torque_limit_Nm = gear_ratio * kt_Nm_per_A * current_limit_A;
  return m;
}

TorqueRange winding_torque_range(const MotorParams& m, double qd) {
  // The back-EMF takes stall / no_load per rad/s off the voltage-limited torque, both ways.
  const double back_emf_Nm = m.stall_torque_Nm * qd / m.no_load_speed_rps;
  return {std::max(-m.torque_limit_Nm, -m.stall_torque_Nm - back_emf_Nm),
          std::min(m.torque_limit_Nm, m.stall_torque_Nm - back_emf_Nm)};
}

double friction_torque(const MotorParams& m, double qd) {
  const double sign = qd > 0.0 ? 1.0 : (qd < 0.0 ? -1.0 : 0.0);
  return -m.viscous_friction_Nms_per_rad * qd - m.coulomb_friction_Nm * sign;
}

double motor_output_torque(const MotorParams& m, double tau_desired, double qd, double factor) {
  const TorqueRange r = winding_torque_range(m, qd);
  // Past the no-load speed the range is empty (upper < lower): the windings can only brake.
  const double windings = r.upper_Nm >= r.lower_Nm ? std::clamp(tau_desired, r.lower_Nm, r.upper_Nm)
                                                   : (qd > 0.0 ? r.upper_Nm : r.lower_Nm);
  return factor * windings + friction_torque(m, qd);
}

Vec3 hybrid_torque(const LegCommand& c, const Vec3& q, const Vec3& qd) {
  Vec3 tau = c.tau;
  for (int k = 0; k < 3; ++k)
    if (c.kp[k] != 0.0 || c.kd[k] != 0.0) tau[k] += c.kp[k] * (c.q_des[k] - q[k]) + c.kd[k] * (c.qd_des[k] - qd[k]);
  return tau;
}

RobotCommand CommandDelay::push(const RobotCommand& command) {
  if (delay_steps_ == 0) return command;
  fifo_.push_back(command);
  if (fifo_.size() <= delay_steps_) return RobotCommand{};
  RobotCommand out = fifo_.front();
  fifo_.pop_front();
  return out;
}

}  // namespace quadsim::sim
