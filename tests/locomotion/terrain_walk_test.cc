// Closed loop over the shipped terrain configs: down a step, up a slope and a
// flight of stairs, without a fall and ending as high as the ground rose.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "app/scenarios/scenario.h"
#include "closed_loop_run.h"
#include "core/input_error.h"

using namespace quadsim;

namespace {

using test::Run;
using test::run;

// The base ends this close to its start height plus the ground's rise: the
// walking height is held to about 1 cm over uneven ground (issue 5's band).
constexpr double kRiseTol_m = 0.02;
// The nominal walking height above the ground, as the run starts (robot YAML body_height_m).
double start_clearance_m(const Run& r) {
  const auto t = r.column("time_s"), z = r.column("base_z_m"), ground = r.column("terrain_z_m");
  // At 1 s the stand has settled and the trot begins.
  std::size_t i = 0;
  while (t[i] < 1.0) ++i;
  return z[i] - ground[i];
}

void check_rise(const Run& r, double rise_m) {
  const auto z = r.column("base_z_m"), ground = r.column("terrain_z_m");
  INFO("start clearance " << start_clearance_m(r) << " m, final base z " << z.back() << " m, ground under it "
                          << ground.back() << " m, expected rise " << rise_m << " m");
  CHECK(std::abs(ground.back() - rise_m) < 1e-9);  // it reached the top (or bottom) level
  CHECK(std::abs(z.back() - (start_clearance_m(r) + rise_m)) < kRiseTol_m);
}

}  // namespace

TEST_CASE("trot down a 6 cm step at 0.4 m/s: no fall, the feet go below the upper level", "[closed-loop][terrain]") {
  const Run r = run("step_down.yaml", {}, "terrain_step_down");
  INFO(r.summary.dump(2));
  CHECK_FALSE(r.summary["fell"].get<bool>());
  CHECK_FALSE(r.summary["diverged"].get<bool>());
  check_rise(r, -0.06);
  // Past the edge the ground is 6 cm below the planned footholds: more than
  // lost_contact_depth_m (2 cm), so those feet lost the ground, not merely landed late.
  CHECK(r.summary["lost_contacts"].get<long>() > 0);
  // Every foot stood on the lower level: its toe centre below the upper level by more than
  // half the step (a toe of about 2 cm radius standing at -6 cm has its centre near -4 cm).
  constexpr double kBelowUpper_m = -0.03;
  for (const char* leg : {"FR", "FL", "RR", "RL"}) {
    const auto x = r.column(std::string(leg) + "_foot_x_m"), z = r.column(std::string(leg) + "_foot_z_m");
    double lowest = 1.0;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (x[i] > 1.05) lowest = std::min(lowest, z[i]);
    INFO(leg << " lowest toe centre past the edge " << lowest << " m");
    CHECK(lowest < kBelowUpper_m);
  }
}

TEST_CASE("the step down at 0.3 and 0.5 m/s: no fall", "[closed-loop][terrain]") {
  for (const char* speed : {"0.3", "0.5"}) {
    const Run r = run("step_down.yaml", {std::string("locomotion.commands[1].vx_mps=") + speed},
                      std::string("terrain_step_down_") + speed);
    INFO("vx " << speed << "\n" << r.summary.dump(2));
    CHECK_FALSE(r.summary["fell"].get<bool>());
    check_rise(r, -0.06);
  }
}

TEST_CASE("trot up the 10 degree slope at 0.3 m/s: no fall, ends 0.35 m higher", "[closed-loop][terrain]") {
  const Run r = run("slope.yaml", {}, "terrain_slope");
  INFO(r.summary.dump(2));
  CHECK_FALSE(r.summary["fell"].get<bool>());
  CHECK_FALSE(r.summary["diverged"].get<bool>());
  check_rise(r, 2.0 * std::tan(10.0 * M_PI / 180.0));
}

TEST_CASE("trot up 5 stairs of 5 cm at 0.3 m/s: no fall, ends 0.25 m higher", "[closed-loop][terrain]") {
  const Run r = run("stairs.yaml", {}, "terrain_stairs");
  INFO(r.summary.dump(2));
  CHECK_FALSE(r.summary["fell"].get<bool>());
  CHECK_FALSE(r.summary["diverged"].get<bool>());
  check_rise(r, 5 * 0.05);
}

TEST_CASE("the log has the push force and the ground height at every row", "[closed-loop][terrain][log]") {
  const Run r = run("push.yaml", {"duration_s=6"}, "terrain_push_log");
  const auto t = r.column("time_s"), fy = r.column("push_fy_N"), fx = r.column("push_fx_N"), tz = r.column("terrain_z_m");
  for (std::size_t i = 0; i < t.size(); ++i) {
    // push.yaml: 100 N along +y over [5.0, 5.1) s; flat ground. A row covers the steps since
    // the previous one, so the row at 5.1 s holds the push of the step at 5.099 s.
    constexpr double kRowTime_s = 1e-9;  // row times are multiples of 10 ms, to rounding
    const bool pushing = t[i] >= 5.0 - kRowTime_s && t[i] <= 5.1 + kRowTime_s;
    INFO("t " << t[i]);
    CHECK(fy[i] == (pushing ? 100.0 : 0.0));
    CHECK(fx[i] == 0.0);
    CHECK(tz[i] == 0.0);
  }
}

TEST_CASE("rough.yaml at 1.5 m/s for 12 s walks off the height field's patch and on, without a fall",
          "[closed-loop][terrain]") {
  // The patch ends at x = 6 m, which this run passes at about t = 5.5 s. Before issue 22
  // there was no ground beyond it: every run of a speed sweep at 1.2 m/s and above fell.
  const Run r = run("rough.yaml", {"duration_s=12", "locomotion.commands[1].vx_mps=1.5"}, "terrain_rough_off_patch");
  INFO(r.summary.dump(2));
  const auto x = r.column("base_x_m"), z = r.column("base_z_m"), ground = r.column("terrain_z_m");
  CHECK(x.back() > 12.0);
  CHECK_FALSE(r.summary["fell"].get<bool>());
  CHECK_FALSE(r.summary["diverged"].get<bool>());
  // Beyond the patch the logged ground is the flat ground the feet stand on.
  CHECK(ground.back() == 0.0);
  CHECK(std::abs(z.back() - start_clearance_m(r)) < kRiseTol_m);
}

TEST_CASE("a command schedule that could leave the modelled ground is refused before the first step", "[terrain]") {
  // 3 m/s for 1000 s is 3 km; the ground is modelled to sim::kGroundReach_m (2 km) each way.
  const std::filesystem::path config = test::source_dir() / "configs/trot.yaml";
  try {
    app::prepare(app::load_run_config(config, {"duration_s=1000", "locomotion.commands[1].vx_mps=3"}), config);
    FAIL("no error");
  } catch (const InputError& e) {
    INFO(e.what());
    CHECK(std::string(e.what()).find("duration_s") != std::string::npos);
    CHECK(std::string(e.what()).find("modelled ground") != std::string::npos);
  }
  CHECK_NOTHROW(app::prepare(app::load_run_config(config, {"duration_s=300", "locomotion.commands[1].vx_mps=3"}), config));
}
