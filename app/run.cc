#include "app/run.h"

#include <cmath>
#include <cstdio>

#include "app/scenarios.h"
#include "core/rotation.h"

namespace quadsim::app {
namespace {

constexpr std::array<const char*, kJointsPerLeg> kJointLabels = {"abduction", "hip", "knee"};
// Beyond these the simulation has exploded, whatever the controller.
constexpr double kMaxJointAngle_rad = 1e3;
constexpr double kMaxJointRate_rps = 1e3;
constexpr double kMaxBaseSpeed_mps = 1e2;
constexpr double kMaxBaseDistance_m = 1e3;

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

std::optional<std::string> find_divergence(const RobotState& s, const sim::RobotConfig& robot) {
  auto bad = [](double x, double limit) { return !std::isfinite(x) || std::abs(x) > limit; };
  char buf[160];
  for (Leg leg : kAllLegs) {
    const LegState& ls = s.legs[index(leg)];
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      if (bad(ls.q[k], kMaxJointAngle_rad) || bad(ls.qd[k], kMaxJointRate_rps)) {
        std::snprintf(buf, sizeof buf, "joint %s: angle %g rad, rate %g rad/s", robot.legs[index(leg)].joints[k].c_str(),
                      ls.q[k], ls.qd[k]);
        return std::string(buf);
      }
    }
  }
  for (int i = 0; i < 3; ++i) {
    if (bad(s.base.p_W[i], kMaxBaseDistance_m) || bad(s.base.v_W[i], kMaxBaseSpeed_mps)) {
      std::snprintf(buf, sizeof buf, "base: position (%g, %g, %g) m, velocity (%g, %g, %g) m/s", s.base.p_W.x(),
                    s.base.p_W.y(), s.base.p_W.z(), s.base.v_W.x(), s.base.v_W.y(), s.base.v_W.z());
      return std::string(buf);
    }
  }
  if (!s.base.R_WB.coeffs().allFinite()) return std::string("base: orientation is not finite");
  return std::nullopt;
}

RunResult run_scenario(const RunConfig& config, const RunOptions& options) {
  // scenario is a Choice, so one of these matches.
  if (config.scenario == "stand") return run_stand(config, options);
  if (config.scenario == "swing_leg") return run_swing_leg(config, options);
  if (config.scenario == "locomotion") return run_locomotion(config, options);
  throw input_error(options.config_path.string(), "scenario", "value '" + config.scenario + "' has no runner");
}

}  // namespace quadsim::app
