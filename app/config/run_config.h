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
// Reads a robot YAML into sim::RobotConfig (its visit() lists the keys), checks
// that the URDF exists and RobotConfig::check() (throws InputError).
sim::RobotConfig load_robot(const std::filesystem::path& file);

// ---- scenario YAML ----
// What a run does; each kind is app/scenario_<kind>.cc (app/scenarios/scenario.h).
enum class ScenarioKind { kStand, kLocomotion, kSwingLeg };
inline const config::Names<ScenarioKind> kScenarioNames{
    {{ScenarioKind::kStand, "stand"}, {ScenarioKind::kLocomotion, "locomotion"}, {ScenarioKind::kSwingLeg, "swing_leg"}}};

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
  sim::PhysicsSettings physics;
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

  // Where the config came from, for messages (not keys): the file (or the label
  // of YAML text), and the key paths --set wrote, whose problems name the command line.
  std::filesystem::path source;
  std::vector<std::string> overridden;

  // Throws InputError, one line naming file, key, value and what was expected,
  // unless the rules across fields hold: a robot unless swing_leg; log.rate_hz at
  // most the physics rate; an even video size; duration_s at least one physics
  // step; the estimation noise only with noisy_truth and the contact hysteresis
  // in order; faults that fit their targets and the robot; actuators that fit
  // the physics step and the robot (loading the robot YAML if a rule needs it).
  // load_run_config and app::prepare (every run, validate and Simulation) call it.
  void check() const;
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
