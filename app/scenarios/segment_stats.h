// Per-segment tracking figures of a locomotion run: one entry of summary.json's
// "segments" per command segment (locomotion.commands), beside the whole-window
// keys (vx_mean_mps, ...), from the same per-step samples.
//
// A segment runs from its t_s to the next segment's t_s (the last one to the
// run's duration_s). Its statistics start segment_settle_s after its start, so
// that the transient of the command change stays out of them; a segment no
// longer than that has n_samples 0 and null statistics (never 0, as in the
// whole-window keys). Velocities are in the heading frame (the command's
// frame: x forward, y left, yaw only), yaw rate about world z, height is the
// base origin above the terrain under it. Errors are mean minus command.
//
// Pure bookkeeping: no Bullet, no clock; samples must come in time order.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "app/config/locomotion_config.h"
#include "app/run/run_common.h"
#include "app/outputs/summary.h"

namespace quadsim::app {

// The settle time at the start of each segment: two trot cycles (0.3 s stance
// at duty 0.6: a 0.5 s cycle). Chosen, not measured as the transient's length;
// after it the thesis schedule's segments agree with their commands to the
// tolerances of tests/app/segment_stats_test.cc.
inline constexpr double kSegmentSettle_s = 1.0;

// One command segment as the controller receives it: every key resolved
// (a body height of 0 in the config is the default height here).
struct SegmentCommand {
  double t_from_s = 0.0;
  double t_to_s = 0.0;
  double vx_mps = 0.0;  // heading frame
  double vy_mps = 0.0;
  double wz_rps = 0.0;
  double body_height_m = 0.0;
  double body_pitch_rad = 0.0;
  std::string gait;  // the gaits scheduled during the segment, " -> " between changes
};

// The resolved segments of a schedule over [0, duration_s]. gaits: (t_s, name)
// in time order, the first at 0. Segments starting at or after duration_s are
// kept with t_to_s = t_from_s (no samples).
std::vector<SegmentCommand> command_segments(const std::vector<CommandSegment>& commands,
                                             const std::vector<std::pair<double, std::string>>& gaits,
                                             double duration_s, double default_body_height_m);

// One step's measurement.
struct TrackingSample {
  double t_s = 0.0;
  double vx_mps = 0.0;  // heading frame
  double vy_mps = 0.0;
  double wz_rps = 0.0;  // about world z
  double height_m = 0.0;  // base origin above the terrain under it
};

class SegmentStatistics {
 public:
  SegmentStatistics(std::vector<SegmentCommand> segments, double settle_s);
  // A sample counts for the segment it falls in, if at least settle_s after its start.
  void add(const TrackingSample& sample);
  // summary.json's "segments": a list of {t_from_s, t_to_s, command: {vx_mps,
  // vy_mps, wz_rps, body_height_m, body_pitch_rad, gait}, n_samples,
  // vx_mean_mps, vx_error_mps, vy_mean_mps, vy_error_mps, yaw_rate_mean_rps,
  // yaw_rate_error_rps, height_mean_m, height_error_m,
  // velocity_rms_error_mps (planar: sqrt of the mean of the squared vx and vy errors)}.
  Summary summary() const;
  double settle_s() const { return settle_s_; }

 private:
  struct Accumulated {
    Stats vx, vy, wz, height;
    double sq_velocity_error = 0.0;
  };
  std::vector<SegmentCommand> segments_;
  std::vector<Accumulated> stats_;
  double settle_s_;
  std::size_t cursor_ = 0;  // the segment of the last sample
};

}  // namespace quadsim::app
