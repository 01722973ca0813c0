// Config sections of the locomotion scenario: the controller, the gait and
// command schedules, pushes, terrain and state estimation (see config_io.h).
#pragma once

#include <string>
#include <vector>

#include "app/config_io.h"
#include "controllers/locomotion/gait.h"
#include "controllers/locomotion/locomotion_controller.h"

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
  double body_height_m = 0.0;  // 0: locomotion.body_height_m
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

struct TerrainConfig {
  std::string type = "flat";        // flat | heightfield | step
  double amplitude_m = 0.0;         // heightfield: bumps up to this height
  double spacing_m = 0.1;           // heightfield grid
  double size_m = 12.0;             // heightfield side length, centred on the start
  double flat_radius_m = 0.6;       // heightfield: flat where the robot starts
  double step_x_m = 1.0;            // step: its edge
  double step_height_m = 0.0;       // step: its height
  double friction = 1.0;
  template <class V> void visit(V& v) {
    v("type", type, config::Choice{{"flat", "heightfield", "step"}});
    v("amplitude_m", amplitude_m, config::between(0.0, 0.2));
    v("spacing_m", spacing_m, config::between(0.02, 1.0));
    v("size_m", size_m, config::between(1.0, 100.0));
    v("flat_radius_m", flat_radius_m, config::between(0.0, 10.0));
    v("step_x_m", step_x_m, config::between(-50.0, 50.0));
    v("step_height_m", step_height_m, config::between(-0.3, 0.3));
    v("friction", friction, config::between(0.0, 5.0));
  }
};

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

// MPC settings. Defaults are the reference controller's (REFERENCE.md) except
// three, measured on the project's Laikago (docs/locomotion.md): the whole
// robot's mass (reference 21.94 kg), height weight 30 (reference 10: 1.1 cm
// standing offset) and force weight 1e-6 (reference 1e-5: 2-3 cm sag in trot;
// 1e-7 made Ipopt fail at times).
struct MpcConfig {
  double mass_kg = 25.567;
  Vec3 inertia_diag_kgm2 = Vec3(0.07335, 0.25068, 0.25447);
  int horizon_steps = 10;
  double dt_s = 0.025;
  std::vector<double> state_weights = {5, 5, 0.2, 0, 0, 30, 0, 0, 1, 1, 1, 0, 0};
  double force_weight = 1e-6;
  double mu = 0.45;
  double fz_min_N = 0.1 * 21.94 * kGravity;   // the reference's [0.1 mg, 10 mg]
  double fz_max_N = 10.0 * 21.94 * kGravity;
  double rate_hz = 40.0;
  bool async = false;
  double async_latency_s = 0.01;  // simulated compute latency of the async MPC, <= 1 / rate_hz
  double tol = 1e-7;
  int max_iter = 100;
  double wall_time_budget_s = 0.02;
  // Ipopt's linear solver: the sparse LDL^T of controllers/mpc/sparse_ldl.h
  // (p50 about 2x faster, docs/mpc.md) or Debian's MUMPS.
  std::string linear_solver = "sparse_ldl";
  template <class V> void visit(V& v) {
    v("mass_kg", mass_kg, config::positive());
    v("inertia_diag_kgm2", inertia_diag_kgm2, config::positive());
    v("horizon_steps", horizon_steps, config::between(1, 50));
    v("dt_s", dt_s, config::between(0.001, 0.5));
    v("state_weights", state_weights, config::non_negative());
    v("force_weight", force_weight, config::non_negative());
    v("mu", mu, config::between(0.01, 2.0));
    v("fz_min_N", fz_min_N, config::non_negative());
    v("fz_max_N", fz_max_N, config::positive());
    v("rate_hz", rate_hz, config::between(1.0, 1000.0));
    v("async", async);
    v("async_latency_s", async_latency_s, config::between(0.0, 1.0));
    v("tol", tol, config::between(1e-12, 1e-2));
    v("max_iter", max_iter, config::between(1, 10000));
    v("wall_time_budget_s", wall_time_budget_s, config::positive());
    v("linear_solver", linear_solver, config::Choice{{"sparse_ldl", "mumps"}});
  }
};

struct LocomotionConfig {
  double body_height_m = 0.42;
  Vec3 swing_kp_per_s2 = Vec3(400.0, 700.0, 350.0);  // Table 3.4
  Vec3 swing_kd_per_s = Vec3(180.0, 190.0, 250.0);
  double swing_apex_m = 0.10;
  double foothold_velocity_gain_s = 0.03;
  double foothold_max_step_m = 0.25;
  double early_contact_progress = 0.5;
  double lost_contact_grace_s = 0.02;
  double search_speed_mps = 0.5;
  double search_depth_m = 0.15;
  Vec3 stance_kd_Nms_per_rad = Vec3::Zero();
  bool stance_leg_gravity_compensation = true;
  MpcConfig mpc;
  std::vector<GaitSegment> gaits;        // first entry at t_s 0
  std::vector<CommandSegment> commands;  // piecewise constant
  std::vector<PushConfig> pushes;
  double evaluation_window_s = 5.0;      // velocity statistics over the last this many seconds
  bool plots = true;                     // run scripts/plot_locomotion.py at the end
  template <class V> void visit(V& v) {
    v("body_height_m", body_height_m, config::between(0.2, 0.6));
    v("swing_kp_per_s2", swing_kp_per_s2, config::non_negative());
    v("swing_kd_per_s", swing_kd_per_s, config::non_negative());
    v("swing_apex_m", swing_apex_m, config::between(0.0, 0.3));
    v("foothold_velocity_gain_s", foothold_velocity_gain_s, config::between(0.0, 1.0));
    v("foothold_max_step_m", foothold_max_step_m, config::between(0.0, 1.0));
    v("early_contact_progress", early_contact_progress, config::between(0.0, 1.0));
    v("lost_contact_grace_s", lost_contact_grace_s, config::between(0.0, 1.0));
    v("search_speed_mps", search_speed_mps, config::between(0.01, 5.0));
    v("search_depth_m", search_depth_m, config::between(0.0, 0.5));
    v("stance_kd_Nms_per_rad", stance_kd_Nms_per_rad, config::non_negative());
    v("stance_leg_gravity_compensation", stance_leg_gravity_compensation);
    v("mpc", mpc);
    v("gaits", gaits);
    v("commands", commands);
    v("pushes", pushes);
    v("evaluation_window_s", evaluation_window_s, config::positive());
    v("plots", plots);
  }
};

}  // namespace quadsim::app
