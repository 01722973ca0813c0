// quadsim::Simulation: a scenario (app/scenarios/scenario.h) stepped, read and
// commanded from outside, with the command line's outputs as observers.
#include "quadsim/simulation.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "app/config/config_io.h"
#include "app/scenarios/robot_scenario.h"
#include "app/run/run_common.h"
#include "app/scenarios/scenario.h"
#include "app/simulation/simulation_impl.h"
#include "controllers/leg/chain_leg.h"
#include "core/input_error.h"
#include "sim/quadruped.h"

namespace quadsim {

Vector12 Controller::compute(const State&, const MotionCommand&) {
  throw std::logic_error("quadsim::Controller: override compute() (12 torques) or command() (a JointCommand)");
}

struct RobotLeg::Impl {
  ChainLeg leg;
};

RobotLeg::RobotLeg(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RobotLeg::~RobotLeg() = default;
RobotLeg::RobotLeg(RobotLeg&&) noexcept = default;
RobotLeg& RobotLeg::operator=(RobotLeg&&) noexcept = default;
Vector3 RobotLeg::foot_position(const Vector3& q) const { return impl_->leg.foot_position(q); }
Eigen::Matrix3d RobotLeg::jacobian(const Vector3& q) const { return impl_->leg.jacobian(q); }
Eigen::Matrix3d RobotLeg::mass_matrix(const Vector3& q) const { return impl_->leg.mass_matrix(q); }
Eigen::Matrix3d RobotLeg::coriolis(const Vector3& q, const Vector3& qd) const { return impl_->leg.coriolis(q, qd); }
Vector3 RobotLeg::gravity(const Vector3& q, const Vector3& g) const { return impl_->leg.gravity_torque(q, g); }
Vector3 RobotLeg::hip_position() const { return impl_->leg.params().p_BH; }

namespace {

Robot describe_robot(const sim::Quadruped& quadruped) {
  const sim::RobotModel& model = quadruped.model();
  const sim::RobotConfig& config = model.config;
  const RobotDescription& description = quadruped.physics().description();
  Robot r;
  r.name = config.source.stem().string();
  for (Leg leg : kAllLegs) {
    const std::size_t l = index(leg);
    r.leg_names.emplace_back(name(leg));
    r.foot_names.push_back(config.legs[l].foot);
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      const int j = static_cast<int>(3 * l + k);
      const std::string& joint = config.legs[l].joints[k];
      r.joint_names.push_back(joint);
      const JointDescription& jd = description.joints[description.find_joint(joint)];
      r.q_min[j] = config.has_position_limits() ? config.position_limit(k)[0] : jd.lower_rad;
      r.q_max[j] = config.has_position_limits() ? config.position_limit(k)[1] : jd.upper_rad;
      r.torque_limit[j] = config.torque_limit_Nm[static_cast<int>(k)];
      r.standing_q[j] = config.standing_pose_rad[static_cast<int>(k)];
    }
    r.legs.emplace_back(std::make_unique<RobotLeg::Impl>(RobotLeg::Impl{ChainLeg(model.legs[l], std::string(name(leg)) + " leg")}));
  }
  r.total_mass = description.total_mass_kg();
  return r;
}

Value value_of(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return Value();
    case nlohmann::json::value_t::boolean: return Value(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return Value(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return Value(static_cast<std::int64_t>(j.get<std::uint64_t>()));
    case nlohmann::json::value_t::number_float: return Value(j.get<double>());
    case nlohmann::json::value_t::string: return Value(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      Value::Array a;
      for (const auto& e : j) a.push_back(value_of(e));
      return Value(std::move(a));
    }
    case nlohmann::json::value_t::object: {
      Value::Object o;
      for (const auto& [k, v] : j.items()) o.emplace(k, value_of(v));
      return Value(std::move(o));
    }
    default: return Value();
  }
}

StopReason public_stop(const app::Stop& stop) {
  using K = app::Stop::Kind;
  StopReason r;
  r.kind = stop.kind == K::kFell          ? StopReason::Kind::kFell
           : stop.kind == K::kDiverged    ? StopReason::Kind::kDiverged
           : stop.kind == K::kInterrupted ? StopReason::Kind::kInterrupted
                                          : StopReason::Kind::kObserver;
  r.where = stop.where;
  return r;
}

}  // namespace

struct Simulation::Impl {
  app::RunConfig config;
  std::filesystem::path config_path;
  SimulationOptions options;
  std::optional<app::RunOptions> outputs;
  std::unique_ptr<app::Scenario> scenario;
  app::UserParts user;
  std::atomic<bool> interrupt{false};
  std::optional<StopReason> stop;
  std::optional<Robot> robot;
  std::chrono::steady_clock::time_point started;
  double started_cpu_s = 0.0;
  bool finished = false;
  app::RunResult result;  // once finished

  void build(std::unique_ptr<app::Scenario> prepared = nullptr) {
    scenario = prepared ? std::move(prepared) : app::prepare(config, config_path);
    user.controller = options.controller;
    user.swing_controller = options.swing_controller;
    user.progress = options.progress;
    user.interrupted = [this]() -> std::optional<std::string> {
      if (interrupt.exchange(false)) return std::string("interrupt()");
      if (const int signal = app::stop_signal()) return app::signal_name(signal);
      return std::nullopt;
    };
    if (options.swing_controller && config.scenario != app::ScenarioKind::kLocomotion)
      throw input_error(config_path.string(), "scenario",
                        std::string(app::kScenarioNames(config.scenario)) + " has no swing phase; a swing controller needs scenario locomotion");
    if (!options.out.empty()) {
      app::check_utf8_path(config::kCommandLine, "out", options.out.string());
      outputs = app::RunOptions{config_path, options.out, options.progress, options.report};
    }
    scenario->start(user, outputs ? &*outputs : nullptr);
    stop.reset();
    started = std::chrono::steady_clock::now();
    started_cpu_s = app::process_cpu_s();
  }
  void refuse_if_finished(const char* what) const {
    if (finished) throw std::logic_error(std::string("quadsim::Simulation::") + what + " after finish()");
  }
  // The outcome so far (fell, diverged, timing) and the scenario's figures.
  app::RunResult so_far() const {
    app::RunResult r;
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const double cpu_s = app::process_cpu_s() - started_cpu_s;
    app::record_outcome(app::outcome(scenario->loop(), wall_s, cpu_s, scenario->fell_at_s()), r);
    scenario->add_figures(r.summary);
    return r;
  }
  // What interrupted the loop ("" if nothing did): a signal's name or "interrupt()".
  std::string interrupted_by() const {
    return stop && stop->kind == StopReason::Kind::kInterrupted ? stop->where : std::string();
  }
  bool step_one() {
    if (auto s = scenario->step()) {
      stop = public_stop(*s);
      return false;
    }
    return true;
  }
};

Simulation::Simulation(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Simulation::Simulation(const std::filesystem::path& config_file, SimulationOptions options)
    : Simulation(app::make_simulation(app::load_run_config(config_file, options.set), config_file, options)) {}

Simulation Simulation::from_yaml(const std::string& yaml, const std::filesystem::path& base_dir, SimulationOptions options) {
  const std::filesystem::path label = base_dir / "(yaml text)";
  return app::make_simulation(app::load_run_config_text(yaml, label, options.set), label, options);
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

bool Simulation::step(long n) {
  impl_->refuse_if_finished("step");
  if (impl_->stop) return false;
  for (long i = 0; i < n; ++i)
    if (!impl_->step_one()) return false;
  return true;
}

bool Simulation::run_until(double t_s) {
  impl_->refuse_if_finished("run_until");
  if (impl_->stop) return false;
  const double half_step = 0.5 * impl_->config.physics.dt_s;
  while (impl_->scenario->time_s() < t_s - half_step)
    if (!impl_->step_one()) return false;
  return true;
}

Value Simulation::run() {
  run_until(duration());
  return finish();
}

Value Simulation::finish() {
  Impl& m = *impl_;
  if (m.finished) return app::to_value(m.result.summary);
  // The last state is checked, not controlled.
  if (!m.stop)
    if (auto s = m.scenario->check()) m.stop = public_stop(*s);
  app::RunResult r = m.so_far();
  r.video_failed = m.scenario->finish_outputs(r.summary, m.outputs ? &*m.outputs : nullptr);
  if (m.outputs)
    app::finish_summary(r.summary, m.config, *m.outputs, m.interrupted_by());
  else
    app::add_provenance(r.summary, m.config, m.config_path, m.interrupted_by());
  m.result = std::move(r);
  m.finished = true;
  return app::to_value(m.result.summary);
}

double Simulation::time() const { return impl_->scenario->time_s(); }
double Simulation::duration() const { return impl_->config.duration_s; }
double Simulation::timestep() const { return impl_->config.physics.dt_s; }
State Simulation::state() const { return app::to_public(impl_->scenario->truth()); }
MotionCommand Simulation::command() const { return impl_->scenario->command(); }
const std::optional<StopReason>& Simulation::stop_reason() const { return impl_->stop; }

void Simulation::set_command(const MotionCommand& command) {
  impl_->refuse_if_finished("set_command");
  impl_->scenario->set_command(command);
}

void Simulation::apply_push(const Vector3& force_N, double duration_s, const Vector3& point_B) {
  impl_->refuse_if_finished("apply_push");
  const std::string where = "apply_push";
  if (!force_N.allFinite() || force_N.cwiseAbs().maxCoeff() > 5000.0)
    throw input_error(where, "force", "expected finite components within +-5000 N");
  if (!(std::isfinite(duration_s) && duration_s > 0.0))
    throw input_error(where, "duration", "value " + config::number_text(duration_s) + " s, expected a finite time > 0");
  if (!point_B.allFinite() || point_B.cwiseAbs().maxCoeff() > 1.0)
    throw input_error(where, "point", "expected finite components within +-1 m of the base origin");
  impl_->scenario->apply_push(force_N, duration_s, point_B);
}

void Simulation::set_state(const State& state) {
  impl_->refuse_if_finished("set_state");
  const std::string where = "set_state";
  if (!std::isfinite(state.t) || !state.base_position.allFinite() || !state.base_quaternion.allFinite() ||
      !state.base_velocity.allFinite() || !state.base_angular_velocity.allFinite() || !state.q.allFinite() ||
      !state.qd.allFinite())
    throw input_error(where, "state", "expected finite numbers throughout");
  if (!(std::abs(state.base_quaternion.norm() - 1.0) < 1e-6))
    throw input_error(where, "base_quaternion", "norm " + config::number_text(state.base_quaternion.norm()) +
                                                    ", expected a unit quaternion (w x y z)");
  impl_->scenario->set_state(app::from_public(state));
}

void Simulation::reset(unsigned seed) {
  Impl& m = *impl_;
  if (m.outputs)
    throw input_error(m.config_path.string(), "reset",
                      "this simulation writes to " + m.outputs->out_dir.string() +
                          " and a reset would overwrite its log; expected a simulation without an out directory");
  m.config.seed = seed;
  m.finished = false;
  m.robot.reset();
  m.build();  // the user's observers stay attached (UserParts)
}

Value Simulation::summary() const {
  Impl& m = *impl_;
  if (m.finished) return app::to_value(m.result.summary);
  app::Summary s = m.so_far().summary;
  app::add_provenance(s, m.config, m.config_path, m.interrupted_by());
  return app::to_value(s);
}

void Simulation::add_observer(std::shared_ptr<Observer> observer) {
  if (!observer) throw std::invalid_argument("quadsim::Simulation::add_observer: null observer");
  impl_->scenario->add_user_observer(observer);
  impl_->user.observers.push_back(std::move(observer));
}

void Simulation::interrupt() { impl_->interrupt = true; }

const Robot& Simulation::robot() const {
  if (!impl_->robot) impl_->robot = describe_robot(impl_->scenario->quadruped());
  return *impl_->robot;
}

std::string Simulation::describe() const { return impl_->scenario->describe(); }

Value run_file(const std::filesystem::path& config_file, const std::vector<std::string>& set, const std::filesystem::path& out) {
  SimulationOptions options;
  options.set = set;
  options.out = out;
  return Simulation(config_file, options).run();
}

namespace app {

Simulation make_simulation(const RunConfig& config, const std::filesystem::path& config_path, SimulationOptions options,
                           std::unique_ptr<Scenario> prepared) {
  auto impl = std::make_unique<Simulation::Impl>();
  impl->config = config;
  impl->config_path = config_path;
  impl->options = std::move(options);
  impl->build(std::move(prepared));
  return Simulation(std::move(impl));
}

RunResult run_scenario(const RunConfig& config, const RunOptions& options) {
  quadsim::SimulationOptions o;
  o.out = options.out_dir;
  o.progress = options.progress;
  quadsim::Simulation simulation = make_simulation(config, options.config_path, o);
  simulation.run_until(config.duration_s);
  return finish_run(simulation);
}

RunResult finish_run(Simulation& simulation) {
  simulation.finish();
  return simulation.impl().result;
}

Value to_value(const Summary& summary) { return value_of(summary); }

}  // namespace app
}  // namespace quadsim
