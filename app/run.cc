#include "app/run.h"
#include "core/input_error.h"

#include "app/scenario.h"
#include "app/simulation_impl.h"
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

std::unique_ptr<Scenario> prepare(const RunConfig& config, const std::filesystem::path& config_path) {
  for (const auto& [kind, prepare_kind] : kScenarioKinds)
    if (kind == config.scenario) return prepare_kind(config, config_path);
  throw std::logic_error("scenario kind without an entry in kScenarioKinds (app/scenario.h)");
}

RunResult run_scenario(const RunConfig& config, const RunOptions& options) {
  quadsim::SimulationOptions o;
  o.out = options.out_dir;
  o.progress = options.progress;
  quadsim::Simulation simulation = make_simulation(config, options.config_path, o);
  simulation.run_until(config.duration_s);
  return finish_run(simulation);
}

namespace {

InputError no_robot(const char* what) {
  return input_error("scenario", what, "scenario swing_leg is one leg on a fixed base; a robot's state and commands need scenario stand or locomotion");
}

}  // namespace

RobotState Scenario::truth() const { throw no_robot("state"); }
quadsim::MotionCommand Scenario::command() const { throw no_robot("command"); }
void Scenario::set_command(const quadsim::MotionCommand&) { throw input_error("set_command", "scenario", "a stand takes no commands; expected scenario locomotion"); }
void Scenario::apply_push(const Vec3&, double, const Vec3&) { throw no_robot("apply_push"); }
void Scenario::set_state(const RobotState&) { throw no_robot("set_state"); }
const sim::Quadruped& Scenario::quadruped() const { throw no_robot("robot"); }

}  // namespace quadsim::app
