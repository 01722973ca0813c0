// The locomotion scenario's evaluator: tracking over the evaluation window,
// tilt after settling, falls, contacts and MPC timing, and their summary keys.
#pragma once

#include <string>
#include <vector>

#include "app/outputs/log_histogram.h"
#include "app/plant/quadruped_plant.h"
#include "app/run/run_common.h"
#include "app/config/run_config.h"
#include "app/scenarios/segment_stats.h"
#include "app/plant/simulate.h"
#include "app/outputs/summary.h"
#include "controllers/locomotion/locomotion_controller.h"
#include "core/rotation.h"
#include "sim/physics.h"

namespace quadsim::app {

using LocomotionStep = Step<RobotState, Command, LocomotionOutput>;

// Tracking statistics over the evaluation window, tilt after settling, falls, MPC timing.
class LocomotionEvaluator final : public Observer<LocomotionStep> {
 public:
  LocomotionEvaluator(const RunConfig& config, const sim::PhysicsWorld& world, std::vector<SegmentCommand> segments)
      : e_(config.evaluation), world_(world), eval_from_s(std::max(0.0, config.duration_s - config.locomotion.evaluation_window_s)),
        segments(std::move(segments), kSegmentSettle_s) {}
  std::optional<Stop> on_step(const LocomotionStep& step) override {
    const RobotState& s = step.truth;
    const double t = s.time_s;
    const Mat3 R = s.base.R_WB.toRotationMatrix();
    const double yaw = yaw_from_rotation(R);
    yaw_change_rad += wrap_angle(yaw - last_yaw_);
    last_yaw_ = yaw;
    const LocomotionDiagnostics& d = step.output.diagnostics;
    if (d.mpc_solved_this_step) {
      mpc_solve_total_s += d.mpc_solve_time_s;
      mpc_solve_times_s.add(d.mpc_solve_time_s);
    }
    early_contacts = d.early_contacts;
    lost_contacts = d.lost_contacts;
    touchdowns = d.touchdowns;
    late_touchdowns = d.late_touchdowns;
    touchdown_error_sum_s = d.touchdown_error_sum_s;
    touchdown_error_abs_sum_s = d.touchdown_error_abs_sum_s;
    touchdown_error_abs_max_s = d.touchdown_error_abs_max_s;
    swing_ik_clamped = d.swing_ik_clamped;
    mpc = d.mpc;
    final_position_W = s.base.p_W;
    if (fell_at_s < 0.0 && fallen(s, world_, e_)) {
      fell_at_s = t;
      if (e_.stop_on_fall) return Stop{Stop::Kind::kFell, "base height or tilt out of bounds"};
    }
    if (t >= e_.settle_s) max_tilt_rad = std::max(max_tilt_rad, tilt(R));
    note_gait(step);
    // Velocity in the heading frame, as commanded.
    const Vec3 v_h = Eigen::AngleAxisd(-yaw, Vec3::UnitZ()) * s.base.v_W;
    segments.add({t, v_h.x(), v_h.y(), s.base.omega_W.z(), s.base.p_W.z() - world_.terrain_height(s.base.p_W.x(), s.base.p_W.y())});
    if (t >= eval_from_s) {
      const Command& c = step.command;
      vx.add(v_h.x());
      vx_cmd.add(c.vx_mps);
      vx_sq_err += (v_h.x() - c.vx_mps) * (v_h.x() - c.vx_mps);
      yaw_rate.add(s.base.omega_W.z());
      yaw_rate_cmd.add(c.wz_rps);
      // The commanded height's meaning: base origin above the terrain under it.
      height.add(s.base.p_W.z() - world_.terrain_height(s.base.p_W.x(), s.base.p_W.y()));
      height_ref.add(d.height_ref_m);
    }
    return std::nullopt;
  }

  // A gait change as it happened: when the schedule asked for it (the command's
  // gait) and when the controller's scheduler switched (at the next instant
  // with all four feet in stance).
  struct GaitChangeSeen {
    std::string gait;
    double requested_at_s = -1.0;
    double in_effect_from_s = -1.0;
  };
  std::vector<GaitChangeSeen> gait_changes;

 private:
  void note_gait(const LocomotionStep& step) {
    const std::string& commanded = step.command.gait->name;
    const std::string& active = step.output.diagnostics.gait;
    const double t = step.truth.time_s;
    if (gait_changes.empty()) {
      gait_changes.push_back({active, t, t});  // the gait the run starts with
    } else if (commanded != last_commanded_) {
      gait_changes.push_back({commanded, t, -1.0});
    }
    last_commanded_ = commanded;
    for (GaitChangeSeen& g : gait_changes)
      if (g.in_effect_from_s < 0.0 && active == g.gait && active != last_active_) g.in_effect_from_s = t;
    last_active_ = active;
  }

  const EvaluationConfig& e_;
  const sim::PhysicsWorld& world_;
  double last_yaw_ = 0.0;
  std::string last_commanded_, last_active_;

 public:
  const double eval_from_s;
  SegmentStatistics segments;
  Stats vx, vx_cmd, yaw_rate, yaw_rate_cmd, height, height_ref;
  double vx_sq_err = 0.0, max_tilt_rad = 0.0, fell_at_s = -1.0, yaw_change_rad = 0.0, mpc_solve_total_s = 0.0;
  LogHistogram mpc_solve_times_s;  // constant memory over any run length (quantiles within 0.58 %)
  long early_contacts = 0, lost_contacts = 0, swing_ik_clamped = 0;  // running totals at the last step
  long touchdowns = 0, late_touchdowns = 0;
  double touchdown_error_sum_s = 0.0, touchdown_error_abs_sum_s = 0.0, touchdown_error_abs_max_s = 0.0;
  mpc::MpcStats mpc;
  Vec3 final_position_W = Vec3::Zero();
};

// The evaluator's figures of the run, into the summary.
void add_statistics(const LocomotionEvaluator& eval, Summary& s);

}  // namespace quadsim::app
