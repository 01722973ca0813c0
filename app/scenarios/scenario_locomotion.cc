// The locomotion scenario: the quadruped walks under the gait scheduler, the
// MPC in stance and the proposed swing law, through a command schedule,
// pushes and terrain.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <deque>
#include <optional>
#include <random>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "app/config/locomotion_config.h"
#include "app/plant/estimation_stats.h"
#include "app/scenarios/locomotion_evaluator.h"
#include "app/scenarios/locomotion_log.h"
#include "app/scenarios/mpc_recording.h"
#include "app/config/config_io.h"
#include "app/scenarios/observers.h"
#include "app/plant/quadruped_plant.h"
#include "app/scenarios/robot_scenario.h"
#include "app/scenarios/scenario.h"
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

// A user's swing law (include/quadsim/controller.h) as the controller's SwingLaw.
class UserSwingLaw final : public SwingLaw {
 public:
  explicit UserSwingLaw(quadsim::SwingController& user) : user_(user) {}
  Vec3 torque(const ChainLeg&, const SwingLawInput& in, const RobotState& state) override {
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

class LocomotionScenario final : public RobotScenario<LocomotionController, LocomotionOutput, LocomotionSchedule> {
 public:
  LocomotionScenario(const RunConfig& config, const std::filesystem::path& config_path)
      : LocomotionScenario(config, config_path, load_gaits(config.locomotion, config_path.string())) {}

  std::string describe() const override {
    std::string gaits;
    for (const GaitChange& g : gaits_) gaits += (gaits.empty() ? "" : " -> ") + g.gait.name;
    return "robot " + quadruped_->config().source.string() + ", gaits " + gaits + ", " +
           std::to_string(config_.locomotion.commands.size()) + " command segments, " +
           std::to_string(config_.locomotion.pushes.size()) + " pushes, terrain " + kTerrainNames(config_.terrain.type);
  }
  std::vector<std::string> details() const override;

  void start(const UserParts& user, const RunOptions* outputs) override;
  double fell_at_s() const override { return eval_->fell_at_s; }
  void add_figures(Summary& s) const override;
  bool finish_outputs(Summary& s, const RunOptions* outputs) override;
  quadsim::MotionCommand command() const override { return to_public(schedule_.at(quadruped_->time_s())); }
  void set_command(const quadsim::MotionCommand& c) override;
  // Before start(): who sees each MPC problem (record_mpc_problems); its parameters in use.
  void set_mpc_hook(LocomotionController::MpcHook hook) { controller_.set_mpc_hook(std::move(hook)); }
  const mpc::MpcParams& mpc_params() const { return controller_.mpc_params(); }

 private:
  // The gaits are loaded first: a bad gait file is reported before the robot is loaded.
  LocomotionScenario(const RunConfig& config, const std::filesystem::path& config_path, std::vector<GaitChange> gaits)
      : RobotScenario(config, config_path, load_quadruped(config, sim::build_terrain(config.terrain, config.seed)),
                      config.locomotion.pushes),
        gaits_(std::move(gaits)),
        controller_(checked(config.locomotion.controller, file_, ground_friction(*quadruped_, config)),
                    locomotion_robot(quadruped_->model(), ground_friction(*quadruped_, config)), gaits_.front().gait),
        schedule_(config_.locomotion.commands, gaits_, default_body_height_m()) {
    check_reach(config_, file_);
    reset_to_start(*quadruped_, config_, file_);
  }
  std::vector<SegmentCommand> segments() const {
    std::vector<std::pair<double, std::string>> gaits;
    for (const GaitChange& g : gaits_) gaits.emplace_back(g.t_s, g.gait.name);
    return command_segments(config_.locomotion.commands, gaits, config_.duration_s, default_body_height_m());
  }
  double default_body_height_m() const {
    return config_.locomotion.body_height_m.value_or(*quadruped_->config().nominal.body_height_m);
  }

  std::vector<GaitChange> gaits_;
  std::deque<Gait> set_gaits_;  // gaits set_command loaded from files (stable addresses for Command::gait)
  LocomotionController controller_;
  LocomotionSchedule schedule_;
  std::unique_ptr<UserSwingLaw> user_swing_;
  std::unique_ptr<LocomotionEvaluator> eval_;
  std::unique_ptr<EstimationStats> estimation_;
  EventsSinceRow events_;
  std::string controller_name_ = "built-in: MPC in stance, proposed swing law";
};

// validate: each command segment's full command, every key resolved.
std::vector<std::string> LocomotionScenario::details() const {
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

void LocomotionScenario::start(const UserParts& user, const RunOptions* outputs) {
  const double ground_mu = ground_friction(*quadruped_, config_);
  if (const auto& mu = config_.locomotion.controller.mpc_mu; outputs && mu && *mu > ground_mu)
    std::fprintf(stderr, "quadsim: warning: locomotion.mpc.mu %s is above the ground's friction %s (foot x terrain): planned forces can slip\n",
                 config::number_text(*mu).c_str(), config::number_text(ground_mu).c_str());
  if (user.swing_controller) {
    user_swing_ = std::make_unique<UserSwingLaw>(*user.swing_controller);
    controller_.set_swing_law(user_swing_.get());
    controller_name_ = "built-in MPC in stance, the user's swing law";
  }
  if (user.controller) controller_name_ = "the user's, for all four legs";
  begin(user, outputs, controller_, schedule_);
  eval_ = std::make_unique<LocomotionEvaluator>(config_, quadruped_->physics(), segments());
  attach(*eval_);
  estimation_ = std::make_unique<EstimationStats>(config_.evaluation.settle_s);
  attach(std::make_unique<EstimationObserver<LocomotionStep>>(*estimation_));
  // The sensing channels only where the sensors or the estimator are not the truth: the logs before them stay as they were.
  const bool log_sensing = plant_.logs_sensing();
  std::vector<std::string> channels = locomotion_channels();
  if (log_sensing)
    for (std::string& c : sensing_channels()) channels.push_back(std::move(c));
  add_outputs(
      outputs, std::move(channels),
      [this, log_sensing](const LocomotionStep& s, std::vector<double>& row) {
        append_state(s.truth, row);
        append_diagnostics(s.command, s.seen, s.output.diagnostics, events_, row);
        for (int i = 0; i < 3; ++i) row.push_back(events_.push_W[i]);
        row.push_back(quadruped_->physics().terrain_height(s.truth.base.p_W.x(), s.truth.base.p_W.y()));
        if (log_sensing) append_sensing(plant_.readings(), s.seen, row);
        events_ = {};
      },
      [this](const LocomotionStep& s) {
        events_.add(s.output.diagnostics);
        // The push this step applies (QuadrupedPlant::step acts at the state's time).
        events_.add_push(plant_.push_force_W(s.truth.time_s));
      },
      [this](const LocomotionStep& s) {
        render::OverlayInfo info;
        info.gait = s.command.gait->name;
        info.command = s.command;
        info.push_force_W = plant_.push_force_W(s.truth.time_s);
        for (const LegDiagnostics& l : s.output.diagnostics.legs)
          if (l.phase == LegPhase::kSwing) info.footholds_W.push_back(l.foothold_W);
        return info;
      });
  end(user);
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
  const LoopResult& loop = this->loop();
  add_statistics(*eval_, s);
  const LocomotionParams& cp = lc.controller;
  s["mpc_linear_solver"] = cp.mpc.solver.tuning.linear_solver == mpc::LinearSolver::kMumps ? "mumps" : "sparse_ldl";
  s["mpc_rate_hz"] = cp.mpc_rate_hz;
  s["mpc_async"] = cp.mpc_async;
  const mpc::AsyncMpc::SolveCounts where = controller_.async_solve_counts();  // zeros with the sync MPC
  s["mpc_async_solves_on_worker"] = static_cast<double>(where.on_worker);
  s["mpc_async_solves_on_caller"] = static_cast<double>(where.on_caller);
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
  s["estimator"] = kEstimatorNames(plant_.estimator_type());
  estimation_->to_summary(s);
  s["controller"] = controller_name_;
  add_actuation(s);
}

bool LocomotionScenario::finish_outputs(Summary& s, const RunOptions* outputs) {
  if (outputs && config_.locomotion.plots) {
    const std::string title = outputs->config_path.filename().string() + " @ " + git_revision();
    if (outputs->progress) std::fprintf(stderr, "  plotting (scripts/plot_locomotion.py) ...\n");
    const std::string problem = run_plot_script("plot_locomotion.py", outputs->out_dir, title);
    if (!problem.empty()) std::fprintf(stderr, "quadsim: plots skipped: %s\n", problem.c_str());
    s["plots_error"] = problem;
  }
  return finish_log_and_video(s, outputs);
}

}  // namespace

std::unique_ptr<Scenario> prepare_locomotion(const RunConfig& config, const std::filesystem::path& config_path) {
  return std::make_unique<LocomotionScenario>(config, config_path);
}

mpc::MpcRecording record_mpc_problems(const RunConfig& config, const std::filesystem::path& config_path, double from_s,
                                      int problems, const UserParts& user) {
  const std::string file = config_path.string();
  if (config.scenario != ScenarioKind::kLocomotion)
    throw input_error(file, "scenario", std::string(kScenarioNames(config.scenario)) + ": the MPC's problems need scenario locomotion");
  if (config.locomotion.controller.mpc_async)
    throw input_error(file, "locomotion.mpc.async", "true: the problems are recorded from the synchronous MPC; expected false");
  LocomotionScenario scenario(config, config_path);
  mpc::MpcRecording rec;
  rec.robot = scenario.quadruped().config().source.stem().string();
  rec.params = scenario.mpc_params();
  rec.seed = config.seed;
  int timed = 0;
  scenario.set_mpc_hook([&](double t_s, const mpc::MpcInput& in, const mpc::MpcResult& result) {
    if (t_s < from_s - kScheduleEpsilon_s) rec.first_timed = rec.inputs.size() + 1;
    else ++timed;
    rec.t_s.push_back(t_s);
    rec.inputs.push_back(in);
    rec.loop_results.push_back(result);
  });
  scenario.start(user, nullptr);
  while (timed < problems) {
    std::optional<Stop> stop = scenario.time_s() < config.duration_s ? scenario.step() : std::optional<Stop>(Stop{Stop::Kind::kInterrupted, "the end of duration_s"});
    if (stop)
      throw std::runtime_error("record_mpc_problems: " + file + " stopped at t " + config::number_text(scenario.time_s()) +
                               " s (" + stop->where + ") after " + std::to_string(timed) + " of " +
                               std::to_string(problems) + " problems from t " + config::number_text(from_s) + " s");
  }
  return rec;
}

}  // namespace quadsim::app
