#include "app/run/run.h"
#include "core/input_error.h"

#include "core/rotation.h"

namespace quadsim::app {
namespace {

constexpr std::array<const char*, kJointsPerLeg> kJointLabels = {"abduction", "hip", "knee"};

}  // namespace

std::vector<std::string> state_channels() {
  std::vector<std::string> c = {"time_s",        "base_x_m",       "base_y_m",      "base_z_m",
                                "base_roll_rad", "base_pitch_rad", "base_yaw_rad",  "base_vx_mps",
                                "base_vy_mps",   "base_vz_mps",    "base_wx_rps",   "base_wy_rps",
                                "base_wz_rps"};
  for (Leg leg : kAllLegs) {
    const std::string l(name(leg));
    for (const char* j : kJointLabels) {
      c.push_back(l + "_" + j + "_q_rad");
      c.push_back(l + "_" + j + "_qd_rps");
      c.push_back(l + "_" + j + "_tau_Nm");
    }
    c.push_back(l + "_contact_bool");
    for (const char* axis : {"x", "y", "z"}) c.push_back(l + "_f" + axis + "_N");
    for (const char* axis : {"x", "y", "z"}) c.push_back(l + "_foot_" + axis + "_m");
  }
  return c;
}

void append_state(const RobotState& s, std::vector<double>& row) {
  const Vec3 rpy = rpy_from_rotation(s.base.R_WB.toRotationMatrix());
  row.push_back(s.time_s);
  for (int i = 0; i < 3; ++i) row.push_back(s.base.p_W[i]);
  for (int i = 0; i < 3; ++i) row.push_back(rpy[i]);
  for (int i = 0; i < 3; ++i) row.push_back(s.base.v_W[i]);
  for (int i = 0; i < 3; ++i) row.push_back(s.base.omega_W[i]);
  for (const LegState& ls : s.legs) {
    for (int k = 0; k < 3; ++k) {
      row.push_back(ls.q[k]);
      row.push_back(ls.qd[k]);
      row.push_back(ls.tau[k]);
    }
    row.push_back(ls.contact ? 1.0 : 0.0);
    for (int i = 0; i < 3; ++i) row.push_back(ls.f_contact_W[i]);
    for (int i = 0; i < 3; ++i) row.push_back(ls.p_foot_W[i]);
  }
}

}  // namespace quadsim::app
