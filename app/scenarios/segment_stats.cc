// Per-segment tracking figures (app/scenarios/segment_stats.h).
#include "app/scenarios/segment_stats.h"

#include <algorithm>
#include <cmath>

namespace quadsim::app {
namespace {

// As the schedule (scenario_locomotion.cc): an entry counts from its t_s on, with this slack for rounding in t.
constexpr double kScheduleEpsilon_s = 1e-12;

}  // namespace

std::vector<SegmentCommand> command_segments(const std::vector<CommandSegment>& commands,
                                             const std::vector<std::pair<double, std::string>>& gaits,
                                             double duration_s, double default_body_height_m) {
  std::vector<SegmentCommand> out;
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const CommandSegment& c = commands[i];
    SegmentCommand s;
    s.t_from_s = c.t_s;
    s.t_to_s = i + 1 < commands.size() ? commands[i + 1].t_s : duration_s;
    s.t_to_s = std::max(s.t_from_s, std::min(s.t_to_s, duration_s));
    s.vx_mps = c.vx_mps;
    s.vy_mps = c.vy_mps;
    s.wz_rps = c.wz_rps;
    // The same rule as the schedule the controller follows: 0 means the default height.
    s.body_height_m = c.body_height_m > 0.0 ? c.body_height_m : default_body_height_m;
    s.body_pitch_rad = c.body_pitch_rad;
    // The gait in force at the start, then every change before the end.
    for (std::size_t g = 0; g < gaits.size(); ++g) {
      const bool in_force_at_start = gaits[g].first <= s.t_from_s + kScheduleEpsilon_s &&
                                     (g + 1 == gaits.size() || gaits[g + 1].first > s.t_from_s + kScheduleEpsilon_s);
      const bool starts_inside = gaits[g].first > s.t_from_s + kScheduleEpsilon_s && gaits[g].first < s.t_to_s - kScheduleEpsilon_s;
      if (in_force_at_start || starts_inside) s.gait += (s.gait.empty() ? "" : " -> ") + gaits[g].second;
    }
    out.push_back(s);
  }
  return out;
}

SegmentStatistics::SegmentStatistics(std::vector<SegmentCommand> segments, double settle_s)
    : segments_(std::move(segments)), stats_(segments_.size()), settle_s_(settle_s) {}

void SegmentStatistics::add(const TrackingSample& x) {
  // Samples come in time order: the cursor only moves forward.
  while (cursor_ + 1 < segments_.size() && x.t_s + kScheduleEpsilon_s >= segments_[cursor_ + 1].t_from_s) ++cursor_;
  if (segments_.empty()) return;
  const SegmentCommand& s = segments_[cursor_];
  if (x.t_s + kScheduleEpsilon_s < s.t_from_s + settle_s_ || x.t_s + kScheduleEpsilon_s >= s.t_to_s) return;
  Accumulated& a = stats_[cursor_];
  a.vx.add(x.vx_mps);
  a.vy.add(x.vy_mps);
  a.wz.add(x.wz_rps);
  a.height.add(x.height_m);
  const double ex = x.vx_mps - s.vx_mps, ey = x.vy_mps - s.vy_mps;
  a.sq_velocity_error += ex * ex + ey * ey;
}

Summary SegmentStatistics::summary() const {
  Summary list = Summary::array();
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const SegmentCommand& s = segments_[i];
    const Accumulated& a = stats_[i];
    auto error = [](const Stats& st, double command) { return st.n > 0 ? Summary(st.mean - command) : Summary(nullptr); };
    Summary e;
    e["t_from_s"] = s.t_from_s;
    e["t_to_s"] = s.t_to_s;
    e["command"] = {{"vx_mps", s.vx_mps},
                    {"vy_mps", s.vy_mps},
                    {"wz_rps", s.wz_rps},
                    {"body_height_m", s.body_height_m},
                    {"body_pitch_rad", s.body_pitch_rad},
                    {"gait", s.gait.empty() ? Summary(nullptr) : Summary(s.gait)}};
    e["n_samples"] = a.vx.n;
    e["vx_mean_mps"] = mean_or_null(a.vx);
    e["vx_error_mps"] = error(a.vx, s.vx_mps);
    e["vy_mean_mps"] = mean_or_null(a.vy);
    e["vy_error_mps"] = error(a.vy, s.vy_mps);
    e["yaw_rate_mean_rps"] = mean_or_null(a.wz);
    e["yaw_rate_error_rps"] = error(a.wz, s.wz_rps);
    e["height_mean_m"] = mean_or_null(a.height);
    e["height_error_m"] = error(a.height, s.body_height_m);
    e["velocity_rms_error_mps"] =
        a.vx.n > 0 ? Summary(std::sqrt(a.sq_velocity_error / static_cast<double>(a.vx.n))) : Summary(nullptr);
    list.push_back(e);
  }
  return list;
}

}  // namespace quadsim::app
