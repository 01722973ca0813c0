#include "app/scenarios/locomotion_evaluator.h"

#include <cmath>

namespace quadsim::app {

// The evaluator's figures of the run, into the summary.
void add_statistics(const LocomotionEvaluator& eval, Summary& s) {
  const mpc::MpcStats& mpc_stats = eval.mpc;
  s["evaluation_from_s"] = eval.eval_from_s;
  s["vx_mean_mps"] = mean_or_null(eval.vx);
  s["vx_cmd_mps"] = mean_or_null(eval.vx_cmd);
  s["vx_rms_error_mps"] = eval.vx.n > 0 ? Summary(std::sqrt(eval.vx_sq_err / static_cast<double>(eval.vx.n))) : Summary(nullptr);
  s["yaw_rate_mean_rps"] = mean_or_null(eval.yaw_rate);
  s["yaw_rate_cmd_rps"] = mean_or_null(eval.yaw_rate_cmd);
  s["yaw_change_rad"] = eval.yaw_change_rad;
  s["base_height_mean_m"] = mean_or_null(eval.height);
  s["base_height_std_m"] = stddev_or_null(eval.height);
  s["height_ref_mean_m"] = mean_or_null(eval.height_ref);
  s["max_tilt_rad"] = eval.max_tilt_rad;
  s["early_contacts"] = eval.early_contacts;
  s["lost_contacts"] = eval.lost_contacts;
  s["touchdowns"] = eval.touchdowns;
  s["late_touchdowns"] = eval.late_touchdowns;
  const double n_td = static_cast<double>(eval.touchdowns);
  s["touchdown_error_ms_mean"] = eval.touchdowns > 0 ? Summary(1e3 * eval.touchdown_error_abs_sum_s / n_td) : Summary(nullptr);
  s["touchdown_error_ms_max"] = eval.touchdowns > 0 ? Summary(1e3 * eval.touchdown_error_abs_max_s) : Summary(nullptr);
  s["touchdown_error_ms_bias"] = eval.touchdowns > 0 ? Summary(1e3 * eval.touchdown_error_sum_s / n_td) : Summary(nullptr);
  s["swing_targets_out_of_reach"] = eval.swing_ik_clamped;
  s["mpc_solves"] = mpc_stats.solves;
  s["mpc_solve_ms_p50"] = 1e3 * eval.mpc_solve_times_s.quantile(0.5);
  s["mpc_solve_ms_p99"] = 1e3 * eval.mpc_solve_times_s.quantile(0.99);
  s["mpc_fallbacks"] = mpc_stats.fallbacks;
  s["mpc_failures"] = mpc_stats.failures;
  s["mpc_budget_overruns"] = mpc_stats.budget_overruns;
  s["mpc_iterations_mean"] =
      mpc_stats.solves > 0 ? Summary(static_cast<double>(mpc_stats.total_iterations) / mpc_stats.solves) : Summary(nullptr);
  s["segment_settle_s"] = eval.segments.settle_s();
  s["segments"] = eval.segments.summary();
  // null in_effect_from_s: requested, but the run ended (or fell) before the switch.
  Summary changes = Summary::array();
  for (const LocomotionEvaluator::GaitChangeSeen& g : eval.gait_changes)
    changes.push_back({{"gait", g.gait},
                       {"requested_at_s", g.requested_at_s},
                       {"in_effect_from_s", g.in_effect_from_s >= 0.0 ? Summary(g.in_effect_from_s) : Summary(nullptr)}});
  s["gait_changes"] = changes;
}

}  // namespace quadsim::app
