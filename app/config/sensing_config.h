// The scenario's `sensors` and `estimator` sections (docs/design/estimation.md): what
// the robot's sensors report and what the controller is given from them.
// Every default is an ideal sensor and the simulator's truth, so a scenario
// without these sections runs as before.
#pragma once

#include "core/schema.h"

namespace quadsim::app {

// A sensor's sampling: rate_hz 0 samples every physics step; a latency is
// delivered at the first physics step at or after sample time + latency_s.
struct SamplingConfig {
  double rate_hz = 0.0;
  double latency_s = 0.0;
};

// The accelerometer: white noise density and bias random walk (the Kalibr /
// data-sheet convention: a sample at rate f has sigma = density * sqrt(f)).
struct AccelerometerConfig {
  double noise_density_mps2_per_sqrt_hz = 0.0;
  double bias_random_walk_mps3_per_sqrt_hz = 0.0;
  template <class V> void visit(V& v) {
    v("noise_density_mps2_per_sqrt_hz", noise_density_mps2_per_sqrt_hz, config::between(0.0, 1.0), "white noise density (sigma of a sample at rate f: density sqrt(f))");
    v("bias_random_walk_mps3_per_sqrt_hz", bias_random_walk_mps3_per_sqrt_hz, config::between(0.0, 1.0), "bias random walk density");
  }
};

struct GyroscopeConfig {
  double noise_density_rps_per_sqrt_hz = 0.0;
  double bias_random_walk_rps2_per_sqrt_hz = 0.0;
  template <class V> void visit(V& v) {
    v("noise_density_rps_per_sqrt_hz", noise_density_rps_per_sqrt_hz, config::between(0.0, 0.1), "white noise density");
    v("bias_random_walk_rps2_per_sqrt_hz", bias_random_walk_rps2_per_sqrt_hz, config::between(0.0, 0.1), "bias random walk density");
  }
};

// An IMU at the base origin, axes the body's: specific force and angular rate.
// A sample is the mean over the physics steps since the previous one (as an
// IMU's anti-alias filter and delta-velocity output would give).
struct ImuConfig {
  AccelerometerConfig accelerometer;
  GyroscopeConfig gyroscope;
  SamplingConfig sampling;
  template <class V> void visit(V& v) {
    v("accelerometer", accelerometer, "specific force, body axes");
    v("gyroscope", gyroscope, "angular rate, body axes");
    v("rate_hz", sampling.rate_hz, config::between(0.0, 1e5), "samples per second; 0: every physics step");
    v("latency_s", sampling.latency_s, config::between(0.0, 1.0), "a sample is delivered this much later");
  }
  bool ideal() const {
    return accelerometer.noise_density_mps2_per_sqrt_hz == 0.0 && accelerometer.bias_random_walk_mps3_per_sqrt_hz == 0.0 &&
           gyroscope.noise_density_rps_per_sqrt_hz == 0.0 && gyroscope.bias_random_walk_rps2_per_sqrt_hz == 0.0 &&
           sampling.rate_hz == 0.0 && sampling.latency_s == 0.0;
  }
};

// Every joint's encoder: the angle quantised to counts_per_rev (0: continuous)
// after its noise; the rate as the drive reports it (true rate plus noise).
struct EncoderConfig {
  int counts_per_rev = 0;
  double angle_noise_rad = 0.0;
  double rate_noise_rps = 0.0;
  SamplingConfig sampling;
  template <class V> void visit(V& v) {
    v("counts_per_rev", counts_per_rev, config::between(0, 1 << 24), "angle quantisation; 0: continuous");
    v("angle_noise_rad", angle_noise_rad, config::between(0.0, 0.1), "std dev of the angle noise");
    v("rate_noise_rps", rate_noise_rps, config::between(0.0, 5.0), "std dev of the rate noise");
    v("rate_hz", sampling.rate_hz, config::between(0.0, 1e5), "samples per second; 0: every physics step");
    v("latency_s", sampling.latency_s, config::between(0.0, 1.0), "a sample is delivered this much later");
  }
  bool ideal() const {
    return counts_per_rev == 0 && angle_noise_rad == 0.0 && rate_noise_rps == 0.0 && sampling.rate_hz == 0.0 &&
           sampling.latency_s == 0.0;
  }
};

// ideal: the simulator's contact flag and force. threshold: the ground force
// plus noise, contact on above on_threshold_N and off below off_threshold_N.
enum class ContactSensorType { kIdeal, kThreshold };
inline const config::Names<ContactSensorType> kContactSensorNames{
    {{ContactSensorType::kIdeal, "ideal"}, {ContactSensorType::kThreshold, "threshold"}}};

struct ContactSensorConfig {
  ContactSensorType type = ContactSensorType::kIdeal;
  double on_threshold_N = 30.0;
  double off_threshold_N = 15.0;
  double force_noise_N = 0.0;  // per world axis, threshold only
  SamplingConfig sampling;
  template <class V> void visit(V& v) {
    v("type", type, kContactSensorNames, "ideal: the simulator's contact flag; threshold: the ground force with hysteresis");
    v("on_threshold_N", on_threshold_N, config::between(0.0, 1e4), "threshold: contact on above this force");
    v("off_threshold_N", off_threshold_N, config::between(0.0, 1e4), "threshold: contact off below this force");
    v("force_noise_N", force_noise_N, config::between(0.0, 1e3), "threshold: std dev of the force noise per world axis");
    v("rate_hz", sampling.rate_hz, config::between(0.0, 1e5), "samples per second; 0: every physics step");
    v("latency_s", sampling.latency_s, config::between(0.0, 1.0), "a sample is delivered this much later");
  }
  bool ideal() const { return type == ContactSensorType::kIdeal && sampling.rate_hz == 0.0 && sampling.latency_s == 0.0; }
};

struct SensorsConfig {
  ImuConfig imu;
  EncoderConfig encoders;
  ContactSensorConfig contact;
  template <class V> void visit(V& v) {
    v("imu", imu, "the IMU at the base origin");
    v("encoders", encoders, "every joint's encoder");
    v("contact", contact, "the foot contact sensors");
  }
  // The leg sensors report the truth (the IMU feeds only the kalman estimator).
  bool legs_ideal() const { return encoders.ideal() && contact.ideal(); }
  bool ideal() const { return imu.ideal() && legs_ideal(); }
};

// truth: the simulator's base state; noisy_truth (the default, as before):
// that plus the `estimation` section's Gaussian noise (none unless set);
// kalman: the IMU's attitude filter and the linear Kalman filter of
// docs/design/estimation.md. The joints and contacts come from the sensors in all three.
enum class EstimatorType { kTruth, kNoisyTruth, kKalman };
inline const config::Names<EstimatorType> kEstimatorNames{
    {{EstimatorType::kTruth, "truth"}, {EstimatorType::kNoisyTruth, "noisy_truth"}, {EstimatorType::kKalman, "kalman"}}};

// The kalman estimator's parameters: noise densities of the process
// (per sqrt(s): the variance added per step is density^2 * dt) and standard
// deviations of the measurements. Defaults: Cheetah-Software's
// PositionVelocityEstimator figures, converted (docs/design/estimation.md).
struct EstimatorConfig {
  EstimatorType type = EstimatorType::kNoisyTruth;
  double attitude_gain_per_s = 0.5;          // accelerometer correction of the gyro-integrated attitude
  double attitude_accel_gate = 0.1;          // correct only while | |f| - g | < gate * g
  double process_noise_position_m_per_sqrt_s = 0.03;
  double process_noise_velocity_mps_per_sqrt_s = 0.1;
  double process_noise_foot_m_per_sqrt_s = 0.045;        // a stance foot (that may slip)
  double process_noise_swing_foot_m_per_sqrt_s = 10.0;   // a swing foot: it follows the leg's kinematics
  double kinematics_position_noise_m = 0.005;
  double kinematics_velocity_noise_mps = 0.1;
  bool flat_ground = true;                   // a stance foot's height is the start's ground height
  double foot_height_noise_m = 0.01;
  template <class V> void visit(V& v) {
    v("type", type, kEstimatorNames, "truth, noisy_truth (truth plus the estimation section's noise) or kalman (docs/design/estimation.md)");
    v("attitude_gain_per_s", attitude_gain_per_s, config::between(0.0, 100.0), "kalman: accelerometer correction of the gyro-integrated attitude");
    v("attitude_accel_gate", attitude_accel_gate, config::between(0.0, 10.0), "kalman: correct only while | |f| - g | < gate g");
    v("process_noise_position_m_per_sqrt_s", process_noise_position_m_per_sqrt_s, config::between(1e-9, 100.0), "kalman: process noise density of the base position");
    v("process_noise_velocity_mps_per_sqrt_s", process_noise_velocity_mps_per_sqrt_s, config::between(1e-9, 100.0), "kalman: process noise density of the base velocity");
    v("process_noise_foot_m_per_sqrt_s", process_noise_foot_m_per_sqrt_s, config::between(1e-9, 100.0), "kalman: process noise density of a stance foot (it may slip)");
    v("process_noise_swing_foot_m_per_sqrt_s", process_noise_swing_foot_m_per_sqrt_s, config::between(1e-9, 1e4), "kalman: process noise density of a swing foot");
    v("kinematics_position_noise_m", kinematics_position_noise_m, config::between(1e-9, 10.0), "kalman: std dev of a foot position from the leg kinematics");
    v("kinematics_velocity_noise_mps", kinematics_velocity_noise_mps, config::between(1e-9, 100.0), "kalman: std dev of a foot velocity from the leg kinematics");
    v("flat_ground", flat_ground, "kalman: a stance foot's height is the start's ground height");
    v("foot_height_noise_m", foot_height_noise_m, config::between(1e-9, 10.0), "kalman: std dev of that foot height measurement");
  }
};

}  // namespace quadsim::app
