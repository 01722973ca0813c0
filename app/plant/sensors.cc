#include "app/plant/sensors.h"

#include <cmath>

#include "core/input_error.h"

namespace quadsim::app {
namespace {

// Stream numbers of the noise sources, mixed with the run seed (std::seed_seq).
enum Stream : unsigned { kAccelWhite = 1, kAccelWalk, kGyroWhite, kGyroWalk, kEncoderAngle, kEncoderRate, kContactForce };

std::mt19937_64 stream(unsigned seed, Stream s) {
  std::seed_seq seq{seed, static_cast<unsigned>(s)};
  return std::mt19937_64(seq);
}

void add_noise(Vec3& v, double sd, std::mt19937_64& rng) {
  if (!(sd > 0.0)) return;
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 3; ++i) v[i] += sd * n(rng);
}

std::string fault_key(std::size_t i, const char* field) { return "faults[" + std::to_string(i) + "]." + field; }

}  // namespace

SensorSuite::SensorSuite(const SensorsConfig& config, const PerLeg<std::array<std::string, kJointsPerLeg>>& joint_names,
                         const std::vector<FaultConfig>& faults, unsigned seed, double dt_s, const std::string& file)
    : config_(config),
      dt_s_(dt_s),
      accel_white_(stream(seed, kAccelWhite)),
      accel_walk_(stream(seed, kAccelWalk)),
      gyro_white_(stream(seed, kGyroWhite)),
      gyro_walk_(stream(seed, kGyroWalk)),
      encoder_angle_(stream(seed, kEncoderAngle)),
      encoder_rate_(stream(seed, kEncoderRate)),
      contact_force_(stream(seed, kContactForce)),
      imu_(config.imu.sampling),
      legs_(config.encoders.sampling) {
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const FaultConfig& f = faults[i];
    const std::string type(kFaultTypeNames(f.type));
    SensorFault sf{f};
    if (f.type == FaultType::kEncoderFreeze || f.type == FaultType::kEncoderDropout) {
      std::string all;
      bool found = false;
      for (Leg leg : kAllLegs)
        for (std::size_t k = 0; k < joint_names[index(leg)].size(); ++k) {
          all += (all.empty() ? "" : ", ") + joint_names[index(leg)][k];
          if (joint_names[index(leg)][k] == f.joint) {
            sf.leg = leg;
            sf.joint = k;
            found = true;
          }
        }
      if (!found)
        throw input_error(file, fault_key(i, "joint"),
                          "value '" + f.joint + "' for a " + type + " fault; expected one of the robot's leg joints: " + all);
    } else if (f.type == FaultType::kImuBias) {
      if (f.sensor != "imu")
        throw input_error(file, fault_key(i, "sensor"), "value '" + f.sensor + "' for an imu_bias fault; expected imu");
    } else if (f.type == FaultType::kContactStuckOn || f.type == FaultType::kContactStuckOff) {
      bool found = false;
      for (Leg leg : kAllLegs)
        if (f.sensor == std::string(name(leg)) + "_contact") {
          sf.leg = leg;
          found = true;
        }
      if (!found)
        throw input_error(file, fault_key(i, "sensor"),
                          "value '" + f.sensor + "' for a " + type + " fault; expected FR_contact, FL_contact, RR_contact or RL_contact");
    } else {
      continue;  // a joint (actuator) fault: the plant's step() acts on it
    }
    faults_.push_back(sf);
  }
}

bool SensorSuite::has_encoder_faults() const {
  for (const SensorFault& f : faults_)
    if (f.fault.type == FaultType::kEncoderFreeze || f.fault.type == FaultType::kEncoderDropout) return true;
  return false;
}

void SensorSuite::restart() {
  imu_.restart();
  legs_.restart();
  have_last_ = false;
  steps_since_sample_ = 0.0;
  sum_accel_B_ = sum_gyro_B_ = accel_bias_B_ = gyro_bias_B_ = Vec3::Zero();
  in_contact_ = {};
  for (SensorFault& f : faults_) f.holding = false;
}

ImuReading SensorSuite::sample_imu(double dt_sample_s) {
  ImuReading r;
  r.accel_B = sum_accel_B_ / steps_since_sample_;
  r.gyro_B = sum_gyro_B_ / steps_since_sample_;
  const double rate_hz = 1.0 / dt_sample_s;
  const AccelerometerConfig& a = config_.imu.accelerometer;
  const GyroscopeConfig& g = config_.imu.gyroscope;
  add_noise(accel_bias_B_, a.bias_random_walk_mps3_per_sqrt_hz * std::sqrt(dt_sample_s), accel_walk_);
  add_noise(gyro_bias_B_, g.bias_random_walk_rps2_per_sqrt_hz * std::sqrt(dt_sample_s), gyro_walk_);
  if (a.bias_random_walk_mps3_per_sqrt_hz > 0.0) r.accel_B += accel_bias_B_;
  if (g.bias_random_walk_rps2_per_sqrt_hz > 0.0) r.gyro_B += gyro_bias_B_;
  add_noise(r.accel_B, a.noise_density_mps2_per_sqrt_hz * std::sqrt(rate_hz), accel_white_);
  add_noise(r.gyro_B, g.noise_density_rps_per_sqrt_hz * std::sqrt(rate_hz), gyro_white_);
  return r;
}

PerLeg<LegReading> SensorSuite::sample_legs(const RobotState& truth) {
  const EncoderConfig& e = config_.encoders;
  const ContactSensorConfig& c = config_.contact;
  const double count_rad = e.counts_per_rev > 0 ? 2.0 * M_PI / e.counts_per_rev : 0.0;
  PerLeg<LegReading> legs;
  for (Leg leg : kAllLegs) {
    const LegState& ls = truth.legs[index(leg)];
    LegReading& r = legs[index(leg)];
    r.q = ls.q;
    r.qd = ls.qd;
    add_noise(r.q, e.angle_noise_rad, encoder_angle_);
    add_noise(r.qd, e.rate_noise_rps, encoder_rate_);
    // The count nearest the angle (an encoder whose zero is calibrated to the middle of a count).
    if (count_rad > 0.0)
      for (int k = 0; k < 3; ++k) r.q[k] = count_rad * std::round(r.q[k] / count_rad);
    r.force_W = ls.f_contact_W;
    if (c.type == ContactSensorType::kIdeal) {
      r.contact = ls.contact;
    } else {
      add_noise(r.force_W, c.force_noise_N, contact_force_);
      const double f_N = r.force_W.norm();
      bool& on = in_contact_[index(leg)];
      if (!on && f_N > c.on_threshold_N) on = true;
      else if (on && f_N < c.off_threshold_N) on = false;
      r.contact = on;
    }
  }
  return legs;
}

const SensorReadings& SensorSuite::read(const RobotState& truth) {
  const double t = truth.time_s;
  const Mat3 R_WB = truth.base.R_WB.toRotationMatrix();
  // The true acceleration of the base origin over the step just taken (the
  // simulator's velocity change: semi-implicit Euler); at rest before the first step.
  Vec3 a_W = Vec3::Zero();
  if (have_last_ && t > last_t_s_) a_W = (truth.base.v_W - last_v_W_) / (t - last_t_s_);
  have_last_ = true;
  last_t_s_ = t;
  last_v_W_ = truth.base.v_W;
  sum_accel_B_ += R_WB.transpose() * (a_W + Vec3(0.0, 0.0, kGravity));
  sum_gyro_B_ += R_WB.transpose() * truth.base.omega_W;
  steps_since_sample_ += 1.0;
  if (imu_.due(t)) {
    const double rate_hz = config_.imu.sampling.rate_hz;
    imu_.take(t, sample_imu(rate_hz > 0.0 && 1.0 / rate_hz > dt_s_ ? 1.0 / rate_hz : dt_s_));
    sum_accel_B_ = sum_gyro_B_ = Vec3::Zero();
    steps_since_sample_ = 0.0;
  }
  out_.time_s = t;
  out_.imu = imu_.out(t);
  if (legs_.due(t)) legs_.take(t, sample_legs(truth));
  out_.legs = legs_.out(t);
  apply_faults(t);
  last_legs_out_ = out_.legs;
  return out_;
}

void SensorSuite::apply_faults(double t) {
  for (SensorFault& f : faults_) {
    const bool on = acting(f.fault, t);
    LegReading& r = out_.legs[index(f.leg)];
    switch (f.fault.type) {
      case FaultType::kEncoderFreeze:
        if (!on) {
          f.holding = false;
          break;
        }
        if (!f.holding) {
          f.held_q = r.q[f.joint];
          f.held_qd = r.qd[f.joint];
          f.holding = true;
        }
        r.q[f.joint] = f.held_q;
        r.qd[f.joint] = f.held_qd;
        break;
      case FaultType::kEncoderDropout:
        if (!on) break;
        r.q[f.joint] = last_legs_out_[index(f.leg)].q[f.joint];
        r.qd[f.joint] = last_legs_out_[index(f.leg)].qd[f.joint];
        r.valid[f.joint] = false;
        break;
      case FaultType::kImuBias:
        if (on) out_.imu.gyro_B += Vec3::Constant(f.fault.value);
        break;
      case FaultType::kContactStuckOn:
        if (on) r.contact = true;
        break;
      case FaultType::kContactStuckOff:
        if (on) r.contact = false;
        break;
      default:
        break;
    }
  }
}

}  // namespace quadsim::app
