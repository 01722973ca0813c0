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
    v("duty_factor", duty_factor, config::between(0.01, 1.0));
    v("initial_phase", initial_phase, config::Range{0.0, 1.0, false, true});
    v("initial_state", initial_state);
    v("stance_duration_s", stance_duration_s, config::between(0.05, 5.0));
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
    v("t_s", t_s, config::non_negative());
    v("vx_mps", vx_mps, config::between(-3.0, 3.0));
    v("vy_mps", vy_mps, config::between(-3.0, 3.0));
    v("wz_rps", wz_rps, config::between(-5.0, 5.0));
    v("body_height_m", body_height_m, config::between(0.0, 0.6));
    v("body_pitch_rad", body_pitch_rad, config::between(-0.3, 0.3));
  }
};

// From t_s on, this gait (a gait YAML path, relative to the scenario file).
struct GaitSegment {
  double t_s = 0.0;
  config::FilePath gait;
  template <class V> void visit(V& v) {
    v("t_s", t_s, config::non_negative());
    v("gait", gait);
  }
};

// A force on the base at a body-frame point, for a while.
struct PushConfig {
  double t_s = 0.0;
  double duration_s = 0.1;
  Vec3 force_N = Vec3::Zero();      // world frame
  Vec3 point_B_m = Vec3::Zero();    // where on the base, body frame
  template <class V> void visit(V& v) {
    v("t_s", t_s, config::non_negative());
    v("duration_s", duration_s, config::positive());
    v("force_N", force_N, config::between(-5000.0, 5000.0));
    v("point_B_m", point_B_m, config::between(-1.0, 1.0));
  }
};

// The scenario's `terrain` section is sim::TerrainSpec (sim/terrain.h).
using TerrainConfig = sim::TerrainSpec;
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
    v("position_noise_m", position_noise_m, config::between(0.0, 0.1));
    v("velocity_noise_mps", velocity_noise_mps, config::between(0.0, 1.0));
    v("orientation_noise_rad", orientation_noise_rad, config::between(0.0, 0.2));
    v("angular_velocity_noise_rps", angular_velocity_noise_rps, config::between(0.0, 2.0));
    v("joint_angle_noise_rad", joint_angle_noise_rad, config::between(0.0, 0.1));
    v("joint_rate_noise_rps", joint_rate_noise_rps, config::between(0.0, 5.0));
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
    v("body_height_m", body_height_m, config::between(0.05, 2.0));
    controller.visit(v);
    v("gaits", gaits);
    v("commands", commands);
    v("pushes", pushes);
    v("evaluation_window_s", evaluation_window_s, config::positive());
    v("plots", plots);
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
