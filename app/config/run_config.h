// The scenario and robot YAML files as plain structs (see config_io.h).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/schema.h"
#include "app/config/actuator_config.h"
#include "app/config/fault_config.h"
#include "app/config/locomotion_config.h"
#include "app/render/render_config.h"
#include "app/config/sensing_config.h"
#include "app/config/swing_leg_config.h"
#include "sim/quadruped.h"

namespace quadsim::app {

using config::between;
using config::Choice;
using config::FilePath;
using config::non_negative;
using config::positive;

// ---- robot YAML ----
// Beyond the fields' ranges, load_robot checks that no joint or foot link is
// named by two legs (or twice by one); sim::Quadruped checks the names against the URDF.
struct LegNamesConfig {
  std::vector<std::string> joints;  // abduction, hip, knee
  std::string foot;
  template <class V> void visit(V& v) {
    v("joints", joints, "the leg's URDF joints: abduction, hip, knee");
    v("foot", foot, "the URDF link whose origin is the foot point");
  }
};

struct LegsConfig {
  LegNamesConfig FR, FL, RR, RL;
  template <class V> void visit(V& v) {
    v("FR", FR, "front right leg");
    v("FL", FL, "front left leg");
    v("RR", RR, "rear right leg");
    v("RL", RL, "rear left leg");
  }
};

struct ContactConfig {
  double friction = 1.0;
  double stiffness_N_per_m = 0.0;  // 0: rigid contact
  double damping_Ns_per_m = 0.0;
  double spinning_friction = 0.0;
  template <class V> void visit(V& v) {
    v("friction", friction, non_negative(), "friction coefficient of the feet");
    v("stiffness_N_per_m", stiffness_N_per_m, non_negative(), "contact stiffness of the feet; 0: rigid contact");
    v("damping_Ns_per_m", damping_Ns_per_m, non_negative(), "contact damping of the feet (with a stiffness)");
    v("spinning_friction", spinning_friction, non_negative(), "torsional friction of the feet");
  }
};

// The robot's motors (sim::MotorParams per joint: abduction, hip, knee), from
// a data sheet: either the curve's ends (stall_torque_Nm, no_load_speed_rps)
// or the electrical figures (torque_constant_Nm_per_A, resistance_ohm,
// gear_ratio, bus_voltage_V, current_limit_A); load_robot refuses a mix.
struct MotorFile {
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
};

// The robot's operating figures (sim::RobotConfig::Nominal), all required:
// load_robot names any that is missing rather than lend another robot's.
struct NominalFile {
  std::optional<double> body_height_m;
  std::optional<double> drop_height_m;
  std::optional<Vec3> stand_kp_Nm_per_rad;
  std::optional<Vec3> stand_kd_Nms_per_rad;
  template <class V> void visit(V& v) {
    v("body_height_m", body_height_m, between(0.05, 2.0), "standing base height, the locomotion default (required)");
    v("drop_height_m", drop_height_m, between(0.05, 5.0), "base height a run starts from (required)");
    v("stand_kp_Nm_per_rad", stand_kp_Nm_per_rad, non_negative(), "stand controller stiffness per joint (required)");
    v("stand_kd_Nms_per_rad", stand_kd_Nms_per_rad, non_negative(), "stand controller damping per joint (required)");
  }
};

struct RobotFile {
  FilePath urdf;
  std::string base_link;
  LegsConfig legs;
  Vec3 standing_pose_rad = Vec3::Zero();
  Vec3 torque_limit_Nm = Vec3::Constant(100.0);
  Vec3 velocity_limit_rps = Vec3::Constant(100.0);
  std::vector<double> position_limits_rad;  // empty, or lower/upper for abduction, hip, knee
  double foot_radius_m = 0.0;
  ContactConfig contact;
  double leg_axis_tolerance = kLegAxisTolerance;
  NominalFile nominal;
  std::optional<MotorFile> motor;
  template <class V> void visit(V& v) {
    v("urdf", urdf, "the robot's URDF (required)");
    v("base_link", base_link, "the URDF link of the base (trunk)");
    v("legs", legs, "each leg's joints and foot link, named in the URDF");
    v("standing_pose_rad", standing_pose_rad, "standing joint angles: abduction, hip, knee");
    v("torque_limit_Nm", torque_limit_Nm, positive(), "joint torque limit per joint (ideal actuators)");
    v("velocity_limit_rps", velocity_limit_rps, positive(), "joint speed limit per joint (ideal actuators)");
    v("position_limits_rad", position_limits_rad, "empty, or lower and upper angle of abduction, hip, knee (6 numbers)");
    v("foot_radius_m", foot_radius_m, non_negative(), "foot sphere radius, for the ground height of a foot");
    v("contact", contact, "the feet's contact with the ground");
    v("leg_axis_tolerance", leg_axis_tolerance, between(0.0, 1e-3), "how far the URDF's joint axes may be from the leg model's");
    v("nominal", nominal, "the robot's operating figures");
    v("motor", motor, "the motors' data sheet, for actuators.model motor; unset: none");
  }
};

// Reads and checks a robot YAML (throws InputError).
sim::RobotConfig load_robot(const std::filesystem::path& file);

// ---- scenario YAML ----
// What a run does; each kind is app/scenario_<kind>.cc (app/scenarios/scenario.h).
enum class ScenarioKind { kStand, kLocomotion, kSwingLeg };
inline const config::Names<ScenarioKind> kScenarioNames{
    {{ScenarioKind::kStand, "stand"}, {ScenarioKind::kLocomotion, "locomotion"}, {ScenarioKind::kSwingLeg, "swing_leg"}}};

struct PhysicsConfig {
  double dt_s = 0.001;
  int solver_iterations = 30;
  bool feet_only_collision = false;
  template <class V> void visit(V& v) {
    v("dt_s", dt_s, between(1e-5, 0.01), "physics time step");
    v("solver_iterations", solver_iterations, config::at_least(1), "Bullet constraint solver iterations per step");
    v("feet_only_collision", feet_only_collision, "only the feet collide with the ground");
  }
};

struct InitialConfig {
  std::optional<double> base_height_m;  // drop height of the base origin; unset: the robot's nominal.drop_height_m
  template <class V> void visit(V& v) { v("base_height_m", base_height_m, between(0.05, 5.0), "drop height of the base origin; unset: the robot's nominal.drop_height_m"); }
};

// Unset gains: the robot's nominal.stand_kp_Nm_per_rad / stand_kd_Nms_per_rad.
struct StandConfig {
  std::optional<Vec3> kp_Nm_per_rad;
  std::optional<Vec3> kd_Nms_per_rad;
  template <class V> void visit(V& v) {
    v("kp_Nm_per_rad", kp_Nm_per_rad, non_negative(), "stand PD stiffness per joint; unset: the robot's nominal");
    v("kd_Nms_per_rad", kd_Nms_per_rad, non_negative(), "stand PD damping per joint; unset: the robot's nominal");
  }
};

struct LogConfig {
  double rate_hz = 100.0;
  template <class V> void visit(V& v) { v("rate_hz", rate_hz, between(1.0, 1000.0), "log.csv rows per simulated second"); }
};

struct EvaluationConfig {
  double settle_s = 1.0;            // statistics start after this time
  double min_base_height_m = 0.2;   // below: fell
  double max_tilt_rad = 0.8;        // above: fell
  bool stop_on_fall = true;
  template <class V> void visit(V& v) {
    v("settle_s", settle_s, non_negative(), "statistics start after this time");
    v("min_base_height_m", min_base_height_m, non_negative(), "a base below this height has fallen");
    v("max_tilt_rad", max_tilt_rad, between(0.0, 3.1416), "a base tilted past this has fallen");
    v("stop_on_fall", stop_on_fall, "stop the run when the robot falls (exit 4)");
  }
};

// Above 2^53 steps a double no longer counts steps exactly (the time t = k dt repeats).
inline constexpr long kMaxSteps = 1L << 53;

// The physics steps of a run of duration_s at dt_s (rounded, as the scenarios
// do). Throws InputError "<where>: <key>: ..." unless finite, >= 1 and <= kMaxSteps.
long step_count(double duration_s, double dt_s, const std::string& where, const std::string& key);

struct RunConfig {
  FilePath robot;
  ScenarioKind scenario = ScenarioKind::kStand;
  double duration_s = 10.0;
  unsigned seed = 0;
  PhysicsConfig physics;
  InitialConfig initial;
  StandConfig stand;
  LogConfig log;
  EvaluationConfig evaluation;
  render::VideoConfig video;  // off unless enabled, --video, --frames or snapshot times
  SwingLegConfig swing_leg;  // scenario swing_leg only
  LocomotionConfig locomotion;  // scenario locomotion only
  sim::Terrain terrain;         // scenario locomotion only
  EstimationConfig estimation;  // noisy_truth's noise (estimator.type); scenarios stand and locomotion
  SensorsConfig sensors;        // scenarios stand and locomotion
  EstimatorConfig estimator;    // scenarios stand and locomotion
  ActuatorsConfig actuators;    // stand and locomotion
  std::vector<FaultConfig> faults;  // stand and locomotion; checked as read (app/config/run_config.cc)
  template <class V> void visit(V& v) {
    v("robot", robot, "the robot YAML (required except for swing_leg)");
    v("scenario", scenario, kScenarioNames, "what the run does");
    v("duration_s", duration_s, positive(), "simulated time of the run");
    v("seed", seed, "seed of every random draw (noise, terrain)");
    v("physics", physics, "the physics engine's settings");
    v("initial", initial, "the robot's start");
    v("stand", stand, "stand: the joint PD gains");
    v("log", log, "log.csv");
    v("evaluation", evaluation, "when statistics start and what counts as a fall");
    v("video", video, "stand, locomotion: what is rendered, and where");
    v("swing_leg", swing_leg, "swing_leg: the single-leg experiment of thesis Sect. 3.2");
    v("locomotion", locomotion, "locomotion: controller, gaits, commands, pushes");
    v("terrain", terrain, "locomotion: the ground");
    v("estimation", estimation, "stand, locomotion: noise of the noisy_truth estimator");
    v("sensors", sensors, "stand, locomotion: what the sensors report");
    v("estimator", estimator, "stand, locomotion: what the controller is given from the sensors");
    v("actuators", actuators, "stand, locomotion: between the command and the joints");
    v("faults", faults, "stand, locomotion: motor, encoder, IMU and contact faults over time");
  }
};

// Throws InputError "<where>: <key>: ..." unless path, and its absolute form
// (the working directory's bytes too), is valid UTF-8. Paths are refused rather
// than escaped: summary.json records them, JSON text is UTF-8, and an escaped
// path would no longer name the file.
void check_utf8_path(const std::string& where, const std::string& key, const std::string& path);

// Loads a scenario, applies --set overrides ("key.path[index].key=value", each
// key checked against RunConfig's fields) and checks cross-field rules (throws
// InputError; a problem with a key --set wrote names the command line).
RunConfig load_run_config(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});
// The same from YAML text; `label` stands for the file in messages, and paths
// in the text are relative to its directory.
RunConfig load_run_config_text(const std::string& yaml, const std::filesystem::path& label,
                               const std::vector<std::string>& overrides = {});

}  // namespace quadsim::app
