// The locomotion scenario: the quadruped walks under the gait scheduler, the
// MPC in stance and the proposed swing law, through a command schedule,
// pushes and terrain.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <deque>
#include <random>

#include <Eigen/Eigenvalues>

#include "app/locomotion_config.h"
#include "app/log_histogram.h"
#include "app/config_io.h"
#include "app/observers.h"
#include "app/quadruped_plant.h"
#include "app/robot_scenario.h"
#include "app/scenario.h"
#include "app/segment_stats.h"
#include "core/rotation.h"

namespace quadsim::app {
namespace {


// The checks across fields of the controller's parameters, as input errors of the config file
// (ground_mu: the foot-ground friction, from which the MPC's mu follows unless set).
const LocomotionParams& checked(const LocomotionParams& p, const std::string& file, double ground_mu) {
  if (!p.mpc_mu && !(mpc_mu_for_ground(ground_mu) > 0.0))
    throw input_error(file, "locomotion.mpc.mu",
                      "unset, and the ground's friction (the robot's contact.friction x terrain.friction) is " +
                          config::number_text(ground_mu) +
                          "; the MPC needs a friction coefficient > 0: expected locomotion.mpc.mu in [0.01, 2] or a "
                          "friction > 0");
  if (!(p.mpc_fz_min_weights < p.mpc_fz_max_weights))
    throw input_error(file, "locomotion.mpc.fz_min_weights", "expected fz_min_weights < fz_max_weights");
  if (p.mpc_async_latency_s > 1.0 / p.mpc_rate_hz + 1e-12)
    throw input_error(file, "locomotion.mpc.async_latency_s",
                      "longer than one MPC period; expected <= 1 / locomotion.mpc.rate_hz");
  if (p.mpc_inertia_kgm2) {
    const Mat3& I = *p.mpc_inertia_kgm2;
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(I);
    if (!(I - I.transpose()).isZero(0.0) || !(eig.eigenvalues().minCoeff() > 0.0))
      throw input_error(file, "locomotion.mpc.inertia_kgm2", "expected a symmetric positive-definite 3x3 matrix (9 numbers, row by row)");
  }
  return p;
}

// The foot-ground Coulomb coefficient Bullet applies: the robot foot's times the terrain's.
double ground_friction(const sim::Quadruped& quadruped, const RunConfig& config) {
  return quadruped.config().contact.friction * config.terrain.friction;
}

// What the controller takes from the robot model, on ground of friction ground_mu (ground_friction()).
LocomotionRobot locomotion_robot(const sim::RobotModel& model, double ground_mu) {
  LocomotionRobot r{model.legs, model.body.mass_kg, model.body.com_B, model.trunk.inertia, model.config.torque_limit_Nm, model.config.foot_radius_m};
  r.composite_inertia_B = model.body.inertia_B;
  r.trunk_mass_kg = model.trunk.mass;
  r.trunk_com_B = model.trunk.com;
  r.ground_friction = ground_mu;
  return r;
}

// Refuses a command schedule that could walk the robot off the modelled ground
// (sim::kGroundReach_m): each segment's planar speed over its time, summed.
void check_reach(const RunConfig& config, const std::string& file) {
  // The commands alone; a push or a tracking error adds metres, not a hundred.
  constexpr double kReachMargin_m = 100.0;
  const std::vector<CommandSegment>& commands = config.locomotion.commands;
  double reach_m = 0.0;
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const double until_s = i + 1 < commands.size() ? commands[i + 1].t_s : config.duration_s;
    reach_m += std::hypot(commands[i].vx_mps, commands[i].vy_mps) * std::max(0.0, std::min(until_s, config.duration_s) - commands[i].t_s);
  }
  if (reach_m > sim::kGroundReach_m - kReachMargin_m) {
    char problem[256];
    std::snprintf(problem, sizeof problem,
                  "value %s: the commands can take the robot %.0f m from the start, beyond the %.0f m of modelled ground; expected a shorter run",
                  config::number_text(config.duration_s).c_str(), reach_m, sim::kGroundReach_m - kReachMargin_m);
    throw input_error(file, "duration_s", problem);
  }
}

// A schedule entry counts from its t_s on, with this slack for rounding in t.
constexpr double kScheduleEpsilon_s = 1e-12;

// The entry of a time-ordered schedule in force at t; nullptr before the first.
template <class Entry>
const Entry* in_force(const std::vector<Entry>& schedule, double t) {
  const Entry* current = nullptr;
  for (const Entry& e : schedule) {
    if (e.t_s > t + kScheduleEpsilon_s) break;
    current = &e;
  }
  return current;
}

struct GaitChange {
  double t_s;
  Gait gait;
};

std::vector<std::string> locomotion_channels() {
  std::vector<std::string> c = state_channels();
  // mpc_*_count and the legs' *_early_contact_bool / *_lost_contact_bool cover every step since the previous row.
  for (const char* k : {"cmd_vx_mps", "cmd_vy_mps", "cmd_wz_rps", "height_ref_m", "pitch_ref_rad", "heading_ref_rad", "mpc_solves_count",
                        "mpc_iterations_count"})
    c.emplace_back(k);
  // What the controller was given: the truth unless `estimation` adds noise.
  for (const char* k : {"seen_base_z_m", "seen_base_roll_rad", "seen_base_pitch_rad", "seen_base_vx_mps",
                        "seen_base_vy_mps", "seen_base_vz_mps"})
    c.emplace_back(k);
  for (Leg leg : kAllLegs) {
    const std::string l(name(leg));
    for (const char* k : {"_stance_bool", "_scheduled_stance_bool", "_searching_bool", "_early_contact_bool",
                          "_lost_contact_bool"})
      c.push_back(l + k);
    for (const char* axis : {"x", "y", "z"}) c.push_back(l + "_f_mpc_" + axis + "_N");
    for (const char* axis : {"x", "y", "z"}) c.push_back(l + "_foot_ref_" + axis + "_m");
    for (const char* axis : {"x", "y", "z"}) c.push_back(l + "_foothold_" + axis + "_m");
    for (const char* j : {"abduction", "hip", "knee"}) c.push_back(l + "_" + j + "_q_ref_rad");
  }
  // The disturbances: the push on the base (world frame; the largest since the previous row)
  // and the ground's height under the base origin.
  for (const char* k : {"push_fx_N", "push_fy_N", "push_fz_N", "terrain_z_m"}) c.emplace_back(k);
  return c;
}

void append_seen_state(const RobotState& seen, std::vector<double>& row) {
  const Vec3 rpy = rpy_from_rotation(seen.base.R_WB.toRotationMatrix());
  row.push_back(seen.base.p_W.z());
  row.push_back(rpy.x());
  row.push_back(rpy.y());
  for (int i = 0; i < 3; ++i) row.push_back(seen.base.v_W[i]);
}

// Events of single steps since the last logged row: at a 100 Hz log and 1 kHz
// physics, a 1 ms contact event or a 40 Hz MPC solve would otherwise show in
// a row only when it falls on a logged step.
struct EventsSinceRow {
  int mpc_solves = 0;
  int mpc_iterations = 0;
  PerLeg<bool> early{};
  PerLeg<bool> lost{};
  Vec3 push_W = Vec3::Zero();  // the push of largest norm
  void add_push(const Vec3& f_W) {
    if (f_W.norm() > push_W.norm()) push_W = f_W;
  }
  void add(const LocomotionDiagnostics& d) {
    if (d.mpc_solved_this_step) {
      ++mpc_solves;
      mpc_iterations += d.mpc_iterations;
    }
    for (Leg leg : kAllLegs) {
      early[index(leg)] = early[index(leg)] || d.legs[index(leg)].early_contact_event;
      lost[index(leg)] = lost[index(leg)] || d.legs[index(leg)].lost_contact_event;
    }
  }
};

void append_diagnostics(const Command& cmd, const RobotState& seen, const LocomotionDiagnostics& d,
                        EventsSinceRow& events, std::vector<double>& row) {
  row.push_back(cmd.vx_mps);
  row.push_back(cmd.vy_mps);
  row.push_back(cmd.wz_rps);
  row.push_back(d.height_ref_m);
  row.push_back(d.pitch_ref_rad);
  row.push_back(d.heading_ref_rad);
  row.push_back(events.mpc_solves);
  row.push_back(events.mpc_iterations);
  append_seen_state(seen, row);
  for (Leg leg : kAllLegs) {
    const LegDiagnostics& l = d.legs[index(leg)];
    row.push_back(l.phase == LegPhase::kStance);
    row.push_back(l.scheduled == LegPhase::kStance);
    row.push_back(l.searching);
    row.push_back(events.early[index(leg)]);
    row.push_back(events.lost[index(leg)]);
    for (int i = 0; i < 3; ++i) row.push_back(l.f_W[i]);
    for (int i = 0; i < 3; ++i) row.push_back(l.p_ref_W[i]);
    for (int i = 0; i < 3; ++i) row.push_back(l.foothold_W[i]);
    for (int i = 0; i < 3; ++i) row.push_back(l.q_ref[i]);
  }
}


using LocomotionStep = Step<RobotState, Command, LocomotionOutput>;

// The command schedule and the gait schedule, as one Command at any time;
// a command set from outside (Simulation::set_command) replaces both from then on.
class LocomotionSchedule {
 public:
  LocomotionSchedule(const std::vector<CommandSegment>& commands, const std::vector<GaitChange>& gaits,
                     double body_height_m)
      : commands_(commands), gaits_(gaits), body_height_m_(body_height_m) {}
  Command at(double t) const {
    if (set_) return *set_;
    const CommandSegment* segment = in_force(commands_, t);
    const CommandSegment s = segment ? *segment : CommandSegment{};  // before the first: at rest
    Command c{s.vx_mps, s.vy_mps, s.wz_rps};
    c.body_height_m = s.body_height_m > 0.0 ? s.body_height_m : body_height_m_;
    c.body_pitch_rad = s.body_pitch_rad;
    c.gait = &in_force(gaits_, t)->gait;  // the first gait starts at t_s 0 (load_gaits)
    return c;
  }
  void set(const Command& command) { set_ = command; }

 private:
  const std::vector<CommandSegment>& commands_;
  const std::vector<GaitChange>& gaits_;
  double body_height_m_;
  std::optional<Command> set_;
};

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
    const Vec3 rpy = rpy_from_rotation(R);
    yaw_change_rad += wrap_angle(rpy.z() - last_yaw_);
    last_yaw_ = rpy.z();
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
    const Vec3 v_h = Eigen::AngleAxisd(-rpy.z(), Vec3::UnitZ()) * s.base.v_W;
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

// A gait file that is not there: the key, the path and the gait files beside it and in the
// scenario's gaits/ folder (paths relative to the scenario, as it would name them).
InputError missing_gait(const std::filesystem::path& gait, const std::string& file, const std::string& key) {
  namespace fs = std::filesystem;
  const fs::path config_dir = fs::absolute(file).parent_path();
  std::vector<std::string> names, stems;
  std::string suggestion;
  for (const fs::path& dir : {gait.parent_path(), config_dir / "gaits"}) {
    if (dir == config_dir) continue;  // the scenarios' own folder: its files are scenarios, not gaits
    std::error_code ec;
    std::vector<fs::path> found;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().extension() == ".yaml") found.push_back(e.path());
    std::sort(found.begin(), found.end());
    for (const fs::path& p : found) {
      const std::string shown = p.lexically_relative(config_dir).string();
      if (std::find(names.begin(), names.end(), shown) != names.end()) continue;
      names.push_back(shown);
      stems.push_back(p.stem().string());
      if (suggestion.empty() && p.stem() == gait.stem()) suggestion = " (did you mean '" + shown + "'?)";
    }
  }
  if (suggestion.empty()) {
    const std::string close = config::closest_name(gait.stem().string(), stems);
    for (std::size_t i = 0; i < stems.size() && !close.empty(); ++i)
      if (close == stems[i]) suggestion = " (did you mean '" + names[i] + "'?)";
  }
  std::string listed;
  for (const std::string& n : names) listed += (listed.empty() ? "" : ", ") + n;
  return input_error(file, key, "file '" + gait.lexically_relative(config_dir).string() + "' not found" + suggestion +
                                    "; expected a gait YAML, relative to " + file +
                                    (listed.empty() ? std::string() : ": one of " + listed));
}

std::vector<GaitChange> load_gaits(const LocomotionConfig& lc, const std::string& file) {
  if (lc.gaits.empty() || lc.gaits.front().t_s != 0.0)
    throw input_error(file, "locomotion.gaits", "expected a list whose first entry has t_s 0");
  std::vector<GaitChange> changes;
  for (std::size_t i = 0; i < lc.gaits.size(); ++i) {
    const GaitSegment& g = lc.gaits[i];
    std::error_code ec;
    if (!std::filesystem::is_regular_file(g.gait.path, ec))
      throw missing_gait(g.gait.path, file, "locomotion.gaits[" + std::to_string(i) + "].gait");
    changes.push_back({g.t_s, load_gait(g.gait.path)});
  }
  for (std::size_t i = 1; i < changes.size(); ++i)
    if (!(changes[i].t_s > changes[i - 1].t_s))
      throw input_error(file, "locomotion.gaits[" + std::to_string(i) + "].t_s", "expected increasing times");
  for (std::size_t i = 1; i < lc.commands.size(); ++i)
    if (!(lc.commands[i].t_s > lc.commands[i - 1].t_s))
      throw input_error(file, "locomotion.commands[" + std::to_string(i) + "].t_s", "expected increasing times");
  return changes;
}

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

// A user's swing law (include/quadsim/controller.h) as the controller's SwingLaw.
class UserSwingLaw final : public SwingLaw {
 public:
  explicit UserSwingLaw(quadsim::SwingController& user) : user_(user) {}
  Vec3 torque(const LaikagoLeg&, const SwingLawInput& in, const RobotState& state) override {
    quadsim::SwingReference r;
    r.position = in.ref.foot.p_0;
    r.velocity = in.ref.foot.v_0;
    r.acceleration = in.ref.foot.a_0;
    r.q = in.ref.joint.q;
    r.qd = in.ref.joint.qd;
    r.qdd = in.ref.joint.qdd;
    r.foot_position_world = in.p_ref_W;
    r.foothold_world = in.foothold_W;
    r.gravity_hip = in.g_0;
    return user_.compute(static_cast<int>(index(in.leg)), in.phase, r, to_public(state));
  }

 private:
  quadsim::SwingController& user_;
};

class LocomotionScenario final : public Scenario {
 public:
  LocomotionScenario(const RunConfig& config, const std::filesystem::path& config_path)
      : config_(config),
        file_(config_path.string()),
        gaits_(load_gaits(config.locomotion, file_)),
        quadruped_(load_quadruped(config, sim::make_terrain(config.terrain, config.seed))),
        plant_(*quadruped_, config.locomotion.pushes, config.estimation, config.seed),
        controller_(checked(config.locomotion.controller, file_, ground_friction(*quadruped_, config)),
                    locomotion_robot(quadruped_->model(), ground_friction(*quadruped_, config)), gaits_.front().gait),
        schedule_(config_.locomotion.commands, gaits_, default_body_height_m()) {
    check_reach(config_, file_);
    reset_to_start(*quadruped_, config_, file_);
  }

  std::string describe() const override {
    std::string gaits;
    for (const GaitChange& g : gaits_) gaits += (gaits.empty() ? "" : " -> ") + g.gait.name;
    return "robot " + quadruped_->config().source.string() + ", gaits " + gaits + ", " +
           std::to_string(config_.locomotion.commands.size()) + " command segments, " +
           std::to_string(config_.locomotion.pushes.size()) + " pushes, terrain " + kTerrainNames(config_.terrain.type);
  }

  // validate: each command segment's full command, every key resolved.
  std::vector<std::string> details() const override {
    std::vector<std::string> lines;
    const std::vector<SegmentCommand> segs = segments();
    // Before the first segment (or without any) the schedule commands standing still at the default height.
    const double rest_until_s = segs.empty() ? config_.duration_s : segs.front().t_from_s;
    if (rest_until_s > 0.0) {
      char line[160];
      std::snprintf(line, sizeof line, "  before any segment: t 0-%g s, at rest (vx_mps 0, vy_mps 0, wz_rps 0), body_height_m %g, body_pitch_rad 0",
                    rest_until_s, default_body_height_m());
      lines.emplace_back(line);
    }
    for (std::size_t i = 0; i < segs.size(); ++i) {
      const SegmentCommand& c = segs[i];
      char line[320];
      std::snprintf(line, sizeof line,
                    "  segment %zu: t %g-%g s, vx_mps %g, vy_mps %g, wz_rps %g, body_height_m %g, body_pitch_rad %g, gait %s",
                    i, c.t_from_s, c.t_to_s, c.vx_mps, c.vy_mps, c.wz_rps, c.body_height_m, c.body_pitch_rad,
                    c.gait.empty() ? "-" : c.gait.c_str());
      lines.emplace_back(line);
    }
    return lines;
  }

  void start(const UserParts& user, const RunOptions* outputs) override;
  void add_user_observer(std::shared_ptr<quadsim::Observer> observer) override {
    user_observers_.push_back(std::make_unique<UserObserver<LocomotionStep>>(std::move(observer)));
    loop_->add(user_observers_.back().get());
  }
  std::optional<Stop> step() override { return loop_->step(); }
  std::optional<Stop> check() override { return loop_->check(); }
  const LoopResult& loop() const override { return loop_->result(); }
  double time_s() const override { return quadruped_->time_s(); }
  double fell_at_s() const override { return eval_->fell_at_s; }
  void add_figures(Summary& s) const override;
  bool finish_outputs(Summary& s, const RunOptions* outputs) override;

  RobotState truth() const override { return quadruped_->state(); }
  quadsim::MotionCommand command() const override { return to_public(schedule_.at(quadruped_->time_s())); }
  void set_command(const quadsim::MotionCommand& c) override;
  void apply_push(const Vec3& force_W, double duration_s, const Vec3& point_B) override {
    plant_.add_push({quadruped_->time_s(), duration_s, force_W, point_B});
  }
  void set_state(const RobotState& state) override { quadruped_->set_state(state); }
  const sim::Quadruped& quadruped() const override { return *quadruped_; }

 private:
  using Slot = ControllerSlot<LocomotionController, LocomotionOutput>;
  using LocomotionLoop = Loop<QuadrupedPlant, LocomotionSchedule, Slot, LocomotionStep>;

  std::vector<SegmentCommand> segments() const {
    std::vector<std::pair<double, std::string>> gaits;
    for (const GaitChange& g : gaits_) gaits.emplace_back(g.t_s, g.gait.name);
    return command_segments(config_.locomotion.commands, gaits, config_.duration_s, default_body_height_m());
  }
  double default_body_height_m() const {
    return config_.locomotion.body_height_m.value_or(quadruped_->config().nominal.body_height_m);
  }

  RunConfig config_;
  std::string file_;
  std::vector<GaitChange> gaits_;
  std::deque<Gait> set_gaits_;  // gaits set_command loaded from files (stable addresses for Command::gait)
  std::unique_ptr<sim::Quadruped> quadruped_;
  QuadrupedPlant plant_;
  LocomotionController controller_;
  LocomotionSchedule schedule_;
  std::unique_ptr<UserSwingLaw> user_swing_;
  std::unique_ptr<Slot> slot_;
  std::unique_ptr<LocomotionLoop> loop_;
  std::unique_ptr<LocomotionEvaluator> eval_;
  EventsSinceRow events_;
  std::optional<OutDirLock> out_lock_;
  std::unique_ptr<render::Recorder> recorder_;
  std::unique_ptr<LogObserver<LocomotionStep>> log_;
  std::unique_ptr<VideoObserver<LocomotionStep>> video_;
  std::unique_ptr<Progress> progress_;
  std::unique_ptr<ProgressObserver<LocomotionStep>> progress_line_;
  std::vector<std::unique_ptr<UserObserver<LocomotionStep>>> user_observers_;
  std::string controller_name_ = "built-in: MPC in stance, proposed swing law";
};

void LocomotionScenario::start(const UserParts& user, const RunOptions* outputs) {
  const double ground_mu = ground_friction(*quadruped_, config_);
  if (outputs) {
    out_lock_.emplace(prepare_out_dir(config_, *outputs));
    if (const auto& mu = config_.locomotion.controller.mpc_mu; mu && *mu > ground_mu)
      std::fprintf(stderr, "quadsim: warning: locomotion.mpc.mu %s is above the ground's friction %s (foot x terrain): planned forces can slip\n",
                   config::number_text(*mu).c_str(), config::number_text(ground_mu).c_str());
    recorder_ = std::make_unique<render::Recorder>(config_.video, outputs->out_dir, quadruped_->physics(), config_.duration_s);
  }
  reset_to_start(*quadruped_, config_, file_);
  if (user.swing_controller) {
    user_swing_ = std::make_unique<UserSwingLaw>(*user.swing_controller);
    controller_.set_swing_law(user_swing_.get());
    controller_name_ = "built-in MPC in stance, the user's swing law";
  }
  if (user.controller) controller_name_ = "the user's, for all four legs";
  slot_ = std::make_unique<Slot>(controller_, user.controller.get());
  loop_ = std::make_unique<LocomotionLoop>(plant_, schedule_, *slot_);
  loop_->set_interrupt_check(user.interrupted);
  eval_ = std::make_unique<LocomotionEvaluator>(config_, quadruped_->physics(), segments());
  loop_->add(eval_.get());
  if (outputs) {
    log_ = std::make_unique<LogObserver<LocomotionStep>>(
        outputs->out_dir / "log.csv", locomotion_channels(), log_decimation(config_.log.rate_hz, config_.physics.dt_s),
        [this](const LocomotionStep& s, std::vector<double>& row) {
          append_state(s.truth, row);
          append_diagnostics(s.command, s.seen, s.output.diagnostics, events_, row);
          for (int i = 0; i < 3; ++i) row.push_back(events_.push_W[i]);
          row.push_back(quadruped_->physics().terrain_height(s.truth.base.p_W.x(), s.truth.base.p_W.y()));
          events_ = {};
        },
        [this](const LocomotionStep& s) {
          events_.add(s.output.diagnostics);
          // The push this step applies (QuadrupedPlant::step acts at the state's time).
          events_.add_push(plant_.push_force_W(s.truth.time_s));
        });
    video_ = std::make_unique<VideoObserver<LocomotionStep>>(*recorder_, *quadruped_, [this](const LocomotionStep& s) {
      render::OverlayInfo info;
      info.gait = s.command.gait->name;
      info.command = s.command;
      info.push_force_W = plant_.push_force_W(s.truth.time_s);
      for (const LegDiagnostics& l : s.output.diagnostics.legs)
        if (l.phase == LegPhase::kSwing) info.footholds_W.push_back(l.foothold_W);
      return info;
    });
    loop_->add(log_.get());
    loop_->add(video_.get());
  }
  if (user.progress) {
    progress_ = std::make_unique<Progress>(true, config_.duration_s);
    progress_line_ = std::make_unique<ProgressObserver<LocomotionStep>>(*progress_);
    loop_->add(progress_line_.get());
  }
  for (const auto& o : user.observers) add_user_observer(o);
}

void LocomotionScenario::set_command(const quadsim::MotionCommand& c) {
  const std::string where = "set_command";
  for (const auto& [key, v] : {std::pair{"vx", c.vx}, std::pair{"vy", c.vy}, std::pair{"wz", c.wz}, std::pair{"body_pitch", c.body_pitch}})
    if (!std::isfinite(v)) throw input_error(where, key, "value " + config::number_text(v) + ", expected a finite number");
  if (!(c.body_height > 0.0 && c.body_height < 2.0))
    throw input_error(where, "body_height", "value " + config::number_text(c.body_height) + " m, expected in (0, 2) m");
  Command command{c.vx, c.vy, c.wz};
  command.body_height_m = c.body_height;
  command.body_pitch_rad = c.body_pitch;
  // A gait the config lists, by name; else a gait file.
  for (const GaitChange& g : gaits_)
    if (g.gait.name == c.gait) command.gait = &g.gait;
  for (const Gait& g : set_gaits_)
    if (!command.gait && g.name == c.gait) command.gait = &g;
  if (!command.gait) {
    std::error_code ec;
    if (c.gait.empty() || !std::filesystem::is_regular_file(c.gait, ec)) {
      std::string names;
      for (const GaitChange& g : gaits_) names += (names.empty() ? "" : ", ") + g.gait.name;
      throw input_error(where, "gait", "'" + c.gait + "' is neither a gait of the config (" + names + ") nor a gait YAML file");
    }
    command.gait = &set_gaits_.emplace_back(load_gait(c.gait));
  }
  schedule_.set(command);
}

void LocomotionScenario::add_figures(Summary& s) const {
  const LocomotionConfig& lc = config_.locomotion;
  const sim::RobotConfig& robot = quadruped_->config();
  const double ground_mu = ground_friction(*quadruped_, config_);
  const LoopResult& loop = loop_->result();
  add_statistics(*eval_, s);
  const LocomotionParams& cp = lc.controller;
  s["mpc_linear_solver"] = cp.mpc.solver.tuning.linear_solver == mpc::LinearSolver::kMumps ? "mumps" : "sparse_ldl";
  s["mpc_rate_hz"] = cp.mpc_rate_hz;
  s["mpc_async"] = cp.mpc_async;
  // The MPC's rigid body and where it came from (the robot model unless the config overrides it).
  const Mat3 inertia = cp.mpc_inertia_kgm2.value_or(mpc_body_inertia(cp, locomotion_robot(quadruped_->model(), ground_mu)));
  s["mpc_mass_kg"] = cp.mpc_mass_kg.value_or(quadruped_->model().body.mass_kg);
  s["mpc_inertia_kgm2"] = {inertia(0, 0), inertia(0, 1), inertia(0, 2), inertia(1, 1), inertia(1, 2), inertia(2, 2)};
  s["mpc_body_source"] = cp.mpc_mass_kg || cp.mpc_inertia_kgm2
                             ? "config (locomotion.mpc overrides)"
                             : std::string("robot model (URDF): whole mass, ") + kMpcBodyInertiaNames(cp.mpc_body_inertia) + " inertia";
  s["ground_friction"] = ground_mu;
  s["mpc_mu"] = cp.mpc_mu.value_or(mpc_mu_for_ground(ground_mu));
  s["mpc_mu_source"] = cp.mpc_mu ? "config (locomotion.mpc.mu)" : "ground friction / sqrt(2), at most 0.45";
  s["mpc_mu_above_ground"] = cp.mpc_mu && *cp.mpc_mu > ground_mu;
  const double sim_s = loop.sim_time_s;
  const double per_sim_s = sim_s > 0.0 ? 1.0 / sim_s : 0.0;
  s["wall_s_per_sim_s"] = {{"physics", loop.timing.plant_s * per_sim_s},
                           {"controller", loop.timing.controller_s * per_sim_s},
                           {"mpc", eval_->mpc_solve_total_s * per_sim_s},
                           {"observers", loop.timing.observers_s * per_sim_s}};
  s["final_position_m"] = {eval_->final_position_W.x(), eval_->final_position_W.y(), eval_->final_position_W.z()};
  s["terrain"] = kTerrainNames(config_.terrain.type);
  s["robot_path"] = robot.source.string();
  s["state_source"] = plant_.state_source();
  s["controller"] = controller_name_;
}

bool LocomotionScenario::finish_outputs(Summary& s, const RunOptions* outputs) {
  if (progress_) progress_->done();
  if (!outputs) return false;
  if (config_.locomotion.plots) {
    const std::string title = outputs->config_path.filename().string() + " @ " + git_revision();
    if (outputs->progress) std::fprintf(stderr, "  plotting (scripts/plot_locomotion.py) ...\n");
    const std::string problem = run_plot_script("plot_locomotion.py", outputs->out_dir, title);
    if (!problem.empty()) std::fprintf(stderr, "quadsim: plots skipped: %s\n", problem.c_str());
    s["plots_error"] = problem;
  }
  s["video"] = recorder_->finish();
  return recorder_->video_failed();
}

}  // namespace

Gait load_gait(const std::filesystem::path& file) {
  GaitFile gf;
  config::ConfigReader::read_file(file, gf, config::load_yaml(file));
  const std::string f = file.string();
  auto check4 = [&](std::size_t n, const char* key) {
    if (n != kNumLegs) throw input_error(f, key, "has " + std::to_string(n) + " entries; expected 4 (FR, FL, RR, RL)");
  };
  check4(gf.duty_factor.size(), "duty_factor");
  check4(gf.initial_phase.size(), "initial_phase");
  check4(gf.initial_state.size(), "initial_state");
  Gait g;
  g.name = file.stem().string();
  g.stance_duration_s = gf.stance_duration_s;
  for (Leg leg : kAllLegs) {
    const std::size_t i = index(leg);
    g.duty_factor[i] = gf.duty_factor[i];
    g.initial_phase[i] = gf.initial_phase[i];
    const std::string& s = gf.initial_state[i];
    if (s != "swing" && s != "stance")
      throw input_error(f, "initial_state[" + std::to_string(i) + "]", "value '" + s + "', expected swing or stance");
    g.initial_state[i] = s == "swing" ? LegPhase::kSwing : LegPhase::kStance;
  }
  if (!next_all_stance(g, 0.0, 0.0))
    throw input_error(f, "duty_factor", "no instant has all four legs in stance; gait changes need one");
  return g;
}

std::unique_ptr<Scenario> prepare_locomotion(const RunConfig& config, const std::filesystem::path& config_path) {
  return std::make_unique<LocomotionScenario>(config, config_path);
}

}  // namespace quadsim::app
