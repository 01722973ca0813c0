#include "app/config/run_config.h"

#include <cmath>
#include <map>

#include "app/config/config_io.h"
#include "app/config/faults.h"

namespace quadsim::app {
namespace {

// The accepted form of a robot's nominal section, for messages (robots/laikago/laikago.yaml's values).
constexpr const char* kNominalForm =
    "nominal: {body_height_m: 0.42, drop_height_m: 0.48, stand_kp_Nm_per_rad: [220, 220, 220], "
    "stand_kd_Nms_per_rad: [1, 2, 2]} (the base origin's height above the ground walking and at the drop, m; "
    "the stand scenario's joint PD gains)";
// The accepted form of position_limits_rad, for messages.
constexpr const char* kLimitsForm =
    "[] (the URDF's limits) or one flat list of 6 numbers, lower and upper for abduction, hip, knee, rad: "
    "position_limits_rad: [-0.87, 1.05, -1.3, 3.4, -2.16, 0.0]";

// The accepted forms of a robot's motor section, for messages.
constexpr const char* kMotorForms =
    "motor: {stall_torque_Nm: [a, h, k], no_load_speed_rps: [a, h, k], torque_limit_Nm: [a, h, k]} or "
    "motor: {torque_constant_Nm_per_A: kt, resistance_ohm: R, gear_ratio: [a, h, k], bus_voltage_V: V, current_limit_A: I} "
    "(abduction, hip, knee; coulomb_friction_Nm and viscous_friction_Nms_per_rad optional with either)";

// The motor section as each joint's sim::MotorParams: one complete form of the two, not a mix.
std::array<sim::MotorParams, kJointsPerLeg> motor_params(const MotorFile& m, const std::string& f) {
  const bool curve = m.stall_torque_Nm || m.no_load_speed_rps || m.torque_limit_Nm;
  const bool electrical = m.torque_constant_Nm_per_A || m.resistance_ohm || m.gear_ratio || m.bus_voltage_V || m.current_limit_A;
  const bool curve_complete = m.stall_torque_Nm && m.no_load_speed_rps && m.torque_limit_Nm;
  const bool electrical_complete =
      m.torque_constant_Nm_per_A && m.resistance_ohm && m.gear_ratio && m.bus_voltage_V && m.current_limit_A;
  if (curve == electrical || (curve && !curve_complete) || (electrical && !electrical_complete))
    throw input_error(f, "motor", std::string(curve && electrical ? "mixes the two forms" : "is incomplete") +
                                      "; expected " + kMotorForms);
  std::array<sim::MotorParams, kJointsPerLeg> out{};
  for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
    const int i = static_cast<int>(k);
    sim::MotorParams& p = out[k];
    if (curve) {
      p.stall_torque_Nm = (*m.stall_torque_Nm)[i];
      p.no_load_speed_rps = (*m.no_load_speed_rps)[i];
      p.torque_limit_Nm = (*m.torque_limit_Nm)[i];
    } else {
      p = sim::motor_from_electrical(*m.torque_constant_Nm_per_A, *m.resistance_ohm, (*m.gear_ratio)[i], *m.bus_voltage_V,
                                     *m.current_limit_A);
    }
    p.coulomb_friction_Nm = m.coulomb_friction_Nm[i];
    p.viscous_friction_Nms_per_rad = m.viscous_friction_Nms_per_rad[i];
  }
  return out;
}

}  // namespace

sim::RobotConfig load_robot(const std::filesystem::path& file) {
  RobotFile rf;
  const std::string f = file.string();
  const YAML::Node root = config::load_yaml(file);
  // The nested form a reader might guess, refused with the accepted one (the generic message names a number).
  if (root.IsMap())
    if (const YAML::Node lim = root["position_limits_rad"]; lim && lim.IsSequence())
      for (const YAML::Node& item : lim)
        if (!item.IsScalar())
          throw input_error(f, "position_limits_rad", "value " + config::flow_text(lim) + ", expected " + kLimitsForm);
  config::ConfigReader::read_file(file, rf, root);
  if (rf.urdf.path.empty())
    throw input_error(f, "urdf", "missing; expected the path of the robot's URDF, relative to this file: urdf: robot.urdf");
  std::error_code ec;  // a name too long for the file system is not found, not an exception
  if (!std::filesystem::is_regular_file(rf.urdf.path, ec))
    throw input_error(f, "urdf", "file '" + rf.urdf.path.string() + "' not found");
  if (rf.position_limits_rad.size() != 0 && rf.position_limits_rad.size() != 2 * kJointsPerLeg)
    throw input_error(f, "position_limits_rad", "value " + config::flow_text(root["position_limits_rad"]) + " (" +
                                                    std::to_string(rf.position_limits_rad.size()) + " numbers), expected " +
                                                    kLimitsForm);

  sim::RobotConfig rc;
  rc.source = std::filesystem::absolute(file);
  rc.urdf = rf.urdf.path;
  rc.base_link = rf.base_link;
  const PerLeg<const LegNamesConfig*> legs = {&rf.legs.FR, &rf.legs.FL, &rf.legs.RR, &rf.legs.RL};
  // Each joint and each foot belongs to one leg: a name seen twice is a copy-paste slip.
  std::map<std::string, std::string> owner;  // joint or foot name -> the key that named it first
  const auto claim = [&](const std::string& what, const std::string& name_, const std::string& key) {
    const auto [it, fresh] = owner.emplace(name_, key);
    if (!fresh)
      throw input_error(f, key, what + " '" + name_ + "' is also " + it->second + "; expected each leg's own joints and foot");
  };
  for (Leg leg : kAllLegs) {
    const LegNamesConfig& ln = *legs[index(leg)];
    const std::string key = "legs." + std::string(name(leg));
    // The accepted form of this leg's entry, for messages.
    const std::string l(name(leg));
    const std::string form = l + ": {joints: [" + l + "_abduction, " + l + "_hip, " + l + "_knee], foot: " + l +
                             "_toe} (the URDF's names)";
    if (ln.joints.size() != kJointsPerLeg) {
      std::string given;
      for (const std::string& j : ln.joints) given += (given.empty() ? "" : ", ") + j;
      throw input_error(f, key + ".joints", "value [" + given + "] has " + std::to_string(ln.joints.size()) +
                                                " names; expected 3, abduction, hip, knee: " + form);
    }
    if (ln.foot.empty()) throw input_error(f, key + ".foot", "missing; expected the foot link's name: " + form);
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      claim("joint", ln.joints[k], key + ".joints[" + std::to_string(k) + "]");
      rc.legs[index(leg)].joints[k] = ln.joints[k];
    }
    claim("foot link", ln.foot, key + ".foot");
    rc.legs[index(leg)].foot = ln.foot;
  }
  rc.standing_pose_rad = rf.standing_pose_rad;
  rc.torque_limit_Nm = rf.torque_limit_Nm;
  rc.velocity_limit_rps = rf.velocity_limit_rps;
  if (!rf.position_limits_rad.empty()) {
    std::array<std::array<double, 2>, kJointsPerLeg> lim{};
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      lim[k] = {rf.position_limits_rad[2 * k], rf.position_limits_rad[2 * k + 1]};
      if (!(lim[k][0] < lim[k][1]))
        throw input_error(f, "position_limits_rad[" + std::to_string(2 * k) + "]",
                          "lower " + config::number_text(lim[k][0]) + ", upper " + config::number_text(lim[k][1]) +
                              "; expected lower < upper (" + kLimitsForm + ")");
    }
    rc.position_limits_rad = lim;
  }
  rc.foot_radius_m = rf.foot_radius_m;
  rc.leg_axis_tolerance = rf.leg_axis_tolerance;
  // Every figure of nominal: another robot's would walk this one at the wrong height (issue 22).
  const NominalFile& n = rf.nominal;
  std::string missing;
  for (const auto& [key, given] : {std::pair{"body_height_m", n.body_height_m.has_value()},
                                   std::pair{"drop_height_m", n.drop_height_m.has_value()},
                                   std::pair{"stand_kp_Nm_per_rad", n.stand_kp_Nm_per_rad.has_value()},
                                   std::pair{"stand_kd_Nms_per_rad", n.stand_kd_Nms_per_rad.has_value()}})
    if (!given) missing += std::string(missing.empty() ? "" : ", ") + key;
  if (!missing.empty())
    throw input_error(f, "nominal", "missing " + missing + "; expected " + kNominalForm);
  rc.nominal = {*n.body_height_m, *n.drop_height_m, *n.stand_kp_Nm_per_rad, *n.stand_kd_Nms_per_rad};
  rc.contact = {rf.contact.friction, rf.contact.stiffness_N_per_m, rf.contact.damping_Ns_per_m,
                rf.contact.spinning_friction};
  if (rf.motor) rc.motor = motor_params(*rf.motor, f);
  return rc;
}

void check_utf8_path(const std::string& where, const std::string& key, const std::string& path) {
  std::error_code ec;  // absolute() of a path whose directory is gone still gives a text to check
  const std::string full = std::filesystem::absolute(path, ec).string();
  for (const std::string& text : {path, full})
    if (const std::string bad = config::utf8_problem(text); !bad.empty())
      throw input_error(where, key, "path '" + config::printable(text) + "' is not valid UTF-8 (" + bad +
                                        "); expected a UTF-8 path (summary.json records it as text)");
}

long step_count(double duration_s, double dt_s, const std::string& where, const std::string& key) {
  const double steps = std::round(duration_s / dt_s);  // as the scenarios' lround
  const std::string value = "value " + config::number_text(duration_s) + " s";
  if (!(std::isfinite(duration_s) && duration_s > 0.0))
    throw input_error(where, key, value + ", expected a finite number of seconds > 0");
  if (!(steps >= 1.0))
    throw input_error(where, key, value + " is less than one physics step of " + config::number_text(dt_s) +
                                      " s; expected at least " + config::number_text(0.5 * dt_s) + " s");
  if (!(steps <= static_cast<double>(kMaxSteps)))
    throw input_error(where, key, value + " is " + config::number_text(steps) + " physics steps of " +
                                      config::number_text(dt_s) + " s; expected at most " + std::to_string(kMaxSteps) +
                                      " steps (2^53), " + config::number_text(static_cast<double>(kMaxSteps) * dt_s) + " s");
  return static_cast<long>(steps);
}

namespace {


// A torque_factor scales the motor's torque: a motor that lost some of it, not one that gained.
constexpr double kMaxTorqueFactor = 1.0;
// The loop period must be a whole number of physics steps, to this relative slack.
constexpr double kWholeStepsTolerance = 1e-9;

bool is_sensor_name(const std::string& s) {
  if (s == "imu") return true;
  for (Leg leg : kAllLegs)
    if (s == std::string(name(leg)) + "_contact") return true;
  return false;
}

// The fault types a target takes, for messages and the check.
std::string types_for(bool joint, const std::string& sensor) {
  if (joint) return "limp, locked, torque_factor, encoder_freeze or encoder_dropout";
  return sensor == "imu" ? "imu_bias" : "contact_stuck_on or contact_stuck_off";
}
bool type_fits(FaultType t, bool joint, const std::string& sensor) {
  if (joint) return is_joint_fault(t);
  if (sensor == "imu") return t == FaultType::kImuBias;
  return t == FaultType::kContactStuckOn || t == FaultType::kContactStuckOff;
}

std::string joint_list(const sim::RobotConfig& robot) {
  std::string list;
  for (Leg leg : kAllLegs)
    for (const std::string& j : robot.legs[index(leg)].joints) list += (list.empty() ? "" : ", ") + j;
  return list;
}


// Throws InputError, one line naming file, key, value and what was expected, unless
// every fault names exactly one target (`joint`: one of the robot's leg joints, as
// its robot YAML names them from the URDF; `sensor`: imu or <leg>_contact), its type
// is one for that target, a torque_factor is in [0, 1], and the scenario is a robot
// one; and unless the actuators section fits the physics step and the robot (a
// motor model needs the robot YAML's motor section). blame_file and blame_key say
// where a key's problem is reported (the file or the command line).
template <class File, class Key>
void check_faults_and_actuators(const RunConfig& rc, const File& blame_file, const Key& blame_key) {
  const auto fail = [&](const std::string& key, const std::string& problem) {
    return input_error(blame_file(key), blame_key(key), problem);
  };
  const bool robot_kind = rc.scenario != ScenarioKind::kSwingLeg;
  if (!robot_kind && !rc.faults.empty())
    throw fail("faults", "the swing_leg scenario has no quadruped to fail; expected no faults (stand or locomotion take them)");
  if (!robot_kind && rc.actuators.model != ActuatorModel::kIdeal)
    throw fail("actuators.model", "value motor, but the swing_leg scenario has its own leg model; expected ideal");
  // The robot YAML only when a check needs it (its own problems are reported as they are).
  std::optional<sim::RobotConfig> robot;
  const auto the_robot = [&]() -> const sim::RobotConfig& {
    if (!robot) robot = load_robot(rc.robot.path);
    return *robot;
  };
  if (rc.actuators.loop_rate_hz) {
    const double steps = 1.0 / (*rc.actuators.loop_rate_hz * rc.physics.dt_s);
    if (steps < 1.0 - kWholeStepsTolerance || std::abs(steps - std::round(steps)) > kWholeStepsTolerance * steps)
      throw fail("actuators.loop_rate_hz",
                 "value " + config::number_text(*rc.actuators.loop_rate_hz) + " Hz is not the physics rate " +
                     config::number_text(1.0 / rc.physics.dt_s) +
                     " Hz divided by a whole number; expected that (the loop sees no state between physics steps: "
                     "for a faster loop, lower physics.dt_s)");
  }
  if (rc.actuators.model == ActuatorModel::kMotor && robot_kind && !the_robot().motor)
    throw fail("actuators.model", "value motor, but the robot " + rc.robot.path.string() +
                                      " has no motor section; expected a robot YAML with its motors' figures "
                                      "(robots/a1/a1.yaml, robots/laikago/laikago.yaml) or actuators.model: ideal");
  for (std::size_t i = 0; i < rc.faults.size(); ++i) {
    const FaultConfig& f = rc.faults[i];
    const std::string at = "faults[" + std::to_string(i) + "]";
    const std::string type = kFaultTypeNames(f.type);
    if (f.joint.empty() == f.sensor.empty())
      throw fail(at + (f.joint.empty() ? ".joint" : ".sensor"),
                 std::string(f.joint.empty() ? "missing, and so is sensor" : "value '" + f.sensor + "' beside joint '" + f.joint + "'") +
                     "; expected exactly one of joint (a leg joint of the robot) or sensor (imu, FR_contact, FL_contact, "
                     "RR_contact or RL_contact)");
    if (!f.sensor.empty() && !is_sensor_name(f.sensor))
      throw fail(at + ".sensor", "value '" + f.sensor + "', expected imu, FR_contact, FL_contact, RR_contact or RL_contact");
    const bool joint = !f.joint.empty();
    if (!type_fits(f.type, joint, f.sensor))
      throw fail(at + ".type", "value " + type + " does not fit " + (joint ? "a joint" : "sensor " + f.sensor) +
                                   "; expected " + types_for(joint, f.sensor));
    if (f.type == FaultType::kTorqueFactor && !(f.value >= 0.0 && f.value <= kMaxTorqueFactor))
      throw fail(at + ".value", "value " + config::number_text(f.value) +
                                    " for torque_factor, expected in [0, 1] (the fraction of the torque the motor still gives)");
    if (joint && !find_joint(the_robot(), f.joint))
      throw fail(at + ".joint", "value '" + f.joint + "' is not a leg joint of " + rc.robot.path.string() +
                                    "; expected one of " + joint_list(the_robot()));
  }
}


RunConfig read_run_config(YAML::Node root, const std::filesystem::path& file, const std::vector<std::string>& overrides);

// The sensing sections' rules across fields: the `estimation` noise is
// noisy_truth's (another estimator would silently ignore it), and a contact
// sensor's hysteresis switches off below where it switches on.
template <class Blame, class Where>
void check_sensing(const RunConfig& rc, const Blame& blame, const Where& where) {
  const EstimationConfig& e = rc.estimation;
  const std::pair<const char*, double> noises[] = {
      {"estimation.position_noise_m", e.position_noise_m},
      {"estimation.velocity_noise_mps", e.velocity_noise_mps},
      {"estimation.orientation_noise_rad", e.orientation_noise_rad},
      {"estimation.angular_velocity_noise_rps", e.angular_velocity_noise_rps},
      {"estimation.joint_angle_noise_rad", e.joint_angle_noise_rad},
      {"estimation.joint_rate_noise_rps", e.joint_rate_noise_rps}};
  if (rc.estimator.type != EstimatorType::kNoisyTruth)
    for (const auto& [key, value] : noises)
      if (value != 0.0)
        throw input_error(blame(key), where(key),
                          "value " + config::number_text(value) + " is noisy_truth's noise, but estimator.type is " +
                              std::string(kEstimatorNames(rc.estimator.type)) +
                              "; expected 0, or estimator.type: noisy_truth (the sensors section holds the other estimators' noise)");
  const ContactSensorConfig& c = rc.sensors.contact;
  if (c.off_threshold_N > c.on_threshold_N)
    throw input_error(blame("sensors.contact.off_threshold_N"), where("sensors.contact.off_threshold_N"),
                      "value " + config::number_text(c.off_threshold_N) + " is above sensors.contact.on_threshold_N " +
                          config::number_text(c.on_threshold_N) + "; expected off_threshold_N <= on_threshold_N (hysteresis)");
}

}  // namespace

RunConfig load_run_config(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  // The file's own name first: messages and summary.json quote it.
  check_utf8_path(config::kCommandLine, "config", file.string());
  return read_run_config(config::load_yaml(file), file, overrides);
}

RunConfig load_run_config_text(const std::string& yaml, const std::filesystem::path& label,
                               const std::vector<std::string>& overrides) {
  check_utf8_path(config::kCommandLine, "config", label.string());
  return read_run_config(config::load_yaml_text(yaml, label.string()), label, overrides);
}

namespace {

RunConfig read_run_config(YAML::Node root, const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  if (!root.IsMap()) throw input_error(file.string(), "(top level)", "expected a mapping of keys");
  std::vector<std::string> overridden;
  for (const auto& o : overrides) {
    config::apply_override<RunConfig>(root, file, o);
    overridden.push_back(config::key_path(config::parse_override(o)));
  }
  RunConfig rc;
  config::ConfigReader::read_file(file, rc, root, &overridden);
  // Cross-field problems name the command line when --set wrote the key.
  const auto blame = [&](const std::string& key) {
    return config::overridden_by(key, overridden) ? std::string(config::kCommandLine) : file.string();
  };
  const auto where = [&](const std::string& key) { return config::overridden_by(key, overridden) ? "--set " + key : key; };
  // The single-leg swing experiment has no quadruped (its leg is in swing_leg).
  if (rc.scenario != ScenarioKind::kSwingLeg && rc.robot.path.empty())
    throw input_error(file.string(), "robot", "missing; expected the robot YAML's path");
  if (rc.log.rate_hz * rc.physics.dt_s > 1.0 + 1e-12)
    throw input_error(blame("log.rate_hz"), where("log.rate_hz"), "faster than the physics step; expected <= 1 / physics.dt_s");
  for (const auto& [key, px] : {std::pair{"video.width", rc.video.width}, std::pair{"video.height", rc.video.height}})
    if (px % 2 != 0)
      throw input_error(blame(key), where(key), "value " + std::to_string(px) + " is odd; expected an even number (H.264 yuv420p)");
  step_count(rc.duration_s, rc.physics.dt_s, blame("duration_s"), where("duration_s"));
  check_sensing(rc, blame, where);
  check_faults_and_actuators(rc, blame, where);
  // The sections' own rules across their keys: each a check() beside its visit().
  const auto refuse = [&](const std::string& section, const std::optional<config::Problem>& p) {
    if (p) throw input_error(blame(section + "." + p->key), where(section + "." + p->key), p->text);
  };
  if (rc.scenario == ScenarioKind::kSwingLeg) refuse("swing_leg", rc.swing_leg.check());  // 3600 IK solves: only when it runs
  refuse("terrain", rc.terrain.check());
  return rc;
}

}  // namespace

}  // namespace quadsim::app
