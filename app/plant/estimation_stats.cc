#include "app/plant/estimation_stats.h"

#include <cmath>

#include "core/rotation.h"

namespace quadsim::app {

std::vector<std::string> sensing_channels() {
  std::vector<std::string> c;
  // The IMU: specific force and angular rate, body axes.
  for (const char* k : {"imu_ax_mps2", "imu_ay_mps2", "imu_az_mps2", "imu_wx_rps", "imu_wy_rps", "imu_wz_rps"}) c.emplace_back(k);
  for (Leg leg : kAllLegs) {
    const std::string l(name(leg));
    for (const char* j : {"abduction", "hip", "knee"}) {
      c.push_back(l + "_" + j + "_q_sensed_rad");
      c.push_back(l + "_" + j + "_qd_sensed_rps");
      c.push_back(l + "_" + j + "_encoder_valid_bool");
    }
    c.push_back(l + "_contact_sensed_bool");
    c.push_back(l + "_f_sensed_N");  // the sensed ground force's magnitude
  }
  for (const char* k : {"est_base_x_m", "est_base_y_m", "est_base_yaw_rad"}) c.emplace_back(k);
  return c;
}

void append_sensing(const SensorReadings& r, const RobotState& seen, std::vector<double>& row) {
  for (int i = 0; i < 3; ++i) row.push_back(r.imu.accel_B[i]);
  for (int i = 0; i < 3; ++i) row.push_back(r.imu.gyro_B[i]);
  for (const LegReading& l : r.legs) {
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      row.push_back(l.q[k]);
      row.push_back(l.qd[k]);
      row.push_back(l.valid[k]);
    }
    row.push_back(l.contact);
    row.push_back(l.force_W.norm());
  }
  row.push_back(seen.base.p_W.x());
  row.push_back(seen.base.p_W.y());
  row.push_back(yaw_from_rotation(seen.base.R_WB.toRotationMatrix()));
}

void EstimationStats::add(const RobotState& truth, const RobotState& seen) {
  const Vec3& p = truth.base.p_W;
  if (last_p_W_) path_m_ += std::hypot(p.x() - last_p_W_->x(), p.y() - last_p_W_->y());
  last_p_W_ = p;
  const double yaw_true = yaw_from_rotation(truth.base.R_WB.toRotationMatrix());
  const double yaw_seen = yaw_from_rotation(seen.base.R_WB.toRotationMatrix());
  yaw_drift_rad_ = wrap_angle(yaw_seen - yaw_true);
  position_drift_m_ = std::hypot(seen.base.p_W.x() - p.x(), seen.base.p_W.y() - p.y());
  if (truth.time_s < from_s_) return;
  ++samples_;
  velocity_sq_sum_ += (seen.base.v_W - truth.base.v_W).squaredNorm();
  height_sq_sum_ += std::pow(seen.base.p_W.z() - p.z(), 2);
}

void EstimationStats::to_summary(Summary& s) const {
  const double n = samples_ > 0 ? static_cast<double>(samples_) : 1.0;
  s["estimator_velocity_rms_error_mps"] = std::sqrt(velocity_sq_sum_ / n);
  s["estimator_height_rms_error_m"] = std::sqrt(height_sq_sum_ / n);
  s["estimator_yaw_drift_rad"] = yaw_drift_rad_;
  s["estimator_position_drift_m"] = position_drift_m_;
  // Per metre walked; a run that does not walk has no such figure (0).
  constexpr double kMinPath_m = 1e-3;
  s["estimator_position_drift_per_m"] = path_m_ > kMinPath_m ? position_drift_m_ / path_m_ : 0.0;
  s["estimator_statistics_from_s"] = from_s_;
}

}  // namespace quadsim::app
