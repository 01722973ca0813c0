#include "app/scenarios/summary_schema.h"

#include "app/config/config_io.h"
#include "app/scenarios/scenario.h"

#include <algorithm>
#include <vector>

namespace quadsim::app {
namespace {

using T = SummaryType;

// Written by record_outcome() and finish_summary() (app/run/run_common.cc) for every kind.
constexpr SummaryKey kCommonKeys[] = {
    {"sim_time_s", T::kNumber, "simulated time the run reached"},
    {"wall_time_s", T::kNumber, "wall-clock time of the simulation loop"},
    {"real_time_factor", T::kNumber, "sim_time_s / wall_time_s (above 1: faster than real time)"},
    {"cpu_time_s", T::kNumber, "CPU time of the process over the loop, all threads"},
    {"steps", T::kNumber, "physics steps taken"},
    {"fell", T::kBool, "the robot fell (base below evaluation.min_base_height_m or tilted past evaluation.max_tilt_rad)"},
    {"fell_at_s", T::kNumber, "when it fell; null if it did not"},
    {"diverged", T::kBool, "the simulation diverged (a NaN or exploding state)"},
    {"diverged_at_s", T::kNumber, "when it diverged; null if it did not"},
    {"diverged_where", T::kString, "what diverged (the joint or body quantity); empty if nothing did"},
    {"scenario", T::kString, "the scenario kind (stand, locomotion, swing_leg)"},
    {"seed", T::kNumber, "the run's seed (noise, terrain)"},
    {"config_path", T::kString, "the scenario file, absolute"},
    {"git_revision", T::kString, "the source revision quadsim was built from"},
    {"slurm.job_id", T::kString, "SLURM_JOB_ID when run in a Slurm job (else slurm is null)"},
    {"slurm.array_job_id", T::kString, "SLURM_ARRAY_JOB_ID in an array task"},
    {"slurm.array_task_id", T::kString, "SLURM_ARRAY_TASK_ID in an array task"},
    {"interrupted", T::kBool, "a signal (SIGINT, SIGTERM, SIGHUP) stopped the run early"},
    {"signal", T::kString, "the signal's name; null if none"},
    {"interrupted_at_s", T::kNumber, "simulated time when it stopped; null if it was not interrupted"},
    {"report_wall_s", T::kNumber, "wall time spent writing report.html"},
};

// render::Recorder::finish() (stand and locomotion).
constexpr SummaryKey kVideoKeys[] = {
    {"video.file", T::kString, "the MP4 written; null without video or when it failed"},
    {"video.frames", T::kNumber, "frames rendered"},
    {"video.fps", T::kNumber, "frames per simulated second (video.fps)"},
    {"video.width", T::kNumber, "frame width, pixels"},
    {"video.height", T::kNumber, "frame height, pixels"},
    {"video.frames_dir", T::kString, "where the PNG frames went; null for none"},
    {"video.snapshots", T::kArray, "the snapshot PNGs written (video.snapshot_times_s)"},
    {"video.render_wall_s", T::kNumber, "wall time spent rendering and encoding"},
    {"video.error", T::kString, "why the video failed (exit 5); null if it did not"},
};

// app/scenarios/scenario_stand.cc
constexpr SummaryKey kStandKeys[] = {
    {"base_height_mean_m", T::kNumber, "mean base height after evaluation.settle_s"},
    {"base_height_std_m", T::kNumber, "its standard deviation"},
    {"max_tilt_rad", T::kNumber, "largest tilt of the base from upright after the settle time"},
    {"max_foot_slide_m", T::kNumber, "largest horizontal slide of a foot in contact after the settle time"},
    {"statistics_from_s", T::kNumber, "when the statistics start (evaluation.settle_s)"},
    {"robot_path", T::kString, "the robot YAML, absolute"},
    {"urdf_path", T::kString, "the robot's URDF, absolute"},
    {"state_source", T::kString, "what the controller was given (truth, noisy truth, sensors and estimator)"},
    {"controller", T::kString, "the built-in joint PD or the user's (quadsim::Controller)"},
    // RobotScenario::add_actuation (app/scenarios/robot_scenario.h): the actuators section as run, and each fault
    // ({joint or sensor, type, value, t_s, duration_s, acted, acted_from_s, acted_until_s}).
    {"actuators.model", T::kString, "actuators.model as run (ideal, motor)"},
    {"actuators.latency_s", T::kNumber, "actuators.latency_s as run"},
    {"actuators.latency_steps", T::kNumber, "the command delay in physics steps"},
    {"actuators.loop_period_steps", T::kNumber, "physics steps per tick of the low-level loop"},
    {"faults", T::kArray, "each fault: joint or sensor, type, value, t_s, duration_s, acted, acted_from_s, acted_until_s"},
};

// app/scenarios/scenario_locomotion.cc (add_statistics, LocomotionScenario::add_figures and finish_outputs)
constexpr SummaryKey kLocomotionKeys[] = {
    {"evaluation_from_s", T::kNumber, "start of the velocity statistics window (the last locomotion.evaluation_window_s)"},
    {"vx_mean_mps", T::kNumber, "mean forward velocity in the window, heading frame"},
    {"vx_cmd_mps", T::kNumber, "commanded forward velocity in the window"},
    {"vx_rms_error_mps", T::kNumber, "RMS of forward velocity minus command in the window"},
    {"yaw_rate_mean_rps", T::kNumber, "mean yaw rate in the window"},
    {"yaw_rate_cmd_rps", T::kNumber, "commanded yaw rate in the window"},
    {"yaw_change_rad", T::kNumber, "yaw change over the window"},
    {"base_height_mean_m", T::kNumber, "mean base height after evaluation.settle_s"},
    {"base_height_std_m", T::kNumber, "its standard deviation"},
    {"height_ref_mean_m", T::kNumber, "mean of the controller's height reference over the same samples"},
    {"max_tilt_rad", T::kNumber, "largest tilt of the base from upright after the settle time"},
    {"early_contacts", T::kNumber, "touch-downs before the scheduled end of swing"},
    {"lost_contacts", T::kNumber, "stance feet that lost the ground, or late feet whose search found none"},
    {"touchdowns", T::kNumber, "touch-downs that ended a scheduled swing"},
    {"late_touchdowns", T::kNumber, "of those, found by a search after locomotion.touchdown_tolerance_s"},
    {"touchdown_error_ms_mean", T::kNumber, "mean absolute touch-down time error (contact minus schedule)"},
    {"touchdown_error_ms_max", T::kNumber, "largest absolute touch-down time error"},
    {"touchdown_error_ms_bias", T::kNumber, "mean signed touch-down time error (positive: late)"},
    {"swing_targets_out_of_reach", T::kNumber, "swing targets beyond the leg's reach, pulled in"},
    {"mpc_solves", T::kNumber, "MPC plans applied"},
    {"mpc_solve_ms_p50", T::kNumber, "median MPC solve wall time (informative: not deterministic)"},
    {"mpc_solve_ms_p99", T::kNumber, "99th percentile MPC solve wall time"},
    {"mpc_fallbacks", T::kNumber, "plans taken from the fallback (failure, budget, invalid or bad input)"},
    {"mpc_failures", T::kNumber, "solver failures, invalid solutions and bad inputs"},
    {"mpc_budget_overruns", T::kNumber, "solves longer than locomotion.mpc.wall_time_budget_s"},
    {"mpc_iterations_mean", T::kNumber, "mean Ipopt iterations per solve"},
    {"segment_settle_s", T::kNumber, "time after each command change left out of that segment's statistics"},
    {"segments", T::kArray, "per command segment: t_from_s, t_to_s, command and its velocity and height statistics"},
    {"gait_changes", T::kArray, "each gait change: time and gait"},
    {"mpc_linear_solver", T::kString, "Ipopt's linear solver (sparse_ldl or mumps)"},
    {"mpc_rate_hz", T::kNumber, "MPC solves per simulated second"},
    {"mpc_async", T::kBool, "the MPC solved on a second thread"},
    {"mpc_async_solves_on_worker", T::kNumber, "async MPC: solves run on its second thread (a core was free); 0 with sync"},
    {"mpc_async_solves_on_caller", T::kNumber, "async MPC: solves run on the loop's thread, no core being free (same results); 0 with sync"},
    {"mpc_mass_kg", T::kNumber, "mass of the MPC's rigid body"},
    {"mpc_inertia_kgm2", T::kArray, "inertia of the MPC's rigid body, 3x3 row by row, body frame"},
    {"mpc_body_source", T::kString, "where the MPC body came from (the robot model or the config's override)"},
    {"ground_friction", T::kNumber, "friction coefficient of the ground"},
    {"mpc_mu", T::kNumber, "the MPC's friction coefficient"},
    {"mpc_mu_source", T::kString, "where mpc_mu came from (the config, or the ground's friction)"},
    {"mpc_mu_above_ground", T::kBool, "the config's mpc_mu exceeds the ground's friction (feet may slip)"},
    {"wall_s_per_sim_s.physics", T::kNumber, "wall time in the physics per simulated second"},
    {"wall_s_per_sim_s.controller", T::kNumber, "wall time in the controller (MPC excluded) per simulated second"},
    {"wall_s_per_sim_s.mpc", T::kNumber, "wall time in MPC solves per simulated second"},
    {"wall_s_per_sim_s.observers", T::kNumber, "wall time in logging, video and statistics per simulated second"},
    {"final_position_m", T::kArray, "base position at the end, world x, y, z"},
    {"terrain", T::kString, "terrain.type"},
    {"robot_path", T::kString, "the robot YAML, absolute"},
    {"state_source", T::kString, "what the controller was given (truth, noisy truth, sensors and estimator)"},
    {"estimator", T::kString, "estimator.type"},
    {"estimator_velocity_rms_error_mps", T::kNumber, "RMS of the given base velocity minus the truth, from evaluation.settle_s"},
    {"estimator_height_rms_error_m", T::kNumber, "RMS of the given base height minus the truth"},
    {"estimator_yaw_drift_rad", T::kNumber, "given yaw minus true yaw at the run's end"},
    {"estimator_position_drift_m", T::kNumber, "horizontal distance of the given base position from the truth at the end"},
    {"estimator_position_drift_per_m", T::kNumber, "that drift per metre walked"},
    {"estimator_statistics_from_s", T::kNumber, "when the estimator statistics start"},
    {"controller", T::kString, "built-in, or the user's swing law or controller (include/quadsim/controller.h)"},
    {"plots_error", T::kString, "with locomotion.plots: why the plot script failed; null if it did not"},
    // RobotScenario::add_actuation (app/scenarios/robot_scenario.h): the actuators section as run, and each fault.
    {"actuators.model", T::kString, "actuators.model as run (ideal, motor)"},
    {"actuators.latency_s", T::kNumber, "actuators.latency_s as run"},
    {"actuators.latency_steps", T::kNumber, "the command delay in physics steps"},
    {"actuators.loop_period_steps", T::kNumber, "physics steps per tick of the low-level loop"},
    {"faults", T::kArray, "each fault: joint or sensor, type, value, t_s, duration_s, acted, acted_from_s, acted_until_s"},
};

// app/scenarios/scenario_swing_leg.cc
constexpr SummaryKey kSwingLegKeys[] = {
    {"controller", T::kString, "swing_leg.controller (proposed or jacobian_transpose)"},
    {"law", T::kString, "the law's name with its gains"},
    {"plant", T::kString, "swing_leg.plant (analytic or bullet)"},
    {"foot_error_max_m", T::kNumber, "largest foot error from the reference after the first period"},
    {"foot_error_rms_m", T::kNumber, "RMS foot error over the same samples"},
    {"foot_error_max_whole_run_m", T::kNumber, "largest foot error over the whole run, start included"},
    {"joint_error_max_rad", T::kArray, "largest joint error per joint (abduction, hip, knee)"},
    {"statistics_from_s", T::kNumber, "when the statistics start"},
    {"torque_max_nm", T::kNumber, "largest absolute joint torque applied, N·m"},
    {"saturated_steps", T::kNumber, "steps with a torque clipped at swing_leg.torque_limit_Nm"},
    {"near_singular_steps", T::kNumber, "steps below swing_leg.singular_sigma_m"},
    {"urdf_path", T::kString, "the leg's URDF with plant bullet; empty for analytic"},
    {"inertia", T::kString, "swing_leg.inertia"},
    {"controller_dynamics", T::kString, "swing_leg.controller_dynamics"},
    {"state_source", T::kString, "Bullet ground truth or the analytic plant's state"},
    {"figure_error", T::kString, "with swing_leg.plots: why the leg figure failed; empty if it did not"},
    {"plots_error", T::kString, "with swing_leg.plots: why the plot script failed; null if it did not"},
};

// A kind's own keys after the common ones (and the video's, for kinds that film).
std::vector<SummaryKey> joined(std::span<const SummaryKey> own, bool video) {
  std::vector<SummaryKey> keys(std::begin(kCommonKeys), std::end(kCommonKeys));
  if (video) keys.insert(keys.end(), std::begin(kVideoKeys), std::end(kVideoKeys));
  keys.insert(keys.end(), own.begin(), own.end());
  return keys;
}

}  // namespace

std::span<const SummaryKey> summary_keys(ScenarioKind kind) {
  static const std::vector<SummaryKey> stand = joined(kStandKeys, records_video(ScenarioKind::kStand));
  static const std::vector<SummaryKey> locomotion = joined(kLocomotionKeys, records_video(ScenarioKind::kLocomotion));
  static const std::vector<SummaryKey> swing_leg = joined(kSwingLegKeys, records_video(ScenarioKind::kSwingLeg));
  switch (kind) {
    case ScenarioKind::kStand: return stand;
    case ScenarioKind::kLocomotion: return locomotion;
    case ScenarioKind::kSwingLeg: return swing_leg;
  }
  return {};
}

bool summary_has(ScenarioKind kind, std::string_view path) {
  for (const SummaryKey& key : summary_keys(kind)) {
    if (path == key.path) return true;
    // An object above leaves: wall_s_per_sim_s, video.
    if (key.path.size() > path.size() && key.path.starts_with(path) && key.path[path.size()] == '.') return true;
    // Into an array: segments.0.vx_mean_mps.
    if (key.type == SummaryType::kArray && path.size() > key.path.size() && path.starts_with(key.path) &&
        path[key.path.size()] == '.')
      return true;
  }
  return false;
}

std::string nearest_summary_key(ScenarioKind kind, std::string_view path) {
  std::vector<std::string> paths;
  for (const SummaryKey& key : summary_keys(kind)) paths.emplace_back(key.path);
  return config::closest_name(std::string(path), paths);  // the config's did-you-mean rule
}

std::string_view summary_type_name(SummaryType type) {
  switch (type) {
    case SummaryType::kNumber: return "number";
    case SummaryType::kBool: return "bool";
    case SummaryType::kString: return "string";
    case SummaryType::kArray: return "array";
  }
  return "?";
}

bool summary_type_matches(SummaryType type, const Summary& value) {
  switch (type) {
    case SummaryType::kNumber: return value.is_number();
    case SummaryType::kBool: return value.is_boolean();
    case SummaryType::kString: return value.is_string();
    case SummaryType::kArray: return value.is_array();
  }
  return false;
}

}  // namespace quadsim::app
