#include "app/scenarios/robot_scenario.h"

#include <cmath>

#include "app/config/config_io.h"
#include "core/gait.h"
#include "core/input_error.h"

namespace quadsim::app {

quadsim::State to_public(const RobotState& s) {
  quadsim::State p;
  p.t = s.time_s;
  p.base_position = s.base.p_W;
  p.base_quaternion = Eigen::Vector4d(s.base.R_WB.w(), s.base.R_WB.x(), s.base.R_WB.y(), s.base.R_WB.z());
  p.base_velocity = s.base.v_W;
  p.base_angular_velocity = s.base.omega_W;
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    const LegState& ls = s.legs[l];
    const int row = static_cast<int>(l);
    p.q.segment<3>(3 * row) = ls.q;
    p.qd.segment<3>(3 * row) = ls.qd;
    p.tau.segment<3>(3 * row) = ls.tau;
    p.contacts[l] = ls.contact;
    p.foot_forces.row(row) = ls.f_contact_W.transpose();
    p.foot_positions.row(row) = ls.p_foot_W.transpose();
  }
  return p;
}

RobotState from_public(const quadsim::State& p) {
  RobotState s;
  s.time_s = p.t;
  s.base.p_W = p.base_position;
  s.base.R_WB = Quat(p.base_quaternion[0], p.base_quaternion[1], p.base_quaternion[2], p.base_quaternion[3]);
  s.base.v_W = p.base_velocity;
  s.base.omega_W = p.base_angular_velocity;
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    s.legs[l].q = p.q.segment<3>(3 * static_cast<int>(l));
    s.legs[l].qd = p.qd.segment<3>(3 * static_cast<int>(l));
  }
  return s;
}

quadsim::MotionCommand to_public(const Command& c) {
  quadsim::MotionCommand p;
  p.vx = c.vx_mps;
  p.vy = c.vy_mps;
  p.wz = c.wz_rps;
  p.body_height = c.body_height_m;
  p.body_pitch = c.body_pitch_rad;
  if (c.gait) p.gait = c.gait->name;
  return p;
}

RobotCommand from_public(const Vector12& torques) {
  RobotCommand out;
  for (std::size_t l = 0; l < kNumLegs; ++l) out[l].tau = torques.segment<3>(3 * static_cast<int>(l));
  return out;
}

RobotCommand from_public(const quadsim::JointCommand& c) {
  // A NaN would reach the physics; a negative gain pushes the joint away from its target.
  const std::pair<const char*, const Vector12*> fields[] = {
      {"q_des", &c.q_des}, {"qd_des", &c.qd_des}, {"kp", &c.kp}, {"kd", &c.kd}, {"tau_ff", &c.tau_ff}};
  for (const auto& [field, v] : fields)
    for (int j = 0; j < quadsim::kJointCount; ++j) {
      const bool gain = field[0] == 'k';
      if (!std::isfinite((*v)[j]) || (gain && (*v)[j] < 0.0))
        throw input_error("controller", std::string("JointCommand.") + field + "[" + std::to_string(j) + "]",
                          "value " + config::number_text((*v)[j]) + ", expected a finite number" + (gain ? " >= 0" : ""));
    }
  RobotCommand out;
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    const int i = 3 * static_cast<int>(l);
    out[l].tau = c.tau_ff.segment<3>(i);
    out[l].q_des = c.q_des.segment<3>(i);
    out[l].qd_des = c.qd_des.segment<3>(i);
    out[l].kp = c.kp.segment<3>(i);
    out[l].kd = c.kd.segment<3>(i);
  }
  return out;
}

}  // namespace quadsim::app
