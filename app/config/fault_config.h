// The scenario's `faults` schedule: a motor, an encoder, the IMU or a foot
// contact sensor misbehaving for a while. One struct for every kind, read like
// a push (app/config/locomotion_config.h's PushConfig): the joint faults act on the
// actuator side of the plant, the sensor faults on what the sensors report.
#pragma once

#include <string>

#include "core/schema.h"

namespace quadsim::app {

enum class FaultType {
  kLimp,            // joint: the motor gives no torque
  kLocked,          // joint: the motor holds the angle it had when the fault began
  kTorqueFactor,    // joint: the motor gives `value` times the commanded torque
  kEncoderFreeze,   // joint: the encoder keeps reporting the angle and rate it had when the fault began
  kEncoderDropout,  // joint: the encoder reports nothing new (its reading is stale, flagged invalid)
  kImuBias,         // sensor imu: a step of `value` rad/s on every gyroscope axis
  kContactStuckOn,  // sensor <leg>_contact: reports contact whatever the ground does
  kContactStuckOff, // sensor <leg>_contact: reports no contact whatever the ground does
};
inline const config::Names<FaultType> kFaultTypeNames{{{FaultType::kLimp, "limp"},
                                                       {FaultType::kLocked, "locked"},
                                                       {FaultType::kTorqueFactor, "torque_factor"},
                                                       {FaultType::kEncoderFreeze, "encoder_freeze"},
                                                       {FaultType::kEncoderDropout, "encoder_dropout"},
                                                       {FaultType::kImuBias, "imu_bias"},
                                                       {FaultType::kContactStuckOn, "contact_stuck_on"},
                                                       {FaultType::kContactStuckOff, "contact_stuck_off"}}};

// A joint fault names a URDF joint (`joint`); a sensor fault names `imu` or
// `<leg>_contact` (`sensor`). Exactly one of the two is set; the loader checks
// the name against the robot and the type against the target.
struct FaultConfig {
  double t_s = 0.0;
  double duration_s = 1e9;  // default: until the run ends
  std::string joint;
  std::string sensor;
  FaultType type = FaultType::kLimp;
  double value = 0.0;  // torque_factor: the factor; imu_bias: rad/s; unused by the others
  template <class V> void visit(V& v) {
    v("t_s", t_s, config::non_negative(), "the fault begins");
    v("duration_s", duration_s, config::positive(), "how long it lasts (default: until the run ends)");
    v("joint", joint, "limp, locked, torque_factor, encoder_freeze, encoder_dropout: the URDF joint it acts on");
    v("sensor", sensor, "imu_bias, contact_stuck_on, contact_stuck_off: imu or <leg>_contact");
    v("type", type, kFaultTypeNames, "what goes wrong");
    v("value", value, config::between(-100.0, 100.0), "torque_factor, imu_bias: the torque factor, or the gyro bias step in rad/s");
  }
};

// A fault acts on [t_s, t_s + duration_s), times compared with this slack (as pushes are).
inline constexpr double kFaultTimeEpsilon_s = 1e-12;
inline bool acting(const FaultConfig& f, double time_s) {
  return time_s >= f.t_s - kFaultTimeEpsilon_s && time_s < f.t_s + f.duration_s - kFaultTimeEpsilon_s;
}
inline bool is_joint_fault(FaultType t) {
  return t == FaultType::kLimp || t == FaultType::kLocked || t == FaultType::kTorqueFactor ||
         t == FaultType::kEncoderFreeze || t == FaultType::kEncoderDropout;
}

}  // namespace quadsim::app
