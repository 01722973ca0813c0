// Closed loop: the Laikago in Bullet under the gait scheduler, the Ipopt MPC in
// stance and the proposed swing law. Bounds are issue 6's acceptance criteria.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "closed_loop_run.h"
#include "app/simulation/simulation_impl.h"

using namespace quadsim;

namespace {

using test::Run;
using test::run;

// Lift-off times of a leg after t_from: actual contact 1 -> 0 followed by at least
// kMinSwingSamples samples in the air (a swing, not a contact flicker while rocking).
constexpr std::size_t kMinSwingSamples = 4;  // 40 ms at the log's 100 Hz; swings last >= 60 ms
std::vector<double> lift_offs(const Run& r, const std::string& leg, double t_from) {
  const auto t = r.column("time_s");
  const auto c = r.column(leg + "_contact_bool");
  std::vector<double> out;
  for (std::size_t i = 1; i + kMinSwingSamples < t.size(); ++i) {
    if (!(t[i] > t_from && c[i - 1] > 0.5 && c[i] < 0.5)) continue;
    bool airborne = true;
    for (std::size_t k = 0; k < kMinSwingSamples; ++k) airborne &= c[i + k] < 0.5;
    if (airborne) out.push_back(t[i]);
  }
  return out;
}

// Mean phase offset of `leg`'s lift-offs after FR's, as a fraction of the cycle.
double phase_offset(const Run& r, const std::string& leg, double cycle_s, double t_from) {
  const auto fr = lift_offs(r, "FR", t_from);
  const auto other = lift_offs(r, leg, t_from);
  REQUIRE(fr.size() >= 4);
  REQUIRE(other.size() >= 4);
  // Circular mean of (t_leg - t_FR) / T over all lift-offs.
  double s = 0.0, c = 0.0;
  for (double t_leg : other) {
    const double phase = 2 * M_PI * std::fmod(t_leg - fr.front() + 100 * cycle_s, cycle_s) / cycle_s;
    s += std::sin(phase);
    c += std::cos(phase);
  }
  double mean = std::atan2(s, c) / (2 * M_PI);
  return mean < -1e-9 ? mean + 1.0 : mean;
}

double circular_distance(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 1.0);
  return std::min(d, 1.0 - d);
}

// Issue 6's bounds.
constexpr double kVelocityFraction = 0.10;     // mean vx within 10 % of the command
constexpr double kHeightBand_m = 0.02;         // base height within +-2 cm of desired
constexpr double kYawDrift_rad = 0.1;
constexpr double kYawRateFraction = 0.15;
// Lift-offs follow the schedule (the log samples at 100 Hz): 0.05 cycle covers a 10 ms sample.
constexpr double kPhaseOffsetTolerance = 0.05;

}  // namespace

TEST_CASE("trot at 0.5 m/s for 10 s: speed, height, heading", "[closed-loop][trot]") {
  const Run r = run("trot.yaml", {}, "trot");
  const auto& s = r.summary;
  INFO(s.dump(2));
  REQUIRE_FALSE(s["fell"].get<bool>());
  CHECK(std::abs(s["vx_mean_mps"].get<double>() - 0.5) < kVelocityFraction * 0.5);
  CHECK(std::abs(s["base_height_mean_m"].get<double>() - s["height_ref_mean_m"].get<double>()) < kHeightBand_m);
  // And at every logged instant of the evaluation window.
  const auto t = r.column("time_s"), z = r.column("base_z_m"), zr = r.column("height_ref_m");
  double worst = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= 5.0) worst = std::max(worst, std::abs(z[i] - zr[i]));
  INFO("worst height error over the last 5 s: " << worst << " m");
  CHECK(worst < kHeightBand_m);
  CHECK(std::abs(s["yaw_change_rad"].get<double>()) < kYawDrift_rad);
  CHECK(s["mpc_fallbacks"].get<long>() == 0);  // Ipopt solved every plan
}

TEST_CASE("trot with MUMPS as Ipopt's linear solver follows the sparse LDL^T run", "[closed-loop][trot][sparse_ldl]") {
  // Same Ipopt iterations, forces equal to rounding: over 3 s of contact-rich
  // closed loop the two runs may drift apart by rounding amplified, no more
  // (measured 1e-12 m).
  constexpr double kSameRunTol_m = 1e-6;
  const std::vector<std::string> args = {"duration_s=3"};
  const Run ldl = run("trot.yaml", args, "trot_ldl");
  std::vector<std::string> with_mumps = args;
  with_mumps.push_back("locomotion.mpc.linear_solver=mumps");
  const Run mumps = run("trot.yaml", with_mumps, "trot_mumps");
  CHECK(ldl.summary["mpc_linear_solver"] == "sparse_ldl");
  CHECK(mumps.summary["mpc_linear_solver"] == "mumps");
  const auto za = ldl.column("base_z_m"), zb = mumps.column("base_z_m");
  const auto xa = ldl.column("base_x_m"), xb = mumps.column("base_x_m");
  REQUIRE(za.size() == zb.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < za.size(); ++i)
    worst = std::max({worst, std::abs(za[i] - zb[i]), std::abs(xa[i] - xb[i])});
  INFO("largest base position difference " << worst << " m");
  CHECK(worst < kSameRunTol_m);
  CHECK(ldl.summary["mpc_iterations_mean"] == mumps.summary["mpc_iterations_mean"]);
}

TEST_CASE("a locomotion run writes the plots of Figs. 3.1-3.7 and the MPC's", "[closed-loop][plots]") {
  app::RunOptions o;
  o.config_path = test::source_dir() / "configs/trot.yaml";
  o.out_dir = test::scratch_dir("trot_plots");
  o.progress = false;
  const nlohmann::json s = app::run_scenario(app::load_run_config(o.config_path, {"duration_s=2"}), o).summary;
  REQUIRE(s.contains("plots_error"));
  CHECK(s["plots_error"] == "");
  constexpr std::uintmax_t kNotEmpty_bytes = 5000;  // a drawn figure, not a blank canvas
  for (const char* png : {"com_height.png", "com_vertical_velocity.png", "joint_angles_FR.png",
                          "motor_torques_FR.png", "gait_diagram.png", "velocity.png", "mpc_forces.png"}) {
    INFO(png);
    REQUIRE(std::filesystem::exists(o.out_dir / png));
    CHECK(std::filesystem::file_size(o.out_dir / png) > kNotEmpty_bytes);
  }
}

TEST_CASE("turning in place at 0.8 rad/s", "[closed-loop][turn]") {
  const Run r = run("turn.yaml", {}, "turn");
  INFO(r.summary.dump(2));
  REQUIRE_FALSE(r.summary["fell"].get<bool>());
  CHECK(std::abs(r.summary["yaw_rate_mean_rps"].get<double>() - 0.8) < kYawRateFraction * 0.8);
}

TEST_CASE("pace, pronk and gallop for 10 s: no fall, Table 3.2's phase offsets", "[closed-loop][gaits]") {
  struct Case {
    const char* config;
    double fl, rr, rl;  // lift-off offsets after FR, cycles (Table 3.2)
  };
  for (const Case& c : {Case{"pace.yaml", 0.5, 0.0, 0.5}, Case{"pronk.yaml", 0.0, 0.0, 0.0},
                        Case{"gallop.yaml", 0.0, 0.63, 0.63}}) {
    const Run r = run(c.config, {}, std::string("gait_") + c.config);
    INFO(c.config << "\n" << r.summary.dump(2));
    CHECK_FALSE(r.summary["fell"].get<bool>());
    const double duty = std::string(c.config) == "pronk.yaml" ? 0.8 : std::string(c.config) == "gallop.yaml" ? 0.73 : 0.6;
    const double cycle = 0.3 / duty;
    const double fl = phase_offset(r, "FL", cycle, 2.0), rr = phase_offset(r, "RR", cycle, 2.0),
                 rl = phase_offset(r, "RL", cycle, 2.0);
    INFO("measured offsets FL " << fl << ", RR " << rr << ", RL " << rl);
    CHECK(circular_distance(fl, c.fl) < kPhaseOffsetTolerance);
    CHECK(circular_distance(rr, c.rr) < kPhaseOffsetTolerance);
    CHECK(circular_distance(rl, c.rl) < kPhaseOffsetTolerance);
  }
}

TEST_CASE("a 100 N lateral push during trot: no fall, velocity back within 1 s", "[closed-loop][push]") {
  const Run r = run("push.yaml", {}, "push");
  INFO(r.summary.dump(2));
  REQUIRE_FALSE(r.summary["fell"].get<bool>());
  // Push over [5.0, 5.1) s. Velocity averaged over one gait cycle (0.5 s) ending 1 s after it.
  const auto t = r.column("time_s"), vx = r.column("base_vx_mps"), vy = r.column("base_vy_mps"),
             yaw = r.column("base_yaw_rad");
  double sx = 0.0, sy = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 5.6 || t[i] >= 6.1) continue;
    sx += std::cos(yaw[i]) * vx[i] + std::sin(yaw[i]) * vy[i];
    sy += -std::sin(yaw[i]) * vx[i] + std::cos(yaw[i]) * vy[i];
    ++n;
  }
  INFO("mean heading-frame velocity over [5.6, 6.1) s: " << sx / n << ", " << sy / n << " m/s");
  CHECK(std::abs(sx / n - 0.5) < kVelocityFraction * 0.5);
  CHECK(std::abs(sy / n) < kVelocityFraction * 0.5);
}

TEST_CASE("trot over 3 cm random bumps: no fall, early and late touch-downs handled", "[closed-loop][rough]") {
  const Run r = run("rough.yaml", {}, "rough");
  INFO(r.summary.dump(2));
  CHECK_FALSE(r.summary["fell"].get<bool>());
  CHECK(r.summary["early_contacts"].get<long>() > 0);
  // The feet that land in a valley land late (a search from the foothold), within
  // lost_contact_depth_m of it: on bumps of 3 cm peak to valley the ground is not lost.
  CHECK(r.summary["late_touchdowns"].get<long>() > 0);
  CHECK(r.summary["lost_contacts"].get<long>() == 0);
  // Every search ends in a touch-down: no foot is still searching at the end.
  for (const char* leg : {"FR", "FL", "RR", "RL"}) {
    const auto searching = r.column(std::string(leg) + "_searching_bool");
    CHECK(searching.back() < 0.5);
  }
}

TEST_CASE("the thesis's 30 s command schedule: no fall", "[closed-loop][schedule]") {
  const Run r = run("thesis_schedule.yaml", {}, "thesis_schedule");
  INFO(r.summary.dump(2));
  CHECK_FALSE(r.summary["fell"].get<bool>());
  CHECK_FALSE(r.summary["diverged"].get<bool>());
}

TEST_CASE("MPC with all four feet in stance holds the height for 10 s and rejects a 50 N push",
          "[closed-loop][mpc-stand]") {
  const Run r = run("trot.yaml",
                    {"locomotion.gaits=[{t_s: 0, gait: gaits/stand.yaml}]", "locomotion.commands=[]",
                     "locomotion.pushes=[{t_s: 5.0, duration_s: 0.1, force_N: [0, 50, 0]}]", "duration_s=10"},
                    "mpc_stand");
  INFO(r.summary.dump(2));
  REQUIRE_FALSE(r.summary["fell"].get<bool>());
  const auto t = r.column("time_s"), z = r.column("base_z_m"), zr = r.column("height_ref_m"),
             y = r.column("base_y_m"), vy = r.column("base_vy_mps");
  constexpr double kStandHeightBand_m = 0.01;  // issue 5: +-1 cm of the desired height
  double worst = 0.0;
  // The drop from 0.48 m settles within 1.5 s; the push comes at 5 s.
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= 1.5 && (t[i] < 5.0 || t[i] >= 7.0)) worst = std::max(worst, std::abs(z[i] - zr[i]));
  INFO("worst height error (after settling, outside the push) " << worst << " m; final lateral offset " << y.back()
                                                                  << " m");
  CHECK(worst < kStandHeightBand_m);
  // Recovered: at rest again within 2 s of the push.
  constexpr double kAtRest_mps = 0.02;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= 7.1) CHECK(std::abs(vy[i]) < kAtRest_mps);
}

TEST_CASE("MPC tracks a body-height step while standing", "[closed-loop][mpc-stand]") {
  const Run r = run("trot.yaml",
                    {"locomotion.gaits=[{t_s: 0, gait: gaits/stand.yaml}]",
                     "locomotion.commands=[{t_s: 0}, {t_s: 2.0, body_height_m: 0.38}]", "duration_s=4"},
                    "mpc_height_step");
  INFO(r.summary.dump(2));
  REQUIRE_FALSE(r.summary["fell"].get<bool>());
  const auto t = r.column("time_s"), z = r.column("base_z_m"), zr = r.column("height_ref_m");
  constexpr double kStepBand_m = 0.01;  // within 1 cm of the new height 1 s after the step
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 3.0) continue;
    INFO("t " << t[i] << " z " << z[i] << " ref " << zr[i]);
    CHECK(std::abs(z[i] - zr[i]) < kStepBand_m);
    CHECK(zr[i] < 0.39);  // the reference did step down
  }
}

TEST_CASE("MPC tracks a body-pitch step while standing", "[closed-loop][mpc-stand]") {
  const Run r = run("trot.yaml",
                    {"locomotion.gaits=[{t_s: 0, gait: gaits/stand.yaml}]",
                     "locomotion.commands=[{t_s: 0}, {t_s: 2.0, body_pitch_rad: 0.1}]", "duration_s=4"},
                    "mpc_pitch_step");
  INFO(r.summary.dump(2));
  REQUIRE_FALSE(r.summary["fell"].get<bool>());
  const auto t = r.column("time_s"), pitch = r.column("base_pitch_rad"), ref = r.column("pitch_ref_rad"),
             z = r.column("base_z_m"), zr = r.column("height_ref_m");
  // The standing MPC settles with a static pitch offset (measured 0.016 rad,
  // the same before and after the step): the absolute band allows it, and the
  // step itself must be tracked much closer.
  constexpr double kPitchBand_rad = 0.02;
  constexpr double kStepTol_rad = 0.005;   // measured 0.0002 rad
  constexpr double kHeightBand_m = 0.01;   // the height is held through the step
  double before = 0.0, after = 0.0;
  int n_before = 0, n_after = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 1.5 || (t[i] >= 2.0 && t[i] < 3.0)) continue;  // settling after the drop and after the step
    INFO("t " << t[i] << " pitch " << pitch[i] << " ref " << ref[i] << " z " << z[i]);
    CHECK(ref[i] == (t[i] < 2.0 ? 0.0 : 0.1));
    CHECK(std::abs(pitch[i] - ref[i]) < kPitchBand_rad);
    CHECK(std::abs(z[i] - zr[i]) < kHeightBand_m);
    (t[i] < 2.0 ? before : after) += pitch[i];
    ++(t[i] < 2.0 ? n_before : n_after);
  }
  REQUIRE(n_before > 0);
  REQUIRE(n_after > 0);
  const double step = after / n_after - before / n_before;
  INFO("mean pitch change across the step " << step << " rad");
  CHECK(std::abs(step - 0.1) < kStepTol_rad);
}

TEST_CASE("trot with the MPC at 100 Hz (the reference controller's rate) walks too", "[closed-loop][trot]") {
  const Run r = run("trot.yaml", {"locomotion.mpc.rate_hz=100", "duration_s=8", "locomotion.evaluation_window_s=4"},
                    "trot_100hz");
  INFO(r.summary.dump(2));
  REQUIRE_FALSE(r.summary["fell"].get<bool>());
  CHECK(std::abs(r.summary["vx_mean_mps"].get<double>() - 0.5) < kVelocityFraction * 0.5);
  CHECK(r.summary["mpc_solves"].get<long>() == 800);  // one solve per 10 ms
}

TEST_CASE("trot with noisy state estimates: marked in the summary, seeded, still walking", "[closed-loop][estimation]") {
  const std::vector<std::string> noisy = {"duration_s=4", "estimation.velocity_noise_mps=0.02",
                                          "estimation.joint_rate_noise_rps=0.05", "locomotion.evaluation_window_s=2"};
  const Run a = run("trot.yaml", noisy, "trot_noise_a");
  INFO(a.summary.dump(2));
  CHECK_FALSE(a.summary["fell"].get<bool>());
  CHECK_THAT(a.summary["state_source"].get<std::string>(), Catch::Contains("noise"));
  const Run b = run("trot.yaml", noisy, "trot_noise_b");
  CHECK(a.summary["final_position_m"] == b.summary["final_position_m"]);  // the noise is seeded
  const Run truth = run("trot.yaml", {"duration_s=4"}, "trot_truth");
  CHECK(truth.summary["state_source"] == "simulator ground truth");
  CHECK(truth.summary["final_position_m"] != a.summary["final_position_m"]);
  // The log shows what the controller saw: the noisy velocity, with the
  // configured spread (0.02 m/s; 400 samples at 100 Hz give about +-7 %), or the truth.
  constexpr double kNoiseSpreadTol = 0.2;
  const auto seen = a.column("seen_base_vx_mps"), vx = a.column("base_vx_mps");
  double sq = 0.0;
  for (std::size_t i = 0; i < seen.size(); ++i) sq += (seen[i] - vx[i]) * (seen[i] - vx[i]);
  const double spread = std::sqrt(sq / seen.size());
  INFO("spread of the seen vx about the true vx " << spread << " m/s");
  CHECK(std::abs(spread - 0.02) < kNoiseSpreadTol * 0.02);
  CHECK(truth.column("seen_base_vx_mps") == truth.column("base_vx_mps"));
  CHECK(truth.column("seen_base_pitch_rad") == truth.column("base_pitch_rad"));
}

TEST_CASE("walk, bound and the step: the shipped scenarios run without a fall", "[closed-loop][gaits]") {
  for (const char* config : {"walk.yaml", "bound.yaml", "step.yaml"}) {
    const Run r = run(config, {}, std::string("shipped_") + config);
    INFO(config << "\n" << r.summary.dump(2));
    CHECK_FALSE(r.summary["fell"].get<bool>());
    CHECK_FALSE(r.summary["diverged"].get<bool>());
    // It went forward: more than half of the 2.7 m that 9 s at the commanded 0.3 m/s would cover
    // (and, for step.yaml, well past the step's edge at 1 m).
    constexpr double kMinDistance_m = 1.35;
    CHECK(r.summary["final_position_m"][0].get<double>() > kMinDistance_m);
  }
}

// Issue 12 item 1: tracking without bias, over the last 5 s of 15 s runs.
namespace {

constexpr double kTrackingRunDuration = 15.0;
// |mean vx - command| <= 2 % of the command or 0.01 m/s, whichever is larger (trot, pace, walk).
constexpr double kTrackingFraction = 0.02;
constexpr double kTrackingFloor_mps = 0.01;
constexpr double kFlightGaitFraction = 0.05;  // pronk, gallop, bound at 0.5 m/s
constexpr double kTurnFraction = 0.03;         // 0.8 rad/s in place
constexpr double kHeightTolerance_m = 0.003;  // base origin above the terrain, vs the command
// height_ref_m is the ground estimate plus the command: on flat ground the
// estimate is the stance toes' sunk centres minus the radius plus the 3 mm
// sinkage, right to the sinkage's spread (+-0.3 mm, docs/design/locomotion.md).
constexpr double kHeightRefTolerance_m = 0.0005;
constexpr double kLateralDrift_per_m = 0.001;  // straight trot: sideways metres per metre walked
constexpr long kMaxNominalEvents = 2;          // early and lost contacts each, flat trot, 15 s
constexpr double kTrackingWindow_s = 5.0;      // the means are over the run's last 5 s
constexpr double kSidewaysFraction = 0.03;     // vy 0.3 m/s
constexpr double kYawDriftSpan_s = 10.0;       // yaw and lateral drift over the run's last 10 s
constexpr double kSidewaysYawDrift_rad = 0.02;
constexpr double kAsyncFraction = 0.01;        // async vx against the synchronous run's
// Async may drift sideways at most this much more than sync (measured: the
// same to 0.001 mm/m; the gait's first steps sidestep a few mm once, which is
// an offset, so drift is measured once walking).
constexpr double kDriftAgreement_per_m = 0.0001;

// The last logged row at or before t_s.
std::size_t row_at(const Run& r, double t_s) {
  const std::vector<double> t = r.column("time_s");
  const auto it = std::upper_bound(t.begin(), t.end(), t_s + 1e-9);
  REQUIRE(it != t.begin());
  return static_cast<std::size_t>(it - t.begin()) - 1;
}

double value_at(const Run& r, const std::string& column, double t_s) { return r.column(column)[row_at(r, t_s)]; }

double window_mean(const Run& r, const std::string& column, double from_s) {
  const std::vector<double> v = r.column(column);
  const std::size_t from = row_at(r, from_s);
  double sum = 0.0;
  for (std::size_t i = from; i < v.size(); ++i) sum += v[i];
  return sum / static_cast<double>(v.size() - from);
}

// Sideways (world y) metres per metre walked along x, from from_s to the end.
double lateral_drift_per_m(const Run& r, double from_s) {
  const std::vector<double> x = r.column("base_x_m"), y = r.column("base_y_m");
  const std::size_t i = row_at(r, from_s);
  return (y.back() - y[i]) / (x.back() - x[i]);
}

Run run_at(const std::string& gait, double vx, const std::string& scratch) {
  return run("trot.yaml",
             {"duration_s=" + std::to_string(kTrackingRunDuration), "locomotion.gaits[1].gait=gaits/" + gait + ".yaml",
              "locomotion.commands[1].vx_mps=" + std::to_string(vx)},
             scratch);
}

void check_tracking(const std::string& gait, double vx, double fraction, double floor_mps) {
  const Run r = run_at(gait, vx, "tracking_" + gait);
  const auto& s = r.summary;
  INFO(gait << " at " << vx << " m/s: " << s.dump(2));
  REQUIRE_FALSE(s["fell"].get<bool>());
  CHECK(std::abs(s["vx_mean_mps"].get<double>() - vx) <= std::max(fraction * vx, floor_mps));
}

}  // namespace

TEST_CASE("tracking: trot, pace and walk at 0.3-1.5 m/s within 2 % (or 1 cm/s)", "[closed-loop][tracking]") {
  const std::string gait = GENERATE(as<std::string>{}, "trot", "pace", "walk");
  for (double vx : {0.3, 0.5, 1.0, 1.5}) check_tracking(gait, vx, kTrackingFraction, kTrackingFloor_mps);
}

TEST_CASE("tracking: pronk, gallop and bound at 0.5 m/s within 5 %", "[closed-loop][tracking]") {
  const std::string gait = GENERATE(as<std::string>{}, "pronk", "gallop", "bound");
  check_tracking(gait, 0.5, kFlightGaitFraction, 0.0);
}

TEST_CASE("tracking: turning in place at 0.8 rad/s within 3 %", "[closed-loop][tracking]") {
  const Run r = run("turn.yaml", {"duration_s=15"}, "tracking_turn");
  INFO(r.summary.dump(2));
  REQUIRE_FALSE(r.summary["fell"].get<bool>());
  CHECK(std::abs(r.summary["yaw_rate_mean_rps"].get<double>() - 0.8) <= kTurnFraction * 0.8);
}

TEST_CASE("tracking: sideways at 0.3 m/s within 3 %, yaw drift under 0.02 rad per 10 s", "[closed-loop][tracking]") {
  const Run r = run("trot.yaml",
                    {"duration_s=" + std::to_string(kTrackingRunDuration), "locomotion.commands[1].vx_mps=0",
                     "locomotion.commands[1].vy_mps=0.3"},
                    "tracking_sideways");
  INFO(r.summary.dump(2));
  REQUIRE_FALSE(r.summary["fell"].get<bool>());
  const double t_end = kTrackingRunDuration;
  CHECK(std::abs(window_mean(r, "base_vy_mps", t_end - kTrackingWindow_s) - 0.3) <= kSidewaysFraction * 0.3);
  const double yaw_drift = value_at(r, "base_yaw_rad", t_end) - value_at(r, "base_yaw_rad", t_end - kYawDriftSpan_s);
  CHECK(std::abs(yaw_drift) < kSidewaysYawDrift_rad);
}

TEST_CASE("tracking: the async MPC (40 Hz, 10 ms latency) within 1 % of the synchronous run's vx, drifting no more",
          "[closed-loop][tracking][async]") {
  const std::vector<std::string> args{"duration_s=" + std::to_string(kTrackingRunDuration)};
  std::vector<std::string> async_args = args;
  async_args.push_back("locomotion.mpc.async=true");
  const Run sync = run("trot.yaml", args, "tracking_sync");
  const Run async = run("trot.yaml", async_args, "tracking_async");
  INFO("sync: " << sync.summary.dump(2) << "\nasync: " << async.summary.dump(2));
  REQUIRE_FALSE(sync.summary["fell"].get<bool>());
  REQUIRE_FALSE(async.summary["fell"].get<bool>());
  CHECK(async.summary["mpc_async"].get<bool>());
  const double vx_sync = sync.summary["vx_mean_mps"].get<double>();
  CHECK(std::abs(async.summary["vx_mean_mps"].get<double>() - vx_sync) <= kAsyncFraction * vx_sync);
  const double from_s = kTrackingRunDuration - kYawDriftSpan_s;
  const double drift_sync = std::abs(lateral_drift_per_m(sync, from_s));
  const double drift_async = std::abs(lateral_drift_per_m(async, from_s));
  CHECK(drift_async <= drift_sync + kDriftAgreement_per_m);
  CHECK(drift_async <= kLateralDrift_per_m);
}

TEST_CASE("flat trot at 0.5 and 1.5 m/s: height as commanded, straight, touch-downs on time",
          "[closed-loop][tracking][contacts]") {
  const double vx = GENERATE(0.5, 1.5);
  const Run r = run_at("trot", vx, "tracking_flat");
  const auto& s = r.summary;
  INFO("trot at " << vx << " m/s: " << s.dump(2));
  REQUIRE_FALSE(s["fell"].get<bool>());
  constexpr double kCommandedHeight_m = 0.42;  // the Laikago's nominal body height (robots/laikago)
  CHECK(std::abs(s["base_height_mean_m"].get<double>() - kCommandedHeight_m) <= kHeightTolerance_m);
  CHECK(std::abs(s["height_ref_mean_m"].get<double>() - kCommandedHeight_m) <= kHeightRefTolerance_m);
  const auto p = s["final_position_m"];
  if (vx == 0.5) CHECK(std::abs(p[1].get<double>()) <= kLateralDrift_per_m * p[0].get<double>());
  CHECK(s["early_contacts"].get<long>() <= kMaxNominalEvents);
  CHECK(s["lost_contacts"].get<long>() <= kMaxNominalEvents);
  // Every touch-down inside the 10 ms tolerance, and timed (about 2 swings per leg per second).
  CHECK(s["touchdowns"].get<long>() > 100);
  CHECK(s["touchdown_error_ms_max"].get<double>() <= 10.0);
  CHECK(s["touchdown_error_ms_mean"].get<double>() <= s["touchdown_error_ms_max"].get<double>());
}

TEST_CASE("the MPC's friction follows the ground: trot on friction 0.2 and 0.1", "[closed-loop][friction]") {
  const double mu = GENERATE(0.2, 0.1);
  const Run r = run("trot.yaml", {"terrain.friction=" + std::to_string(mu)}, "friction");
  const auto& s = r.summary;
  INFO("ground friction " << mu << ": " << s.dump(2));
  CHECK_FALSE(s["fell"].get<bool>());
  CHECK(std::abs(s["vx_mean_mps"].get<double>() - 0.5) < kVelocityFraction * 0.5);
  CHECK(s["mpc_mu"].get<double>() == Approx(mu / std::sqrt(2.0)));
  CHECK_FALSE(s["mpc_mu_above_ground"].get<bool>());
  // An explicit mu wins, and one above the ground's is flagged.
  const Run high = run("trot.yaml", {"duration_s=2", "terrain.friction=0.2", "locomotion.mpc.mu=0.45"}, "friction_high");
  CHECK(high.summary["mpc_mu"].get<double>() == 0.45);
  CHECK(high.summary["mpc_mu_above_ground"].get<bool>());
}

TEST_CASE("tracking: lost contacts mean the ground was not found: fast gaits and the A1 lose at most 2 % of touch-downs",
          "[closed-loop][tracking][contacts]") {
  // Issue 22: their feet land 10-20 ms after the schedule, past the 10 ms tolerance, and
  // every one of those landings used to count as lost (pronk 1.0 m/s: 144 of 148). Late
  // is late: counted in late_touchdowns, its lateness in the touch-down error.
  constexpr double kMaxLostFraction = 0.02;
  struct Case { const char* gait; double vx; const char* robot; };
  const Case c = GENERATE(Case{"pronk", 1.0, ""}, Case{"pace", 1.5, ""}, Case{"gallop", 1.0, ""},
                          Case{"trot", 1.0, "../robots/a1/a1.yaml"});
  std::vector<std::string> overrides{"duration_s=10", std::string("locomotion.gaits[1].gait=gaits/") + c.gait + ".yaml",
                                     "locomotion.commands[1].vx_mps=" + std::to_string(c.vx)};
  if (*c.robot) overrides.push_back(std::string("robot=") + c.robot);
  const Run r = run("trot.yaml", overrides, "lost_fraction");
  const auto& s = r.summary;
  INFO(c.gait << " at " << c.vx << " m/s " << c.robot << ": " << s.dump(2));
  REQUIRE_FALSE(s["fell"].get<bool>());
  const long touchdowns = s["touchdowns"].get<long>();
  REQUIRE(touchdowns > 50);
  CHECK(static_cast<double>(s["lost_contacts"].get<long>()) <= kMaxLostFraction * touchdowns);
  // The late ones are counted as late, and within what the touch-down error reports.
  CHECK(s["late_touchdowns"].get<long>() <= touchdowns);
  if (s["late_touchdowns"].get<long>() > 0) CHECK(s["touchdown_error_ms_max"].get<double>() > 10.0);
}
