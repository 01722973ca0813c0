// Config sections of the locomotion scenario: the controller, the gait and
// command schedules, pushes, terrain and state estimation (see config_io.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/schema.h"
#include "controllers/locomotion/gait.h"
#include "controllers/locomotion/locomotion_controller.h"
#include "sim/terrain.h"

namespace quadsim::app {

// A gait YAML (configs/gaits/*.yaml): Table 3.2's columns, legs FR, FL, RR, RL.
struct GaitFile {
  std::vector<double> duty_factor;
  std::vector<double> initial_phase;
  std::vector<std::string> initial_state;  // "swing" or "stance"
  double stance_duration_s = 0.3;
  template <class V> void visit(V& v) {
    v("duty_factor", duty_factor, config::between(0.01, 1.0), "fraction of the cycle each leg is in stance (FR, FL, RR, RL)");
    v("initial_phase", initial_phase, config::Range{0.0, 1.0, false, true}, "phase of each leg at the start, a fraction of the cycle");
    v("initial_state", initial_state, "each leg's state at the start: swing or stance");
    v("stance_duration_s", stance_duration_s, config::between(0.05, 5.0), "duration of a stance");
  }
};

// Reads and checks a gait YAML (throws InputError); the gait is named after the file.
Gait load_gait(const std::filesystem::path& file);

// From t_s on (until the next entry) the robot is commanded this velocity.
struct CommandSegment {
  double t_s = 0.0;
  double vx_mps = 0.0;  // heading frame
  double vy_mps = 0.0;
  double wz_rps = 0.0;
  double body_height_m = 0.0;  // 0: locomotion.body_height_m (or the robot's nominal)
  double body_pitch_rad = 0.0; // desired body pitch (positive: nose down)
  template <class V> void visit(V& v) {
    v("t_s", t_s, config::non_negative(), "the segment starts at this time (and lasts until the next)");
    v("vx_mps", vx_mps, config::between(-3.0, 3.0), "forward velocity command, heading frame");
    v("vy_mps", vy_mps, config::between(-3.0, 3.0), "sideways velocity command, heading frame");
    v("wz_rps", wz_rps, config::between(-5.0, 5.0), "yaw rate command");
    v("body_height_m", body_height_m, config::between(0.0, 0.6), "base height; 0: locomotion.body_height_m (or the robot's nominal)");
    v("body_pitch_rad", body_pitch_rad, config::between(-0.3, 0.3), "desired body pitch (positive: nose down)");
  }
};

// From t_s on, this gait (a gait YAML path, relative to the scenario file).
struct GaitSegment {
  double t_s = 0.0;
  config::FilePath gait;
  template <class V> void visit(V& v) {
    v("t_s", t_s, config::non_negative(), "from this time on");
    v("gait", gait, "this gait YAML (relative to the scenario)");
  }
};

// A force on the base at a body-frame point, for a while.
struct PushConfig {
  double t_s = 0.0;
  double duration_s = 0.1;
  Vec3 force_N = Vec3::Zero();      // world frame
  Vec3 point_B_m = Vec3::Zero();    // where on the base, body frame
  template <class V> void visit(V& v) {
    v("t_s", t_s, config::non_negative(), "the push starts");
    v("duration_s", duration_s, config::positive(), "how long it lasts");
    v("force_N", force_N, config::between(-5000.0, 5000.0), "the force, world frame");
    v("point_B_m", point_B_m, config::between(-1.0, 1.0), "where on the base it acts, body frame");
  }
};

// The scenario's `terrain` section is sim::Terrain (sim/terrain.h), read straight in.
using sim::kTerrainNames;

// The controller sees the simulator's true state, optionally with noise (std devs).
struct EstimationConfig {
  double position_noise_m = 0.0;
  double velocity_noise_mps = 0.0;
  double orientation_noise_rad = 0.0;
  double angular_velocity_noise_rps = 0.0;
  double joint_angle_noise_rad = 0.0;
  double joint_rate_noise_rps = 0.0;
  template <class V> void visit(V& v) {
    v("position_noise_m", position_noise_m, config::between(0.0, 0.1), "std dev of the base position noise");
    v("velocity_noise_mps", velocity_noise_mps, config::between(0.0, 1.0), "std dev of the base velocity noise");
    v("orientation_noise_rad", orientation_noise_rad, config::between(0.0, 0.2), "std dev of the base orientation noise");
    v("angular_velocity_noise_rps", angular_velocity_noise_rps, config::between(0.0, 2.0), "std dev of the base angular velocity noise");
    v("joint_angle_noise_rad", joint_angle_noise_rad, config::between(0.0, 0.1), "std dev of the joint angle noise");
    v("joint_rate_noise_rps", joint_rate_noise_rps, config::between(0.0, 5.0), "std dev of the joint rate noise");
  }
};

// The locomotion scenario: the controller's own parameters (read straight
// into LocomotionParams, whose defaults they are) plus the schedules and what
// the scenario does around the controller.
struct LocomotionConfig {
  LocomotionParams controller;
  std::optional<double> body_height_m;   // unset: the robot's nominal.body_height_m
  std::vector<GaitSegment> gaits;        // first entry at t_s 0
  std::vector<CommandSegment> commands;  // piecewise constant
  std::vector<PushConfig> pushes;
  double evaluation_window_s = 5.0;      // velocity statistics over the last this many seconds
  bool plots = true;                     // run scripts/plot_locomotion.py at the end
  template <class V> void visit(V& v) {
    v("body_height_m", body_height_m, config::between(0.05, 2.0), "base height; unset: the robot's nominal.body_height_m");
    controller.visit(v);
    v("gaits", gaits, "the gait schedule; the first entry at t_s 0");
    v("commands", commands, "the velocity command schedule, piecewise constant");
    v("pushes", pushes, "forces on the base");
    v("evaluation_window_s", evaluation_window_s, config::positive(), "velocity statistics over the last this many seconds");
    v("plots", plots, "run scripts/plot_locomotion.py at the end");
  }
};

// A gait of the schedule, from its t_s on.
struct GaitChange {
  double t_s;
  Gait gait;
};

// The config's gait schedule, each file loaded and checked (throws InputError
// naming the key; a missing file's message lists the gait files near it), and
// its command times checked for order.
std::vector<GaitChange> load_gaits(const LocomotionConfig& lc, const std::string& file);

}  // namespace quadsim::app
