// What the sensors reported and the estimator made of it: the log's sensing
// channels beside the truth, and the estimation errors of the summary
// (estimator_* keys, docs/design/estimation.md).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/plant/sensors.h"
#include "app/plant/simulate.h"
#include "app/outputs/summary.h"
#include "core/types.h"

namespace quadsim::app {

// The log's channels of the sensors' readings and of the estimate not already
// in seen_base_* (its x, y and yaw); logged only when the plant's logs_sensing().
std::vector<std::string> sensing_channels();
void append_sensing(const SensorReadings& r, const RobotState& seen, std::vector<double>& row);

// The estimate against the truth from `from_s` on (velocity and height), and
// where it ended (yaw and horizontal position, against the distance walked).
class EstimationStats {
 public:
  explicit EstimationStats(double from_s) : from_s_(from_s) {}
  void add(const RobotState& truth, const RobotState& seen);
  void to_summary(Summary& s) const;

 private:
  double from_s_;
  long samples_ = 0;
  double velocity_sq_sum_ = 0.0, height_sq_sum_ = 0.0, path_m_ = 0.0, yaw_drift_rad_ = 0.0, position_drift_m_ = 0.0;
  std::optional<Vec3> last_p_W_;
};

template <class StepT>
class EstimationObserver final : public Observer<StepT> {
 public:
  explicit EstimationObserver(EstimationStats& stats) : stats_(stats) {}
  std::optional<Stop> on_step(const StepT& step) override {
    stats_.add(step.truth, step.seen);
    return std::nullopt;
  }

 private:
  EstimationStats& stats_;
};

}  // namespace quadsim::app
