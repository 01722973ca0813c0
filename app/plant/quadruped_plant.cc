#include "app/plant/quadruped_plant.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/config/config_io.h"
#include "core/input_error.h"
#include "core/rotation.h"

namespace quadsim::app {
namespace {

// Beyond these the simulation has exploded, whatever the controller. How far the
// robot has walked is no sign of it: a healthy hour-long trot goes kilometres.
constexpr double kMaxJointAngle_rad = 1e3;
constexpr double kMaxJointRate_rps = 1e3;
constexpr double kMaxBaseSpeed_mps = 1e2;         // per axis: ten times a cheetah
constexpr double kMaxBaseAngularRate_rps = 1e2;   // per axis: 16 turns a second
constexpr double kMaxDepthBelowTerrain_m = 1.0;   // the base has gone through the ground
// A push is active on [t_s, t_s + duration_s), times compared with this slack.
constexpr double kTimeEpsilon_s = 1e-12;

bool active(const PushConfig& p, double t) { return t >= p.t_s - kTimeEpsilon_s && t < p.t_s + p.duration_s - kTimeEpsilon_s; }

PerLeg<std::array<std::string, kJointsPerLeg>> joint_names(const sim::RobotConfig& robot) {
  PerLeg<std::array<std::string, kJointsPerLeg>> names;
  for (Leg leg : kAllLegs)
    std::copy_n(robot.legs[index(leg)].joints.begin(), kJointsPerLeg, names[index(leg)].begin());  // 3, by RobotConfig::check
  return names;
}

}  // namespace

QuadrupedPlant::QuadrupedPlant(sim::Quadruped& quadruped, std::vector<PushConfig> pushes, const SensingSetup& sensing,
                               unsigned seed, const ActuatorsConfig& actuators, std::vector<FaultConfig> faults,
                               const std::string& file)
    : quadruped_(quadruped),
      pushes_(std::move(pushes)),
      sensing_(sensing),
      rng_(seed),
      sensors_(sensing.sensors, joint_names(quadruped.config()), faults, seed, quadruped.physics().dt_s(), file),
      kalman_(sensing.estimator, quadruped.model().legs, quadruped.config().foot_radius_m, quadruped.physics().dt_s()),
      actuators_(actuators),
      delay_(static_cast<std::size_t>(std::lround(actuators.latency_s / quadruped.physics().dt_s()))),
      faults_(std::move(faults)),
      fault_records_(faults_.size()),
      fault_joints_(faults_.size()),
      locked_q_(faults_.size()) {
  const double dt = quadruped_.physics().dt_s();
  if (actuators_.loop_rate_hz) loop_period_steps_ = std::max(1L, std::lround(1.0 / (*actuators_.loop_rate_hz * dt)));
  if (actuators_.model == ActuatorModel::kMotor) {
    // check_faults_and_actuators has made sure the robot has its motors' figures.
    motors_ = quadruped_.config().motor->joint_motors();
    if (actuators_.torque_limit_Nm)
      for (std::size_t k = 0; k < kJointsPerLeg; ++k) motors_[k].torque_limit_Nm = (*actuators_.torque_limit_Nm)[static_cast<int>(k)];
  }
  for (std::size_t i = 0; i < faults_.size(); ++i)
    if (!faults_[i].joint.empty()) fault_joints_[i] = find_joint(quadruped_.config(), faults_[i].joint);
}

std::optional<std::string> QuadrupedPlant::divergence(const RobotState& s) const {
  auto bad = [](double x, double limit) { return !std::isfinite(x) || std::abs(x) > limit; };
  char buf[256];
  for (Leg leg : kAllLegs) {
    const LegState& ls = s.legs[index(leg)];
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      if (bad(ls.q[k], kMaxJointAngle_rad) || bad(ls.qd[k], kMaxJointRate_rps)) {
        std::snprintf(buf, sizeof buf, "joint %s: angle %g rad, rate %g rad/s",
                      quadruped_.config().legs[index(leg)].joints[k].c_str(), ls.q[k], ls.qd[k]);
        return std::string(buf);
      }
    }
  }
  const Vec3& p = s.base.p_W;
  const Vec3& v = s.base.v_W;
  const Vec3& w = s.base.omega_W;
  bool exploded = !p.allFinite();
  for (int i = 0; i < 3; ++i) exploded = exploded || bad(v[i], kMaxBaseSpeed_mps) || bad(w[i], kMaxBaseAngularRate_rps);
  if (!exploded && p.z() < quadruped_.physics().terrain_height(p.x(), p.y()) - kMaxDepthBelowTerrain_m) exploded = true;
  if (exploded) {
    std::snprintf(buf, sizeof buf, "base: position (%g, %g, %g) m, velocity (%g, %g, %g) m/s, angular rate (%g, %g, %g) rad/s",
                  p.x(), p.y(), p.z(), v.x(), v.y(), v.z(), w.x(), w.y(), w.z());
    return std::string(buf);
  }
  if (!s.base.R_WB.coeffs().allFinite()) return std::string("base: orientation is not finite");
  return std::nullopt;
}

const char* QuadrupedPlant::state_source() const {
  const EstimationConfig& e = sensing_.noise;
  const bool noisy = e.position_noise_m > 0 || e.velocity_noise_mps > 0 || e.orientation_noise_rad > 0 ||
                     e.angular_velocity_noise_rps > 0 || e.joint_angle_noise_rad > 0 || e.joint_rate_noise_rps > 0;
  const bool sensed = !sensors_.legs_report_truth();
  switch (sensing_.estimator.type) {
    case EstimatorType::kKalman:
      return "kalman estimator (IMU attitude filter, leg-kinematics Kalman filter) on the sensors";
    case EstimatorType::kTruth:
      return sensed ? "simulator ground truth of the base; joints and contacts from the sensors" : "simulator ground truth";
    case EstimatorType::kNoisyTruth:
      if (sensed)
        return noisy ? "simulator ground truth plus Gaussian noise (estimation section); joints and contacts from the sensors"
                     : "simulator ground truth of the base; joints and contacts from the sensors";
      return noisy ? "simulator ground truth plus Gaussian noise (estimation section)" : "simulator ground truth";
  }
  return "?";
}

void QuadrupedPlant::restart_sensing() {
  sensing_started_ = false;
  sensors_.restart();
}

RobotState QuadrupedPlant::sense(const RobotState& truth) {
  const SensorReadings& r = sensors_.read(truth);
  if (!sensing_started_) {
    sensing_started_ = true;
    // The run's start is known: the filter begins there, on the ground under it.
    const Vec3& p = truth.base.p_W;
    kalman_.reset(truth, quadruped_.physics().terrain_height(p.x(), p.y()));
  }
  RobotState s = truth;
  const bool sensed_legs = !sensors_.legs_report_truth();
  if (sensed_legs || sensing_.estimator.type == EstimatorType::kKalman)
    for (Leg leg : kAllLegs) {
      LegState& ls = s.legs[index(leg)];
      const LegReading& l = r.legs[index(leg)];
      ls.q = l.q;
      ls.qd = l.qd;
      ls.contact = l.contact;
      ls.f_contact_W = l.force_W;
    }
  if (sensing_.estimator.type == EstimatorType::kKalman) {
    kalman_.update(r);
    s.base = kalman_.base();
  } else if (sensing_.estimator.type == EstimatorType::kNoisyTruth) {
    add_estimation_noise(s);
  }
  // The feet where the controller would put them: the base it is given and the encoders.
  if (sensed_legs || sensing_.estimator.type == EstimatorType::kKalman)
    for (Leg leg : kAllLegs) {
      LegState& ls = s.legs[index(leg)];
      ls.p_foot_W = kalman_.foot_W(leg, s.base, ls.q);
      ls.p_contact_W = ls.p_foot_W - Vec3(0.0, 0.0, quadruped_.config().foot_radius_m);
    }
  return s;
}

void QuadrupedPlant::add_estimation_noise(RobotState& s) {
  const EstimationConfig& noise = sensing_.noise;
  std::normal_distribution<double> n(0.0, 1.0);
  auto add_noise = [&](Vec3& v, double sd) {
    if (sd > 0.0)
      for (int i = 0; i < 3; ++i) v[i] += sd * n(rng_);
  };
  add_noise(s.base.p_W, noise.position_noise_m);
  add_noise(s.base.v_W, noise.velocity_noise_mps);
  add_noise(s.base.omega_W, noise.angular_velocity_noise_rps);
  if (noise.orientation_noise_rad > 0.0) {
    Vec3 d(n(rng_), n(rng_), n(rng_));
    d *= noise.orientation_noise_rad;
    s.base.R_WB = (Quat(Eigen::AngleAxisd(d.norm(), d.norm() > 0 ? Vec3(d.normalized()) : Vec3::UnitX())) * s.base.R_WB)
                      .normalized();
  }
  for (LegState& ls : s.legs) {
    add_noise(ls.q, noise.joint_angle_noise_rad);
    add_noise(ls.qd, noise.joint_rate_noise_rps);
  }
}

Vec3 QuadrupedPlant::push_force_W(double t) const {
  Vec3 f = Vec3::Zero();
  for (const PushConfig& p : pushes_)
    if (active(p, t)) f += p.force_N;
  return f;
}

void QuadrupedPlant::step(const RobotCommand& command) {
  const double t = quadruped_.time_s();
  for (const PushConfig& p : pushes_)
    if (active(p, t)) quadruped_.push(p.force_N, p.point_B_m);
  const PerLeg<Vec3> tau = actuate(delay_.push(command), t);
  quadruped_.apply(tau);
  ++steps_;
  const double t_end = quadruped_.time_s();
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    if (!acting(faults_[i], t)) continue;
    FaultRecord& r = fault_records_[i];
    if (!r.first_s) r.first_s = t;
    r.last_s = t_end;  // it acted over this whole step
    r.since_row = true;
  }
}

PerLeg<Vec3> QuadrupedPlant::actuate(const RobotCommand& command, double t) {
  PerLeg<Vec3> q{}, qd{};
  quadruped_.joint_states(q, qd);
  // The low-level loop: the hybrid command's torque at its ticks, held in between.
  if (steps_ % loop_period_steps_ == 0)
    for (Leg leg : kAllLegs) held_tau_[index(leg)] = sim::hybrid_torque(command[index(leg)], q[index(leg)], qd[index(leg)]);
  // The joint faults acting now, per joint: a lock wins over limp, limp over a torque factor.
  PerLeg<Vec3> factor{};
  PerLeg<std::array<bool, kJointsPerLeg>> limp{}, locked{};
  PerLeg<Vec3> lock_q{};
  for (Leg leg : kAllLegs) factor[index(leg)] = Vec3::Ones();
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const bool on = acting(faults_[i], t);
    if (!on) locked_q_[i].reset();
    if (!on || !fault_joints_[i]) continue;
    const std::size_t l = index(fault_joints_[i]->leg), k = fault_joints_[i]->joint;
    switch (faults_[i].type) {
      case FaultType::kLimp: limp[l][k] = true; break;
      case FaultType::kTorqueFactor: factor[l][static_cast<int>(k)] *= faults_[i].value; break;
      case FaultType::kLocked:
        if (!locked_q_[i]) locked_q_[i] = q[l][static_cast<int>(k)];  // the angle when the fault began
        locked[l][k] = true;
        lock_q[l][static_cast<int>(k)] = *locked_q_[i];
        break;
      default: break;  // the encoder faults act on what the sensors report (sense())
    }
  }
  PerLeg<Vec3> tau{};
  if (actuators_.model == ActuatorModel::kIdeal) {
    RobotCommand held{};
    for (Leg leg : kAllLegs) held[index(leg)].tau = held_tau_[index(leg)];
    tau = quadruped_.limited(held);
  }
  for (Leg leg : kAllLegs) {
    const std::size_t l = index(leg);
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      const int j = static_cast<int>(k);
      const bool motor = actuators_.model == ActuatorModel::kMotor;
      if (locked[l][k])
        tau[l][j] = kLockedKp_Nm_per_rad * (lock_q[l][j] - q[l][j]) - kLockedKd_Nms_per_rad * qd[l][j];
      else if (limp[l][k])
        tau[l][j] = motor ? sim::friction_torque(motors_[k], qd[l][j]) : 0.0;  // the gearbox still rubs
      else if (motor)
        tau[l][j] = sim::motor_output_torque(motors_[k], held_tau_[l][j], qd[l][j], factor[l][j]);
      else if (factor[l][j] != 1.0)
        tau[l][j] *= factor[l][j];
    }
  }
  return tau;
}

std::vector<double> QuadrupedPlant::take_fault_flags() {
  std::vector<double> flags;
  for (FaultRecord& r : fault_records_) {
    flags.push_back(r.since_row ? 1.0 : 0.0);
    r.since_row = false;
  }
  return flags;
}

Summary QuadrupedPlant::actuators_summary() const {
  return {{"model", kActuatorModelNames(actuators_.model)},
          {"latency_s", actuators_.latency_s},
          {"latency_steps", delay_.delay_steps()},
          {"loop_period_steps", loop_period_steps_}};
}

std::unique_ptr<sim::Quadruped> load_quadruped(const RunConfig& config, const sim::Terrain& terrain) {
  const sim::RobotConfig robot = load_robot(config.robot.path);
  const RobotDescription description = sim::load_urdf(robot.urdf.path);
  if (description.find_link(robot.base_link) != 0)
    throw input_error(robot.source.string(), "base_link",
                      "'" + robot.base_link + "' is not the root link of " + robot.urdf.path.string());
  sim::PhysicsOptions options(config.physics);
  options.terrain = terrain;
  return std::make_unique<sim::Quadruped>(description, robot, options);
}

void reset_to_start(sim::Quadruped& quadruped, const RunConfig& config, const std::string& config_file) {
  // Bullet pushes a foot that starts inside the ground out at once, a jolt the
  // controller did not ask for (the Laikago's 0.48 m put its toes 5.8 mm in).
  constexpr double kStartPenetrationTolerance_m = 1e-6;
  const sim::RobotConfig& robot = quadruped.config();
  const double height_m = config.initial.base_height_m.value_or(*robot.nominal.drop_height_m);
  const Vec3 start_W(0.0, 0.0, quadruped.physics().terrain_height(0.0, 0.0) + height_m);
  quadruped.reset(start_W, robot.standing_pose_rad);
  double clearance_m = INFINITY;  // lowest toe point above the ground under it
  for (const LegState& leg : quadruped.state().legs) {
    const Vec3& p = leg.p_foot_W;
    clearance_m = std::min(clearance_m, p.z() - robot.foot_radius_m - quadruped.physics().terrain_height(p.x(), p.y()));
  }
  if (clearance_m < -kStartPenetrationTolerance_m) {
    const bool from_config = config.initial.base_height_m.has_value();
    char problem[256];
    std::snprintf(problem, sizeof problem,
                  "value %s puts the feet %.1f mm inside the ground at the standing pose; expected at least %.4f",
                  config::number_text(height_m).c_str(), -1e3 * clearance_m, height_m - clearance_m);
    throw input_error(from_config ? config_file : robot.source.string(),
                      from_config ? "initial.base_height_m" : "nominal.drop_height_m", problem);
  }
}

bool fallen(const RobotState& s, const sim::PhysicsWorld& world, const EvaluationConfig& e) {
  const double ground = world.terrain_height(s.base.p_W.x(), s.base.p_W.y());
  return s.base.p_W.z() - ground < e.min_base_height_m || tilt(s.base.R_WB.toRotationMatrix()) > e.max_tilt_rad;
}

}  // namespace quadsim::app
