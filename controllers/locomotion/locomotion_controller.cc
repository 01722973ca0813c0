#include "controllers/locomotion/locomotion_controller.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include "controllers/mpc/reference_trajectory.h"
#include "controllers/mpc/srb_model.h"
#include "core/rotation.h"

namespace quadsim {
namespace {

// Shrink factor and tries when a swing target lies out of the leg's reach.
constexpr double kReachShrink = 0.97;
constexpr int kReachTries = 12;
// A schedule time this close to an MPC instant counts as that instant.
constexpr double kTimeEpsilon_s = 1e-9;

Mat3 yaw_rotation(double yaw) { return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix(); }

}  // namespace

Mat3 mpc_body_inertia(const LocomotionParams& params, const LocomotionRobot& robot) {
  const bool composite = params.mpc_body_inertia == MpcBodyInertia::kComposite && !robot.composite_inertia_B.isZero(0.0);
  return composite ? robot.composite_inertia_B : robot.inertia_B;
}

mpc::MpcParams mpc_body_params(const LocomotionParams& params, const LocomotionRobot& robot) {
  mpc::MpcParams m = mpc::with_robot_body(params.mpc, params.mpc_mass_kg.value_or(robot.mass_kg),
                                          params.mpc_inertia_kgm2.value_or(mpc_body_inertia(params, robot)),
                                          params.mpc_fz_min_weights, params.mpc_fz_max_weights);
  m.mu = params.mpc_mu.value_or(mpc_mu_for_ground(robot.ground_friction));
  return m;
}

LocomotionController::LocomotionController(const LocomotionParams& params, const LocomotionRobot& robot,
                                           const Gait& initial_gait)
    : params_(params),
      robot_(robot),
      scheduler_(initial_gait),
      legs_{ChainLeg(robot.legs[0], "FR leg"), ChainLeg(robot.legs[1], "FL leg"), ChainLeg(robot.legs[2], "RR leg"),
            ChainLeg(robot.legs[3], "RL leg")},
      proposed_swing_(params.swing_gains, robot.torque_limit_Nm) {
  forces_W_.fill(Vec3::Zero());  // Eigen leaves vectors uninitialised; predict() reads these before the first plan
  params_.mpc = mpc_body_params(params, robot);
  mpc::validate(params_.mpc);
  if (params_.mpc_async)
    async_mpc_ = std::make_unique<mpc::AsyncMpc>(params_.mpc);
  else
    mpc_ = std::make_unique<mpc::ConvexMpc>(params_.mpc);
}

LocomotionController::~LocomotionController() = default;

void LocomotionController::set_mpc_hook(MpcHook hook) {
  if (async_mpc_) throw std::logic_error("LocomotionController::set_mpc_hook: the asynchronous MPC solves on its worker; a hook needs mpc_async off");
  mpc_hook_ = std::move(hook);
}

void LocomotionController::follow_gait(const Command& command, double t) {
  if (command.gait == nullptr || command.gait == gait_) return;
  // The first command names the gait the schedule started with.
  if (gait_ != nullptr || command.gait->name != scheduler_.gait_at(t).name) scheduler_.request(*command.gait, t);
  gait_ = command.gait;
}

Command LocomotionController::follow_command(const Command& command, double t, double yaw) {
  const double dt = t - followed_at_s_;
  followed_at_s_ = t;
  const auto toward = [dt](double from, double to, double rate) {
    if (rate <= 0.0) return to;
    return from + std::clamp(to - from, -rate * dt, rate * dt);
  };
  const Command before = followed_;
  followed_ = command;
  followed_.vx_mps = toward(before.vx_mps, command.vx_mps, params_.command_accel_mps2);
  followed_.vy_mps = toward(before.vy_mps, command.vy_mps, params_.command_accel_mps2);
  followed_.wz_rps = toward(before.wz_rps, command.wz_rps, params_.command_yaw_accel_rps2);
  const double limit = params_.max_heading_error_rad;
  const double ahead = wrap_angle(heading_rad_ + 0.5 * (before.wz_rps + followed_.wz_rps) * dt - yaw);
  heading_rad_ = wrap_angle(yaw + std::clamp(ahead, -limit, limit));
  diag_.heading_ref_rad = heading_rad_;
  return followed_;
}

Vec3 LocomotionController::command_velocity_W(const Command& command, double yaw) const {
  return yaw_rotation(yaw) * Vec3(command.vx_mps, command.vy_mps, 0.0);
}

BaseState LocomotionController::center_of_mass(const RobotState& state) const {
  if (robot_.trunk_mass_kg <= 0.0) {
    // No trunk given: the whole robot as one rigid body at its standing pose.
    BaseState com = state.base;
    const Vec3 r_com_W = state.base.R_WB * robot_.com_B;
    com.p_W += r_com_W;
    com.v_W += state.base.omega_W.cross(r_com_W);
    return com;
  }
  // Mass-weighted sums in the base frame: positions, and velocities relative to the base.
  double mass = robot_.trunk_mass_kg;
  Vec3 moment_B = robot_.trunk_com_B * robot_.trunk_mass_kg;
  Vec3 momentum_B = Vec3::Zero();
  for (Leg leg : kAllLegs) {
    const ChainLeg& model = legs_[index(leg)];
    const LegState& ls = state.legs[index(leg)];
    const ChainCom c = model.center_of_mass(ls.q);
    mass += c.mass_kg;
    moment_B += c.mass_kg * (model.params().p_BH + c.c);
    momentum_B += c.mass_kg * (c.J * ls.qd);
  }
  const Mat3 R = state.base.R_WB.toRotationMatrix();
  const Vec3 r_com_W = R * (moment_B / mass);
  BaseState com = state.base;
  com.p_W += r_com_W;
  com.v_W += state.base.omega_W.cross(r_com_W) + R * (momentum_B / mass);
  return com;
}

void LocomotionController::remember(const RobotState& state, double t) {
  // Only a predicting asynchronous MPC reads this: the states over the last lead.
  const double lead_s = plan_lead_s();
  if (lead_s <= 0.0) return;
  if (history_count_ == history_.size()) {  // full: twice the room, oldest first
    std::vector<StateSample> grown(std::max<std::size_t>(16, 2 * history_.size()));
    for (std::size_t i = 0; i < history_count_; ++i) grown[i] = history(i);
    history_ = std::move(grown);
    history_oldest_ = 0;
  }
  StateSample& newest = history_[(history_oldest_ + history_count_) % history_.size()];
  newest.t_s = t;
  newest.state = state;
  ++history_count_;
  // From the last lead or the start of the plan in force, whichever is later.
  const double from_s = std::max(t - lead_s, plan_started_s_);
  while (history_count_ > 2 && history(1).t_s <= from_s + kTimeEpsilon_s) {
    history_oldest_ = (history_oldest_ + 1) % history_.size();
    --history_count_;
  }
}

BaseState LocomotionController::predict(const BaseState& com, double lead_s) const {
  // The plan in force now stays in force until the planning instant (plans
  // change only on the grid), so the mean accelerations measured under it, over
  // the last lead at most, carry over. The single rigid body's model would not
  // do: the swinging legs' reactions on the trunk are missing from it, and its
  // pitch-rate prediction over 10 ms erred by 0.15 rad/s RMS (measured: 0.04).
  Vec3 a = Vec3::Zero(), alpha = Vec3::Zero();
  if (history_count_ > 1) {
    const StateSample& from = history(0);
    const StateSample& to = history(history_count_ - 1);
    const double dt = to.t_s - from.t_s;
    if (dt > 0.0) {
      // The centre of mass's velocity and the trunk's angular velocity; `to`
      // is the present, whose centre of mass is `com`.
      const BaseState com_from = center_of_mass(from.state);
      a = (com.v_W - com_from.v_W) / dt;
      alpha = (com.omega_W - com_from.omega_W) / dt;
    }
  }
  BaseState out = com;
  out.p_W += com.v_W * lead_s + 0.5 * a * lead_s * lead_s;
  out.v_W += a * lead_s;
  const Vec3 turn = (com.omega_W + 0.5 * alpha * lead_s) * lead_s;
  if (turn.norm() > 0.0) out.R_WB = Eigen::Quaterniond(Eigen::AngleAxisd(turn.norm(), turn.normalized())) * com.R_WB;
  out.omega_W += alpha * lead_s;
  return out;
}

double LocomotionController::plan_lead_s() const {
  return async_mpc_ && params_.mpc_async_predict ? params_.mpc_async_latency_s : 0.0;
}

Vec3 LocomotionController::nominal_foot_W(Leg leg, const Vec3& p_com_W, double yaw) const {
  // Under the hip, out by the thigh's lateral offset.
  const LegChainParams& p = legs_[index(leg)].params();
  Vec3 nominal_B = p.p_BH;
  nominal_B.y() += p.p_hip_to_pitch.y() + p.p_pitch_to_knee.y();
  nominal_B.z() = 0.0;
  return p_com_W + yaw_rotation(yaw) * nominal_B;
}

Vec3 LocomotionController::foothold(Leg leg, const RobotState& state, const Command& command, double t_td) const {
  const double yaw = yaw_from_rotation(state.base.R_WB.toRotationMatrix());
  const double ahead_s = std::max(0.0, t_td - state.time_s);
  const Vec3 v_des = command_velocity_W(command, heading_rad_);  // the MPC's reference velocity
  const Vec3 p_com_td = state.base.p_W + v_des * ahead_s;
  const Vec3 nominal = nominal_foot_W(leg, p_com_td, yaw + command.wz_rps * ahead_s);
  // Raibert on the hip's velocity, so that turning places the feet along the hip's arc.
  const Vec3 r_hip_W = nominal_foot_W(leg, Vec3::Zero(), yaw);
  Vec3 v = state.base.v_W + state.base.omega_W.cross(r_hip_W);
  const Vec3 v_hip_des = v_des + Vec3(0.0, 0.0, command.wz_rps).cross(r_hip_W);
  v.z() = 0.0;
  return raibert_foothold(nominal, v, v_hip_des, scheduler_.gait_at(t_td).stance_duration_s,
                          ground_height_m_ + robot_.foot_radius_m, params_.foothold);
}

void LocomotionController::update_phases(const RobotState& state, const Command& command, double t) {
  const ContactPhaseParams contact_params{params_.early_contact_progress, params_.lost_contact_grace_s,
                                          params_.touchdown_tolerance_s,
                                          params_.lost_contact_depth_m / params_.search_speed_mps};
  for (Leg leg : kAllLegs) {
    LegControl& c = control_[index(leg)];
    LegDiagnostics& d = diag_.legs[index(leg)];
    const LegState& ls = state.legs[index(leg)];
    ContactStepInput in;
    in.t_s = t;
    in.schedule = scheduler_.at(leg, t);
    in.lift_off_due = c.last_scheduled == LegPhase::kStance && in.schedule.phase == LegPhase::kSwing;
    in.contact = ls.contact;
    in.p_foot_W = ls.p_foot_W;
    in.p_foothold_W = c.foothold_W;
    c.last_scheduled = in.schedule.phase;
    const bool had_schedule = c.scheduled_touchdown_s.has_value();
    const ContactEvent event = advance(c, in, contact_params);
    if (had_schedule && c.phase == LegPhase::kStance) {
      const double e = c.touchdown_error_s;
      ++diag_.touchdowns;
      if (event == ContactEvent::kSearchTouchDown) ++diag_.late_touchdowns;  // found after a missed touch-down
      diag_.touchdown_error_sum_s += e;
      diag_.touchdown_error_abs_sum_s += std::abs(e);
      diag_.touchdown_error_abs_max_s = std::max(diag_.touchdown_error_abs_max_s, std::abs(e));
    }

    // Plan the foothold at lift-off, then re-plan it with the current velocity while the foot is in the air.
    const bool in_flight = event == ContactEvent::kLiftOff || event == ContactEvent::kNone;
    if (c.phase == LegPhase::kSwing && !c.searching && in_flight)
      c.foothold_W = foothold(leg, state, command, c.swing_start_s + c.swing_duration_s);
    if (event == ContactEvent::kEarlyTouchDown) ++diag_.early_contacts;
    if (is_lost_contact(event)) ++diag_.lost_contacts;
    d.early_contact_event = event == ContactEvent::kEarlyTouchDown;
    d.lost_contact_event = is_lost_contact(event);
    d.scheduled = in.schedule.phase;
    d.phase = c.phase;
    d.searching = c.searching;
    d.foothold_W = c.foothold_W;
  }
  // Ground height: mean of the supporting feet's ground points, each the toe's
  // lowest point raised by the sinkage it has under load.
  double sum = 0.0;
  int n = 0;
  for (Leg leg : kAllLegs) {
    if (control_[index(leg)].phase == LegPhase::kStance && state.legs[index(leg)].contact) {
      sum += state.legs[index(leg)].p_foot_W.z() - robot_.foot_radius_m + params_.foot_sinkage_m;
      ++n;
    }
  }
  if (n > 0) ground_height_m_ = sum / n;
}

void LocomotionController::plan_mpc(const RobotState& state, const Command& command, double t) {
  const int N = params_.mpc.horizon_steps;
  const double dt = params_.mpc.dt_s;
  mpc::MpcInput in;
  // The MPC's body is the robot's centre of mass, not the base origin, and it
  // moves with the legs (46 % of the Laikago's mass).
  // An asynchronous plan starts where the body will be when it is applied.
  const double lead_s = started_async_ ? plan_lead_s() : 0.0;  // the first plan is applied at once
  const BaseState com_now = center_of_mass(state);
  const BaseState com = lead_s > 0.0 ? predict(com_now, lead_s) : com_now;
  in.x0 = mpc::state_from_base(com);
  diag_.height_ref_m = ground_height_m_ + command.body_height_m;
  diag_.pitch_ref_rad = command.body_pitch_rad;
  // The commanded height is the base's: the COM's reference sits where the COM is relative to the base now.
  const double com_above_base_m = com_now.p_W.z() - state.base.p_W.z();
  // The heading held, when the plan starts, taken the short way round from the plan's yaw.
  const double yaw0 = in.x0[mpc::kYaw];
  const double heading = yaw0 + wrap_angle(heading_rad_ + command.wz_rps * lead_s - yaw0);
  mpc::ReferenceOptions shape;
  shape.pitch_rad = diag_.pitch_ref_rad;
  shape.heading_rad = heading;
  shape.max_velocity_error_mps = params_.max_velocity_error_mps;
  in.x_ref = mpc::make_reference(in.x0, command, diag_.height_ref_m + com_above_base_m, N, dt, shape);

  in.contact.resize(N);
  in.r_foot_W.resize(N);
  for (Leg leg : kAllLegs) {
    const LegControl& c = control_[index(leg)];
    const LegSchedule now = scheduler_.at(leg, t);
    const bool early = c.phase == LegPhase::kStance && now.phase == LegPhase::kSwing;
    bool swung = false;  // the foot has left its current stance point inside the horizon
    for (int k = 0; k < N; ++k) {
      const double tk = t + lead_s + k * dt;
      bool stance;
      if (c.searching)
        stance = false;
      else if (early && tk < t + now.remaining_s)
        stance = true;  // landed early: keep the actual contact until the scheduled swing would end
      else
        stance = scheduler_.at(leg, tk + kTimeEpsilon_s).phase == LegPhase::kStance;
      if (!stance) swung = true;
      in.contact[k][index(leg)] = stance;
      const Vec3 p_com = k == 0 ? com.p_W : Vec3(in.x_ref[k - 1].segment<3>(mpc::kPx));
      const Vec3 foot = (c.phase == LegPhase::kStance && !swung) ? c.stance_foot_W : c.foothold_W;
      in.r_foot_W[k][index(leg)] = foot - p_com;
    }
  }

  if (async_mpc_) {
    // Solved on the worker while physics goes on; applied mpc_async_latency_s later
    // (collect_async). The very first plan is applied at once.
    if (async_mpc_->pending()) apply(async_mpc_->collect(), params_.mpc_async_latency_s - lead_s, t);
    async_mpc_->submit(in, t + params_.mpc_async_latency_s);
    if (!started_async_) {
      apply(async_mpc_->collect(), 0.0, t);
      started_async_ = true;
    }
  } else {
    const mpc::MpcResult result = mpc_->solve(in);
    if (mpc_hook_) mpc_hook_(t, in, result);
    apply(result, 0.0, t);
  }
}

mpc::AsyncMpc::SolveCounts LocomotionController::async_solve_counts() const {
  return async_mpc_ ? async_mpc_->solve_counts() : mpc::AsyncMpc::SolveCounts{};
}

void LocomotionController::collect_async(double t) {
  if (!async_mpc_ || !async_mpc_->pending() || t < async_mpc_->apply_time_s() - kTimeEpsilon_s) return;
  apply(async_mpc_->collect(), params_.mpc_async_latency_s - plan_lead_s(), t);
}

void LocomotionController::apply(const mpc::MpcResult& result, double latency_s, double t) {
  plan_started_s_ = t;
  // A plan applied late uses the force it planned for the moment it is applied.
  const auto k = static_cast<std::size_t>(std::floor(latency_s / params_.mpc.dt_s + kTimeEpsilon_s));
  forces_W_ = (k == 0 || result.plan.empty()) ? result.f_W : result.plan[std::min(k, result.plan.size() - 1)];
  diag_.mpc_solved_this_step = true;
  diag_.mpc_iterations = result.iterations;
  diag_.mpc_solve_time_s = result.solve_time_s;
  mpc::MpcStats& s = diag_.mpc;
  ++s.solves;
  s.solved += result.status == mpc::MpcStatus::kSolved;
  s.fallbacks += mpc::is_fallback(result.status);
  s.failures += result.status == mpc::MpcStatus::kFallbackSolverFailed ||
                result.status == mpc::MpcStatus::kFallbackInvalid || result.status == mpc::MpcStatus::kFallbackBadInput;
  s.budget_overruns += result.solve_time_s > params_.mpc.solver.wall_time_budget_s;
  s.total_iterations += result.iterations;
  s.max_solve_time_s = std::max(s.max_solve_time_s, result.solve_time_s);
}

Vec3 LocomotionController::stance_torque(Leg leg, const RobotState& state) const {
  const LegState& ls = state.legs[index(leg)];
  const Mat3 R = state.base.R_WB.toRotationMatrix();
  const Vec3 f_H = R.transpose() * forces_W_[index(leg)];
  // The foot pushes on the ground with -f; the joints also hold up the leg's own links,
  // whose weight the single-rigid-body MPC counts in the body (tau = G(q) - J^T f, statics).
  const ChainLeg& model = legs_[index(leg)];
  if (!params_.stance_leg_gravity_compensation)
    return -model.jacobian(ls.q).transpose() * f_H - params_.stance_kd_Nms_per_rad.cwiseProduct(ls.qd);
  Vec3 G;
  const Mat3 J = model.jacobian_and_gravity_torque(ls.q, R.transpose() * Vec3(0.0, 0.0, -kGravity), &G);
  Vec3 tau = -J.transpose() * f_H - params_.stance_kd_Nms_per_rad.cwiseProduct(ls.qd);
  tau += G;
  return tau;
}

Vec3 LocomotionController::swing_torque(Leg leg, const RobotState& state, const FootSample& ref_W, double phase) {
  const ChainLeg& model = legs_[index(leg)];
  const LegState& ls = state.legs[index(leg)];
  const Mat3 R = state.base.R_WB.toRotationMatrix();
  const Vec3& w = state.base.omega_W;
  const Vec3 p_hip_W = state.base.p_W + R * model.params().p_BH;
  // The reference relative to the moving hip frame; the base's acceleration is not fed forward.
  swing::FootReference foot;
  foot.p_0 = R.transpose() * (ref_W.p - p_hip_W);
  foot.v_0 = R.transpose() * (ref_W.v - state.base.v_W - w.cross(ref_W.p - state.base.p_W));
  foot.a_0 = R.transpose() * ref_W.a;

  swing::SwingReference ref;
  std::optional<Vec3> pitch_origin;  // found only when a target is out of reach
  bool solved = false;
  for (int i = 0; i < kReachTries && !solved; ++i) {
    try {
      ref = swing::reference_from_foot(model, foot, KneeBranch::kBackward);
      solved = true;
    } catch (const std::exception&) {
      // Out of reach (or at full stretch): pull the target towards the hip, slow it down.
      if (!pitch_origin) pitch_origin = model.hip_pitch_position(ls.q);
      foot.p_0 = *pitch_origin + kReachShrink * (foot.p_0 - *pitch_origin);
      foot.v_0 *= kReachShrink;
      foot.a_0 *= kReachShrink;
      ++diag_.swing_ik_clamped;
    }
  }
  if (!solved) {
    ref.joint.q = ls.q;
    ref.joint.qd.setZero();
    ref.joint.qdd.setZero();
    ref.foot.p_0 = model.foot_position(ls.q);
  }
  SwingLawInput in;
  in.leg = leg;
  in.phase = phase;
  in.ref = ref;
  in.g_0 = R.transpose() * Vec3(0.0, 0.0, -kGravity);
  in.p_ref_W = ref_W.p;
  in.foothold_W = control_[index(leg)].foothold_W;
  LegDiagnostics& d = diag_.legs[index(leg)];
  d.p_ref_W = ref_W.p;
  d.q_ref = ref.joint.q;
  if (swing_law_) {
    d.near_singular = false;
    return swing_law_->torque(model, in, state);
  }
  const Vec3 tau = proposed_swing_.torque(model, in, state);
  d.near_singular = proposed_swing_.near_singular;
  return tau;
}

Vec3 ProposedSwingLaw::torque(const ChainLeg& model, const SwingLawInput& in, const RobotState& state) {
  const LegState& ls = state.legs[index(in.leg)];
  swing::SwingInput law_in;
  law_in.q = ls.q;
  law_in.qd = ls.qd;
  law_in.ref = in.ref;
  law_in.g_0 = in.g_0;
  swing::SwingLawOptions options;
  options.torque_limit_Nm = torque_limit_Nm_;
  options.exact_sigma_min = false;  // only near_singular is read here
  const swing::SwingTorque out = swing::proposed_swing_torque(model, law_in, gains_, options);
  near_singular = out.near_singular;
  return out.tau;
}

LocomotionOutput LocomotionController::compute(const RobotState& state, const Command& user_command) {
  const double t = state.time_s;
  follow_gait(user_command, t);
  const double yaw = yaw_from_rotation(state.base.R_WB.toRotationMatrix());
  if (!started_) {
    followed_ = user_command;
    followed_at_s_ = t;
    heading_rad_ = yaw;
    for (Leg leg : kAllLegs) {
      LegControl& c = control_[index(leg)];
      c.phase = LegPhase::kStance;
      c.last_scheduled = LegPhase::kStance;
      c.stance_foot_W = state.legs[index(leg)].p_foot_W;
      c.foothold_W = c.stance_foot_W;
    }
    double sum = 0.0;
    for (const LegState& ls : state.legs) sum += ls.p_foot_W.z() - robot_.foot_radius_m + params_.foot_sinkage_m;
    ground_height_m_ = sum / static_cast<double>(kNumLegs);
    next_mpc_s_ = t;
    started_ = true;
  }
  const Command command = follow_command(user_command, t, yaw);
  diag_.mpc_solved_this_step = false;
  remember(state, t);
  collect_async(t);
  update_phases(state, command, t);
  // next_mpc_s_ is the next planning instant, when a plan starts to act. A
  // predicting asynchronous plan is solved its latency ahead of it, so that
  // its steps fall on the same grid as the synchronous plans and the gait's
  // phase changes (the first plan is solved and applied at once).
  const double solve_ahead_s = started_async_ ? plan_lead_s() : 0.0;
  if (t >= next_mpc_s_ - solve_ahead_s - kTimeEpsilon_s) {
    plan_mpc(state, command, t);
    next_mpc_s_ += 1.0 / params_.mpc_rate_hz;
  }
  diag_.gait = scheduler_.gait_at(t).name;

  LocomotionOutput result;
  RobotCommand& out = result.torques;
  for (Leg leg : kAllLegs) {
    const LegControl& c = control_[index(leg)];
    LegDiagnostics& d = diag_.legs[index(leg)];
    if (c.phase == LegPhase::kStance) {
      d.f_W = forces_W_[index(leg)];
      out[index(leg)].tau = stance_torque(leg, state);
      continue;
    }
    d.f_W.setZero();
    FootSample ref;
    if (c.searching) {
      // Straight down from where the ground was expected, at the search speed, to the search depth.
      const double depth = std::min(params_.search_speed_mps * (t - c.search_start_s), params_.search_depth_m);
      ref.p = c.search_from_W - Vec3::UnitZ() * depth;
      if (depth < params_.search_depth_m) ref.v = -Vec3::UnitZ() * params_.search_speed_mps;
    } else {
      const SwingTrajectory traj{c.liftoff_W, c.foothold_W, params_.swing_apex_m, c.swing_duration_s,
                                 params_.touchdown_speed_mps};
      ref = traj.at(t - c.swing_start_s);
    }
    out[index(leg)].tau = swing_torque(leg, state, ref, (t - c.swing_start_s) / c.swing_duration_s);
  }
  result.diagnostics = diag_;
  return result;
}

}  // namespace quadsim
