// Per-segment figures (app/scenarios/segment_stats.h): the statistics of a synthetic
// sample stream whose means are known exactly, the segments of a schedule with
// keys left out, the thesis schedule's turn, forward and sideways segments in a
// whole run, a gait change that waits for its phase, and validate's lines.
#include <sys/wait.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <regex>

#include "app/config/config_io.h"
#include "app/run/run.h"
#include "app/config/run_config.h"
#include "app/scenarios/segment_stats.h"
#include "app/simulation/simulation_impl.h"
#include "quadsim_process.h"
#include "test_paths.h"

using namespace quadsim;

namespace {

// Sums of a few thousand dyadic samples are exact in double; this allows for the division in the mean.
constexpr double kExact = 1e-12;
// A binary-exact time step, so that every segment boundary falls on a sample.
constexpr double kDt_s = 1.0 / 1024.0;

app::CommandSegment segment(double t_s, double vx, double vy, double wz, double height_m = 0.0, double pitch_rad = 0.0) {
  app::CommandSegment c;
  c.t_s = t_s;
  c.vx_mps = vx;
  c.vy_mps = vy;
  c.wz_rps = wz;
  c.body_height_m = height_m;
  c.body_pitch_rad = pitch_rad;
  return c;
}

}  // namespace

TEST_CASE("segment statistics of a synthetic stream: exact means, errors, counts, and null for a short segment",
          "[segments]") {
  const std::vector<app::CommandSegment> commands = {segment(0.0, 0.5, 0.0, 0.0), segment(2.0, 0.0, 0.25, 0.5, 0.4),
                                                     segment(5.0, 1.0, 0.0, 0.0)};
  const auto segs = app::command_segments(commands, {{0.0, "stand"}, {1.0, "trot"}}, 5.5, 0.42);
  REQUIRE(segs.size() == 3);
  constexpr double kSettle_s = 1.0;
  app::SegmentStatistics stats(segs, kSettle_s);
  for (long k = 0; k * kDt_s < 5.5; ++k) {
    const double t = static_cast<double>(k) * kDt_s;
    const bool odd = k % 2 == 1;
    app::TrackingSample x{t, 0.0, 0.0, 0.0, 0.0};
    if (t < 2.0) {
      // Settling (excluded): far off. Settled: 0.25 / 0.75 in turn, mean 0.5, every error 0.25.
      x.vx_mps = t < 1.0 ? 10.0 : (odd ? 0.75 : 0.25);
      x.vy_mps = t < 1.0 ? -10.0 : 0.0;
      x.height_m = 0.4375;
    } else {
      x.vx_mps = t < 3.0 ? 10.0 : 0.0;
      x.vy_mps = odd ? 0.5 : 0.125;  // mean 0.3125: error 0.0625 on a command of 0.25
      x.wz_rps = odd ? 0.75 : 0.5;   // mean 0.625
      x.height_m = odd ? 0.375 : 0.4375;
    }
    stats.add(x);
  }
  const app::Summary s = stats.summary();
  INFO(s.dump(1));
  REQUIRE(s.size() == 3);
  // Segment 0: samples in [1, 2) s, 1024 of them.
  CHECK(s[0]["n_samples"] == 1024);
  CHECK(s[0]["t_from_s"] == 0.0);
  CHECK(s[0]["t_to_s"] == 2.0);
  CHECK(std::abs(s[0]["vx_mean_mps"].get<double>() - 0.5) < kExact);
  CHECK(std::abs(s[0]["vx_error_mps"].get<double>()) < kExact);
  CHECK(std::abs(s[0]["vy_mean_mps"].get<double>()) < kExact);
  CHECK(std::abs(s[0]["height_mean_m"].get<double>() - 0.4375) < kExact);
  CHECK(std::abs(s[0]["height_error_m"].get<double>() - (0.4375 - 0.42)) < kExact);
  CHECK(std::abs(s[0]["velocity_rms_error_mps"].get<double>() - 0.25) < kExact);
  CHECK(s[0]["command"]["gait"] == "stand -> trot");
  CHECK(s[0]["command"]["body_height_m"] == 0.42);  // left out: the default height
  // Segment 1: samples in [3, 5) s.
  CHECK(s[1]["n_samples"] == 2048);
  CHECK(std::abs(s[1]["vx_mean_mps"].get<double>()) < kExact);
  CHECK(std::abs(s[1]["vy_mean_mps"].get<double>() - 0.3125) < kExact);
  CHECK(std::abs(s[1]["vy_error_mps"].get<double>() - 0.0625) < kExact);
  CHECK(std::abs(s[1]["yaw_rate_mean_rps"].get<double>() - 0.625) < kExact);
  CHECK(std::abs(s[1]["yaw_rate_error_rps"].get<double>() - 0.125) < kExact);
  CHECK(std::abs(s[1]["height_mean_m"].get<double>() - 0.40625) < kExact);
  CHECK(std::abs(s[1]["height_error_m"].get<double>() - 0.00625) < kExact);
  // vy errors 0.25 and -0.125 in turn: RMS sqrt((0.0625 + 0.015625) / 2).
  CHECK(std::abs(s[1]["velocity_rms_error_mps"].get<double>() - std::sqrt(0.078125 / 2.0)) < kExact);
  CHECK(s[1]["command"]["body_height_m"] == 0.4);
  CHECK(s[1]["command"]["gait"] == "trot");
  // Segment 2: 0.5 s, shorter than the settle time: no samples, null statistics.
  CHECK(s[2]["n_samples"] == 0);
  CHECK(s[2]["t_to_s"] == 5.5);
  for (const char* k : {"vx_mean_mps", "vx_error_mps", "vy_mean_mps", "yaw_rate_mean_rps", "height_mean_m",
                        "velocity_rms_error_mps"})
    CHECK(s[2][k].is_null());
}

TEST_CASE("the thesis schedule: each segment's means are near its command", "[segments]") {
  app::RunOptions o;
  o.config_path = test::source_dir() / "configs/thesis_schedule.yaml";
  o.out_dir = test::scratch_dir("segments_thesis");
  o.progress = false;
  const app::RunConfig config = app::load_run_config(o.config_path, {"locomotion.plots=false"});
  const app::RunResult r = app::run_scenario(config, o);
  REQUIRE_FALSE(r.fell);
  const app::Summary& s = r.summary;
  INFO(s["segments"].dump(1));
  // Neighbouring segments' commands differ by 0.2 m/s or 0.8 rad/s at least: a window taken from the wrong
  // segment, or the wrong command attached, misses by that much. Measured (2026-12-15): at most 0.023 m/s
  // (lateral drift while turning in place) and 0.003 rad/s.
  constexpr double kVelocityTol_mps = 0.05;
  constexpr double kYawRateTol_rps = 0.05;
  // Measured 2.4 mm above the command; the issue's 3 mm target is the controller's, this checks the bookkeeping.
  constexpr double kHeightTol_m = 0.01;
  // Time accumulates rounding over a run: a segment's first or last step may fall either side of its boundary.
  constexpr long kSampleSlack = 1;
  CHECK(s["segment_settle_s"] == app::kSegmentSettle_s);
  REQUIRE(s["segments"].size() == config.locomotion.commands.size());
  struct Expected {
    double vx, vy, wz;
  };
  const Expected expected[] = {{0, 0, 0}, {0, 0, 0.8}, {0.6, 0, 0}, {0, 0, -0.8}, {0, -0.2, 0}, {0, 0, 0}};
  for (std::size_t i = 0; i < s["segments"].size(); ++i) {
    const app::Summary& g = s["segments"][i];
    INFO("segment " << i << ": " << g.dump());
    CHECK(g["command"]["vx_mps"] == expected[i].vx);
    CHECK(g["command"]["vy_mps"] == expected[i].vy);
    CHECK(g["command"]["wz_rps"] == expected[i].wz);
    CHECK(g["command"]["gait"] == (i == 0 ? "stand" : "trot"));
    const double span_s = g["t_to_s"].get<double>() - g["t_from_s"].get<double>() - app::kSegmentSettle_s;
    CHECK(std::abs(g["n_samples"].get<long>() - std::lround(span_s / config.physics.dt_s)) <= kSampleSlack);
    CHECK(std::abs(g["vx_mean_mps"].get<double>() - expected[i].vx) < kVelocityTol_mps);
    CHECK(std::abs(g["vy_mean_mps"].get<double>() - expected[i].vy) < kVelocityTol_mps);
    CHECK(std::abs(g["yaw_rate_mean_rps"].get<double>() - expected[i].wz) < kYawRateTol_rps);
    CHECK(std::abs(g["height_mean_m"].get<double>() - g["command"]["body_height_m"].get<double>()) < kHeightTol_m);
    CHECK(g["vx_error_mps"].get<double>() == g["vx_mean_mps"].get<double>() - expected[i].vx);
    CHECK(g["yaw_rate_error_rps"].get<double>() == g["yaw_rate_mean_rps"].get<double>() - expected[i].wz);
  }
  // The whole-window keys stay beside the segments.
  for (const char* k : {"vx_mean_mps", "vx_cmd_mps", "vx_rms_error_mps", "yaw_rate_mean_rps", "base_height_mean_m"})
    CHECK(s.contains(k));
}

TEST_CASE("a gait change asked for mid-stride takes effect at the next all-stance instant, as gait_changes says",
          "[segments]") {
  app::RunOptions o;
  o.config_path = test::source_dir() / "configs/trot.yaml";
  o.out_dir = test::scratch_dir("segments_gait_change");
  o.progress = false;
  constexpr double kRequest_s = 2.05;  // inside a trot swing: no all-stance instant there
  const app::RunConfig config = app::load_run_config(
      o.config_path, {"duration_s=3", "locomotion.plots=false",
                      "locomotion.gaits=[{t_s: 0, gait: gaits/stand.yaml}, {t_s: 1, gait: gaits/trot.yaml}, "
                      "{t_s: 2.05, gait: gaits/pace.yaml}]"});
  const app::RunResult r = app::run_scenario(config, o);
  const app::Summary& changes = r.summary["gait_changes"];
  INFO(changes.dump());
  REQUIRE(changes.size() == 3);
  CHECK(changes[2]["gait"] == "pace");
  CHECK(std::abs(changes[2]["requested_at_s"].get<double>() - kRequest_s) < config.physics.dt_s);
  // The trot (0.3 s stance, duty 0.6: a 0.5 s cycle) has all four feet down twice a cycle.
  constexpr double kHalfTrotCycle_s = 0.25;
  const double delay_s = changes[2]["in_effect_from_s"].get<double>() - changes[2]["requested_at_s"].get<double>();
  CHECK(delay_s > config.physics.dt_s);
  CHECK(delay_s <= kHalfTrotCycle_s);
}

TEST_CASE("validate prints each command segment's full command, one line each", "[segments]") {
  const auto scratch = test::scratch_dir("segments_validate");
  test::QuadsimProcess p({"validate", (test::source_dir() / "configs/thesis_schedule.yaml").string()}, scratch);
  REQUIRE(p.started());
  const int status = p.wait();
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  const std::string out = p.out();
  INFO(out);
  const std::regex line(R"(  segment (\d): t [0-9.]+-[0-9.]+ s, vx_mps \S+, vy_mps \S+, wz_rps \S+, body_height_m 0\.42, body_pitch_rad 0, gait (stand|trot)\n)");
  CHECK(std::distance(std::sregex_iterator(out.begin(), out.end(), line), std::sregex_iterator()) == 6);
  CHECK(out.find("  segment 2: t 10-15 s, vx_mps 0.6, vy_mps 0, wz_rps 0,") != std::string::npos);
  CHECK(out.find("  segment 4: t 20-25 s, vx_mps 0, vy_mps -0.2, wz_rps 0,") != std::string::npos);
  CHECK(out.find("before any segment") == std::string::npos);  // its first segment starts at 0

  // Keys left out: 0, and body_height_m 0 is the default height; before the first segment, at rest.
  test::QuadsimProcess q({"validate", (test::source_dir() / "configs/trot.yaml").string(), "--set",
                          "locomotion.commands=[{t_s: 0.5, vy_mps: 0.3}, {t_s: 2, body_height_m: 0.38}]"},
                         scratch);
  REQUIRE(q.started());
  const int q_status = q.wait();
  REQUIRE(WIFEXITED(q_status));
  CHECK(WEXITSTATUS(q_status) == 0);
  const std::string q_out = q.out();
  INFO(q_out);
  CHECK(q_out.find("  before any segment: t 0-0.5 s, at rest (vx_mps 0, vy_mps 0, wz_rps 0), body_height_m 0.42, body_pitch_rad 0\n") !=
        std::string::npos);
  CHECK(q_out.find("  segment 0: t 0.5-2 s, vx_mps 0, vy_mps 0.3, wz_rps 0, body_height_m 0.42, body_pitch_rad 0, gait stand -> trot\n") !=
        std::string::npos);
  CHECK(q_out.find("  segment 1: t 2-10 s, vx_mps 0, vy_mps 0, wz_rps 0, body_height_m 0.38, body_pitch_rad 0, gait trot\n") !=
        std::string::npos);
}
