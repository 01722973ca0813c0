// The robot's sensors (the `sensors` section, app/config/sensing_config.h): an IMU on
// the base, an encoder on every joint, a contact sensor on every foot, each
// sampled at its rate, delayed by its latency, with seeded noise and the
// scenario's sensor faults (app/config/fault_config.h). They read the simulator's
// truth and nothing of Bullet, so they are tested without physics.
#pragma once

#include <algorithm>
#include <array>
#include <deque>
#include <random>
#include <string>
#include <vector>

#include "app/config/fault_config.h"
#include "app/config/sensing_config.h"
#include "core/types.h"

namespace quadsim::app {

struct ImuReading {
  Vec3 accel_B = Vec3(0.0, 0.0, kGravity);  // specific force (acceleration minus gravity), body frame, m/s^2
  Vec3 gyro_B = Vec3::Zero();                // angular rate, body frame, rad/s
};

struct LegReading {
  Vec3 q = Vec3::Zero();    // encoder angles, rad
  Vec3 qd = Vec3::Zero();   // encoder rates, rad/s
  std::array<bool, kJointsPerLeg> valid{true, true, true};  // false while an encoder drops out
  bool contact = false;
  Vec3 force_W = Vec3::Zero();  // the foot's ground force as sensed, N
  bool all_valid() const { return valid[0] && valid[1] && valid[2]; }
};

// What the sensors report at one physics step.
struct SensorReadings {
  double time_s = 0.0;
  ImuReading imu;
  PerLeg<LegReading> legs;
};

// A sensor's clock: which steps take a sample, and when each sample is out.
template <class T>
class SampledSensor {
 public:
  explicit SampledSensor(const SamplingConfig& s) : period_s_(s.rate_hz > 0.0 ? 1.0 / s.rate_hz : 0.0), latency_s_(s.latency_s) {}
  // Whether a sample is due at time t (every step for rate 0).
  bool due(double t_s) const { return t_s >= next_s_ - kEpsilon_s; }
  // Records a sample taken at t and schedules the next.
  void take(double t_s, const T& sample) {
    queue_.push_back({t_s, sample});
    if (period_s_ <= 0.0) return;  // every step
    // On the grid of the first sample; a period shorter than the step samples every step.
    next_s_ = queue_.size() == 1 && !started_ ? t_s + period_s_ : next_s_ + period_s_;
    started_ = true;
    while (next_s_ <= t_s + kEpsilon_s) next_s_ += period_s_;
  }
  void restart() {
    queue_.clear();
    next_s_ = -1e300;
    started_ = false;
  }
  // The newest sample out by time t (before any is out: the first, as the
  // filter starts from the known initial state).
  const T& out(double t_s) {
    while (queue_.size() > 1 && queue_[1].t_s + latency_s_ <= t_s + kEpsilon_s) queue_.pop_front();
    return queue_.front().value;
  }

 private:
  static constexpr double kEpsilon_s = 1e-9;  // well below any physics step
  struct Entry {
    double t_s;
    T value;
  };
  double period_s_, latency_s_;
  double next_s_ = -1e300;
  bool started_ = false;
  std::deque<Entry> queue_;
};

class SensorSuite {
 public:
  // joint_names: each leg's URDF joint names (abduction, hip, knee), to find
  // the encoder faults' joints. Takes every fault of the schedule and keeps the
  // sensor ones; throws InputError naming `file` and faults[i] for a sensor
  // fault whose target is no joint or sensor of the robot, or of the wrong kind.
  SensorSuite(const SensorsConfig& config, const PerLeg<std::array<std::string, kJointsPerLeg>>& joint_names,
              const std::vector<FaultConfig>& faults, unsigned seed, double dt_s, const std::string& file = "");

  // The readings at truth.time_s; call once per physics step, in order.
  const SensorReadings& read(const RobotState& truth);
  const SensorReadings& last() const { return out_; }
  // Reports exactly the truth (ideal sensors, no sensor fault scheduled).
  bool legs_report_truth() const { return config_.legs_ideal() && faults_.empty(); }
  bool has_encoder_faults() const;
  const SensorsConfig& config() const { return config_; }
  // Starts the clocks, the IMU's memory of the last velocity and the biases again
  // (the noise streams go on: a restart is not a new seed).
  void restart();

 private:
  struct SensorFault {
    FaultConfig fault;
    Leg leg = Leg::FR;
    std::size_t joint = 0;        // encoder faults
    bool holding = false;         // encoder_freeze: the held reading is taken
    double held_q = 0.0, held_qd = 0.0;
  };
  ImuReading sample_imu(double dt_sample_s);
  PerLeg<LegReading> sample_legs(const RobotState& truth);
  void apply_faults(double t_s);

  SensorsConfig config_;
  double dt_s_;
  std::vector<SensorFault> faults_;
  // One stream per noise source: a change to one sensor's noise leaves the others' draws.
  std::mt19937_64 accel_white_, accel_walk_, gyro_white_, gyro_walk_, encoder_angle_, encoder_rate_, contact_force_;
  SampledSensor<ImuReading> imu_;
  SampledSensor<PerLeg<LegReading>> legs_;
  // The IMU's memory: the last true velocity and the sums since its last sample.
  bool have_last_ = false;
  double last_t_s_ = 0.0, steps_since_sample_ = 0.0;
  Vec3 last_v_W_ = Vec3::Zero(), sum_accel_B_ = Vec3::Zero(), sum_gyro_B_ = Vec3::Zero();
  Vec3 accel_bias_B_ = Vec3::Zero(), gyro_bias_B_ = Vec3::Zero();
  PerLeg<bool> in_contact_{};  // the threshold sensors' hysteresis state
  SensorReadings out_;
  PerLeg<LegReading> last_legs_out_{};  // what a dropped-out encoder goes on reporting
};

}  // namespace quadsim::app
