#include "app/config/run_config.h"

#include <cmath>

#include "app/config/config_io.h"
#include "app/config/faults.h"

namespace quadsim::app {

sim::RobotConfig load_robot(const std::filesystem::path& file) {
  const std::string f = file.string();
  const YAML::Node root = config::load_yaml(file);
  // The nested form a reader might guess, refused with the accepted one (the generic message names a number).
  if (root.IsMap())
    if (const YAML::Node lim = root["position_limits_rad"]; lim && lim.IsSequence())
      for (const YAML::Node& item : lim)
        if (!item.IsScalar())
          throw input_error(f, "position_limits_rad",
                            "value " + config::flow_text(lim) + ", expected " + sim::kPositionLimitsForm);
  sim::RobotConfig rc;
  config::ConfigReader::read_file(file, rc, root);
  rc.source = std::filesystem::absolute(file);
  if (rc.urdf.path.empty())
    throw input_error(f, "urdf", "missing; expected the path of the robot's URDF, relative to this file: urdf: robot.urdf");
  std::error_code ec;  // a name too long for the file system is not found, not an exception
  if (!std::filesystem::is_regular_file(rc.urdf.path, ec))
    throw input_error(f, "urdf", "file '" + rc.urdf.path.string() + "' not found");
  rc.check();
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
  rc.source = file;
  rc.overridden = std::move(overridden);
  rc.check();
  return rc;
}

}  // namespace

void RunConfig::check() const {
  // Cross-field problems name the command line when --set wrote the key.
  const auto blame = [&](const std::string& key) {
    if (config::overridden_by(key, overridden)) return std::string(config::kCommandLine);
    return source.empty() ? std::string("(run config)") : source.string();
  };
  const auto where = [&](const std::string& key) { return config::overridden_by(key, overridden) ? "--set " + key : key; };
  // The single-leg swing experiment has no quadruped (its leg is in swing_leg).
  if (scenario != ScenarioKind::kSwingLeg && robot.path.empty())
    throw input_error(blame("robot"), where("robot"), "missing; expected the robot YAML's path");
  if (log.rate_hz * physics.dt_s > 1.0 + 1e-12)
    throw input_error(blame("log.rate_hz"), where("log.rate_hz"), "faster than the physics step; expected <= 1 / physics.dt_s");
  for (const auto& [key, px] : {std::pair{"video.width", video.width}, std::pair{"video.height", video.height}})
    if (px % 2 != 0)
      throw input_error(blame(key), where(key), "value " + std::to_string(px) + " is odd; expected an even number (H.264 yuv420p)");
  step_count(duration_s, physics.dt_s, blame("duration_s"), where("duration_s"));
  check_sensing(*this, blame, where);
  check_faults_and_actuators(*this, blame, where);
  // The sections' own rules across their keys: each a check() beside its visit().
  const auto refuse = [&](const std::string& section, const std::optional<config::Problem>& p) {
    if (p) throw input_error(blame(section + "." + p->key), where(section + "." + p->key), p->text);
  };
  if (scenario == ScenarioKind::kSwingLeg) refuse("swing_leg", swing_leg.check());  // 3600 IK solves: only when it runs
  refuse("terrain", terrain.check());
}

}  // namespace quadsim::app
