// The simulated quadruped as the loop's plant (app/plant/simulate.h): the Bullet
// world, the pushes of a scenario, and on the sensing side the sensors
// (app/plant/sensors.h) and the estimator that makes what the controller sees.
#pragma once

#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "app/config/fault_config.h"
#include "app/config/faults.h"
#include "app/config/locomotion_config.h"
#include "app/config/run_config.h"
#include "app/config/sensing_config.h"
#include "app/plant/sensors.h"
#include "app/plant/state_estimator.h"
#include "sim/actuator.h"
#include "sim/quadruped.h"

namespace quadsim::app {

// What the sensing side of the plant is made of: the sensors, the estimator,
// and noisy_truth's noise (the `estimation` section).
struct SensingSetup {
  SensorsConfig sensors;
  EstimatorConfig estimator;
  EstimationConfig noise;
};
inline SensingSetup sensing_setup(const RunConfig& c) { return {c.sensors, c.estimator, c.estimation}; }

class QuadrupedPlant {
 public:
  // The quadruped outlives the plant. Noise draws come from `seed` only. The
  // sensors keep the sensor faults of `faults` and step() the joint ones (the
  // schedule is checked as it is read: check_faults_and_actuators); a bad
  // sensor fault target throws InputError naming `file`.
  QuadrupedPlant(sim::Quadruped& quadruped, std::vector<PushConfig> pushes, const SensingSetup& sensing, unsigned seed,
                 const ActuatorsConfig& actuators = {}, std::vector<FaultConfig> faults = {}, const std::string& file = "");
  // Ideal sensors and noisy_truth with this noise (the plant before `sensors` and `estimator`).
  QuadrupedPlant(sim::Quadruped& quadruped, std::vector<PushConfig> pushes, const EstimationConfig& noise, unsigned seed,
                 const ActuatorsConfig& actuators = {}, std::vector<FaultConfig> faults = {})
      : QuadrupedPlant(quadruped, std::move(pushes), SensingSetup{{}, {}, noise}, seed, actuators, std::move(faults)) {}

  RobotState state() const { return quadruped_.state(); }
  // Where the state is not finite or has exploded, naming the joint: a joint
  // angle or rate, or the base's speed or angular rate, beyond a physical bound,
  // or the base more than 1 m below the terrain under it. Distance travelled is
  // not divergence.
  std::optional<std::string> divergence(const RobotState& state) const;
  // What the controller is given: the joints and contacts from the sensors,
  // the base from the estimator (truth, truth plus the estimation section's
  // noise, or the kalman filter); the simulator's state is untouched.
  RobotState sense(const RobotState& truth);
  // The sensors' readings of the last sense().
  const SensorReadings& readings() const { return sensors_.last(); }
  // Whether the log gets the sensor and estimate channels (app/scenarios/locomotion_log.h
  // sensing_channels): anything but ideal sensors and the (noisy) truth.
  bool logs_sensing() const { return !sensors_.legs_report_truth() || !sensing_.sensors.imu.ideal() || estimator_type() == EstimatorType::kKalman; }
  EstimatorType estimator_type() const { return sensing_.estimator.type; }
  // The sensors and the estimator start again at the next sense() (after a set_state).
  void restart_sensing();
  // Applies the pushes active now, then steps the physics under the command as
  // the actuators pass it on: delayed by actuators.latency_s, the hybrid
  // command's PD evaluated by the low-level loop at its rate (its torque held
  // between ticks), limited by the ideal clamp or the motor's curve, and
  // changed by the joint faults acting now (limp, locked, torque_factor).
  void step(const RobotCommand& command);

  // One more push, from push.t_s on.
  void add_push(const PushConfig& push) { pushes_.push_back(push); }
  // The force pushing the base at time t (world frame, N): the sum of the active pushes.
  Vec3 push_force_W(double time_s) const;
  // What the controller was given, for the summary.
  const char* state_source() const;

  // The faults of the schedule and when each acted (every fault, the sensor ones too: acting is a matter of time).
  const std::vector<FaultConfig>& faults() const { return faults_; }
  const std::vector<FaultRecord>& fault_records() const { return fault_records_; }
  // Each fault's "acted since the last row" flag, read and cleared by the log.
  std::vector<double> take_fault_flags();
  // The actuators as the summary reports them: model, delay and loop period in physics steps.
  Summary actuators_summary() const;

  // A locked joint (FaultType::kLocked) is held by this stiff PD about the angle it had when the
  // fault began, not limited by the motor (the gearbox holds it): stable at a 1 kHz physics step
  // on the Laikago's and the A1's lightest link (kd dt / I < 2), deflecting tau / kp under load.
  static constexpr double kLockedKp_Nm_per_rad = 500.0;
  static constexpr double kLockedKd_Nms_per_rad = 2.0;

 private:
  // noisy_truth: today's Gaussian noise on the base and the joints, drawn in a fixed order from rng_.
  void add_estimation_noise(RobotState& s);

  sim::Quadruped& quadruped_;
  std::vector<PushConfig> pushes_;
  SensingSetup sensing_;
  std::mt19937_64 rng_;  // noisy_truth's noise
  SensorSuite sensors_;
  KalmanEstimator kalman_;
  bool sensing_started_ = false;
  // The joint torques for a command already delayed, at the present joint state.
  PerLeg<Vec3> actuate(const RobotCommand& command, double time_s);

  ActuatorsConfig actuators_;
  sim::CommandDelay delay_;
  long loop_period_steps_ = 1;
  long steps_ = 0;
  PerLeg<Vec3> held_tau_{};  // the low-level loop's torque, computed at its last tick and held until the next
  std::array<sim::MotorParams, kJointsPerLeg> motors_{};
  std::vector<FaultConfig> faults_;
  std::vector<FaultRecord> fault_records_;
  std::vector<std::optional<JointRef>> fault_joints_;  // the joint of each joint fault
  std::vector<std::optional<double>> locked_q_;        // the angle a locked fault holds, from its start
};

// Loads the config's robot YAML and URDF (checking that base_link is the
// URDF's root) into a simulated quadruped on the given terrain (throws InputError).
std::unique_ptr<sim::Quadruped> load_quadruped(const RunConfig& config, const sim::Terrain& terrain);

// Puts the robot where a run starts: the base level, initial.base_height_m (or
// the robot's nominal.drop_height_m) above the terrain at the origin, the legs
// in the standing pose, at rest. Throws InputError, naming the key that set
// the height, when a foot would start inside the ground: scenarios call it
// when they are prepared, to check, and as each run starts.
void reset_to_start(sim::Quadruped& quadruped, const RunConfig& config, const std::string& config_file);

// Fell: the base below evaluation.min_base_height_m above the terrain under it, or tilted past max_tilt_rad.
bool fallen(const RobotState& state, const sim::PhysicsWorld& world, const EvaluationConfig& evaluation);

}  // namespace quadsim::app
