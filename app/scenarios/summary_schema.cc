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
    {"sim_time_s", T::kNumber},     {"wall_time_s", T::kNumber},        {"real_time_factor", T::kNumber},
    {"cpu_time_s", T::kNumber},
    {"steps", T::kNumber},          {"fell", T::kBool},                 {"fell_at_s", T::kNumber},
    {"diverged", T::kBool},         {"diverged_at_s", T::kNumber},      {"diverged_where", T::kString},
    {"scenario", T::kString},       {"seed", T::kNumber},               {"config_path", T::kString},
    {"git_revision", T::kString},   {"slurm.job_id", T::kString},       {"slurm.array_job_id", T::kString},
    {"slurm.array_task_id", T::kString}, {"interrupted", T::kBool},     {"signal", T::kString},
    {"interrupted_at_s", T::kNumber}, {"report_wall_s", T::kNumber},
};

// render::Recorder::finish() (stand and locomotion).
constexpr SummaryKey kVideoKeys[] = {
    {"video.file", T::kString},     {"video.frames", T::kNumber},       {"video.fps", T::kNumber},
    {"video.width", T::kNumber},    {"video.height", T::kNumber},       {"video.frames_dir", T::kString},
    {"video.snapshots", T::kArray}, {"video.render_wall_s", T::kNumber}, {"video.error", T::kString},
};

// app/scenarios/scenario_stand.cc
constexpr SummaryKey kStandKeys[] = {
    {"base_height_mean_m", T::kNumber},
    {"base_height_std_m", T::kNumber},
    {"max_tilt_rad", T::kNumber},
    {"max_foot_slide_m", T::kNumber},
    {"statistics_from_s", T::kNumber},
    {"robot_path", T::kString},
    {"urdf_path", T::kString},
    {"state_source", T::kString},
    {"controller", T::kString},  // the built-in joint PD or the user's (quadsim::Controller)
    // RobotScenario::add_actuation (app/scenarios/robot_scenario.h): the actuators section as run, and each fault
    // ({joint or sensor, type, value, t_s, duration_s, acted, acted_from_s, acted_until_s}).
    {"actuators.model", T::kString},
    {"actuators.latency_s", T::kNumber},
    {"actuators.latency_steps", T::kNumber},
    {"actuators.loop_period_steps", T::kNumber},
    {"faults", T::kArray},
};

// app/scenarios/scenario_locomotion.cc (add_statistics, LocomotionScenario::add_figures and finish_outputs)
constexpr SummaryKey kLocomotionKeys[] = {
    {"evaluation_from_s", T::kNumber},
    {"vx_mean_mps", T::kNumber},
    {"vx_cmd_mps", T::kNumber},
    {"vx_rms_error_mps", T::kNumber},
    {"yaw_rate_mean_rps", T::kNumber},
    {"yaw_rate_cmd_rps", T::kNumber},
    {"yaw_change_rad", T::kNumber},
    {"base_height_mean_m", T::kNumber},
    {"base_height_std_m", T::kNumber},
    {"height_ref_mean_m", T::kNumber},
    {"max_tilt_rad", T::kNumber},
    {"early_contacts", T::kNumber},
    {"lost_contacts", T::kNumber},
    {"touchdowns", T::kNumber},
    {"late_touchdowns", T::kNumber},
    {"touchdown_error_ms_mean", T::kNumber},
    {"touchdown_error_ms_max", T::kNumber},
    {"touchdown_error_ms_bias", T::kNumber},
    {"swing_targets_out_of_reach", T::kNumber},
    {"mpc_solves", T::kNumber},
    {"mpc_solve_ms_p50", T::kNumber},
    {"mpc_solve_ms_p99", T::kNumber},
    {"mpc_fallbacks", T::kNumber},
    {"mpc_failures", T::kNumber},
    {"mpc_budget_overruns", T::kNumber},
    {"mpc_iterations_mean", T::kNumber},
    {"segment_settle_s", T::kNumber},
    {"segments", T::kArray},
    {"gait_changes", T::kArray},
    {"mpc_linear_solver", T::kString},
    {"mpc_rate_hz", T::kNumber},
    {"mpc_async", T::kBool},
    {"mpc_mass_kg", T::kNumber},
    {"mpc_inertia_kgm2", T::kArray},
    {"mpc_body_source", T::kString},
    {"ground_friction", T::kNumber},
    {"mpc_mu", T::kNumber},
    {"mpc_mu_source", T::kString},
    {"mpc_mu_above_ground", T::kBool},
    {"wall_s_per_sim_s.physics", T::kNumber},
    {"wall_s_per_sim_s.controller", T::kNumber},
    {"wall_s_per_sim_s.mpc", T::kNumber},
    {"wall_s_per_sim_s.observers", T::kNumber},
    {"final_position_m", T::kArray},
    {"terrain", T::kString},
    {"robot_path", T::kString},
    {"state_source", T::kString},
    {"estimator", T::kString},   // estimator.type
    {"estimator_velocity_rms_error_mps", T::kNumber},  // app/plant/estimation_stats.cc, from evaluation.settle_s
    {"estimator_height_rms_error_m", T::kNumber},
    {"estimator_yaw_drift_rad", T::kNumber},           // at the run's end
    {"estimator_position_drift_m", T::kNumber},        // horizontal, at the run's end
    {"estimator_position_drift_per_m", T::kNumber},    // per metre walked
    {"estimator_statistics_from_s", T::kNumber},
    {"controller", T::kString},  // built-in, or the user's swing law or controller (include/quadsim/controller.h)
    {"plots_error", T::kString},  // with locomotion.plots only
    // RobotScenario::add_actuation (app/scenarios/robot_scenario.h): the actuators section as run, and each fault
    // ({joint or sensor, type, value, t_s, duration_s, acted, acted_from_s, acted_until_s}).
    {"actuators.model", T::kString},
    {"actuators.latency_s", T::kNumber},
    {"actuators.latency_steps", T::kNumber},
    {"actuators.loop_period_steps", T::kNumber},
    {"faults", T::kArray},
};

// app/scenarios/scenario_swing_leg.cc
constexpr SummaryKey kSwingLegKeys[] = {
    {"controller", T::kString},
    {"law", T::kString},
    {"plant", T::kString},
    {"foot_error_max_m", T::kNumber},
    {"foot_error_rms_m", T::kNumber},
    {"foot_error_max_whole_run_m", T::kNumber},
    {"joint_error_max_rad", T::kArray},
    {"statistics_from_s", T::kNumber},
    {"torque_max_nm", T::kNumber},
    {"saturated_steps", T::kNumber},
    {"near_singular_steps", T::kNumber},
    {"urdf_path", T::kString},
    {"inertia", T::kString},
    {"controller_dynamics", T::kString},
    {"state_source", T::kString},
    {"figure_error", T::kString},  // with swing_leg.plots only
    {"plots_error", T::kString},   // with swing_leg.plots only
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
