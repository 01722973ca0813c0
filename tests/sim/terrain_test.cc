// The terrain types: what build_terrain generates (the height field's range,
// roughness, flat start and ramp) and that Bullet's ground is where
// terrain_height says it is (a ball dropped on it touches at that height).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "sim/physics.h"
#include "sim/terrain.h"
#include "sim/urdf.h"
#include "test_paths.h"

using namespace quadsim;

namespace {

// A free ball of radius kBallRadius_m, the only link. Its URDF goes to a
// directory of this process's own: ctest runs each case as a process, and
// scratch_dir() empties the directory it names, so a shared one raced (a case
// failed once when another emptied it between the write and the load).
constexpr double kBallRadius_m = 0.02;
RobotDescription ball() {
  const std::filesystem::path file = test::scratch_dir("terrain_ball_" + std::to_string(::getpid())) / "ball.urdf";
  std::ofstream(file) << R"(<robot name="ball"><link name="ball"><inertial><mass value="1"/>
    <inertia ixx="1.6e-4" iyy="1.6e-4" izz="1.6e-4" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><sphere radius="0.02"/></geometry></collision></link></robot>)";
  return sim::load_urdf(file);
}

// Where the ball, dropped from kDropGap_m above terrain_height at (x, y), touches the ground.
constexpr double kDropGap_m = 0.01;
constexpr int kSettleSteps = 100;  // 0.1 s at 1 kHz: it has landed and barely rolled
Vec3 touch_point(const sim::Terrain& terrain, double x_m, double y_m) {
  sim::PhysicsOptions o;
  o.terrain = terrain;
  sim::PhysicsWorld world(ball(), o);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Vec3(x_m, y_m, sim::terrain_height(terrain, x_m, y_m) + kBallRadius_m + kDropGap_m);
  world.reset(T, Eigen::VectorXd());
  for (int k = 0; k < kSettleSteps; ++k) world.step();
  const sim::GroundContact c = world.ground_contact(0);
  REQUIRE(c.touching);
  return c.point_W;
}

// Bullet's contact point lies within this of the surface (penetration of a resting 1 kg ball).
constexpr double kContactHeightTol_m = 1e-3;

void check_agrees(const sim::Terrain& terrain, double x_m, double y_m) {
  const Vec3 p = touch_point(terrain, x_m, y_m);
  const double expected = sim::terrain_height(terrain, p.x(), p.y());
  INFO("dropped at x " << x_m << ": touches at " << p.transpose() << ", terrain_height " << expected);
  CHECK(std::abs(p.z() - expected) < kContactHeightTol_m);
}

sim::Terrain field_spec(double amplitude_m) {
  sim::Terrain spec;
  spec.type = sim::Terrain::Type::kHeightField;
  spec.amplitude_m = amplitude_m;
  return spec;
}

double at(const sim::Terrain& t, int r, int c) { return t.heights_m[static_cast<std::size_t>(r) * t.grid_points() + c]; }

}  // namespace

TEST_CASE("a step down is a lower level after the edge, in terrain_height and in Bullet", "[terrain][step]") {
  sim::Terrain step;
  step.type = sim::Terrain::Type::kStep;
  step.step_x_m = 1.0;
  step.step_height_m = -0.06;
  CHECK(sim::terrain_height(step, 0.9, 0.0) == 0.0);
  CHECK(sim::terrain_height(step, 1.1, 0.0) == -0.06);
  for (double x : {0.5, 0.9, 1.1, 2.0}) check_agrees(step, x, 0.3);
  step.step_height_m = 0.06;
  for (double x : {0.5, 1.1, 2.0}) check_agrees(step, x, -0.3);
}

TEST_CASE("slopes up and down: flat run-up, the incline, flat after; Bullet's ground the same", "[terrain][slope]") {
  for (double angle_deg : {10.0, -10.0}) {
    sim::Terrain spec;
    spec.type = sim::Terrain::Type::kSlope;
    spec.slope_x_m = 1.0;
    spec.slope_angle_deg = angle_deg;
    spec.slope_length_m = 2.0;
    const sim::Terrain slope = sim::build_terrain(spec, 1);
    const double rise_m = 2.0 * std::tan(angle_deg * M_PI / 180.0);
    constexpr double kExact_m = 1e-12;  // a plane's height, to rounding
    CHECK(sim::terrain_height(slope, 0.99, 0.0) == 0.0);
    CHECK(std::abs(sim::terrain_height(slope, 2.0, 0.0) - rise_m / 2.0) < kExact_m);
    CHECK(std::abs(sim::terrain_height(slope, 3.5, 0.0) - rise_m) < kExact_m);
    CHECK(std::abs(sim::slope_rise_m(slope) - rise_m) < kExact_m);
    INFO("angle " << angle_deg << " deg");
    for (double x : {0.5, 1.5, 2.0, 2.6, 3.5}) check_agrees(slope, x, 0.2);
  }
}

TEST_CASE("stairs up and down: each tread at its level, in terrain_height and in Bullet", "[terrain][stairs]") {
  for (double riser_m : {0.05, -0.05}) {
    sim::Terrain spec;
    spec.type = sim::Terrain::Type::kStairs;
    spec.stairs_x_m = 1.0;
    spec.riser_m = riser_m;
    spec.tread_m = 0.3;
    spec.stairs_count = 4;
    const sim::Terrain stairs = sim::build_terrain(spec, 1);
    INFO("riser " << riser_m << " m");
    CHECK(sim::terrain_height(stairs, 0.99, 0.0) == 0.0);
    for (int k = 1; k <= 4; ++k) {
      const double mid_tread_m = 1.0 + (k - 0.5) * 0.3;
      CHECK(sim::terrain_height(stairs, mid_tread_m, 0.0) == k * riser_m);
      check_agrees(stairs, mid_tread_m, 0.0);
    }
    CHECK(sim::terrain_height(stairs, 5.0, 0.0) == 4 * riser_m);  // the top landing runs on
    check_agrees(stairs, 0.5, 0.0);
    check_agrees(stairs, 5.0, 0.0);
  }
}

TEST_CASE("height field: peak to valley is the amplitude, roughness in band, flat start, continuous ramp",
          "[terrain][heightfield]") {
  constexpr double kAmplitude_m = 0.03;
  // max - min is scaled to the amplitude: exact to rounding.
  constexpr double kRangeTol_m = 1e-12;
  // RMS height outside the ramp over the amplitude, for Gaussian-smoothed noise of the
  // default 0.6 m wavelength on a 12 m field: measured 0.136-0.147 over seeds 1-8; the band
  // fails both the old plateau (about 0.75) and unsmoothed uniform noise (about 0.29).
  constexpr double kMinRmsFraction = 0.10, kMaxRmsFraction = 0.20;
  const sim::Terrain spec = field_spec(kAmplitude_m);
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u}) {
    const sim::Terrain t = sim::build_terrain(spec, seed);
    INFO("seed " << seed);
    const auto [lo, hi] = std::minmax_element(t.heights_m.begin(), t.heights_m.end());
    CHECK(std::abs((*hi - *lo) - kAmplitude_m) < kRangeTol_m);
    CHECK(*lo < 0.0);
    CHECK(*hi > 0.0);
    double sum_sq = 0.0;
    int n = 0;
    const int side = t.grid_points();
    const double centre = (side - 1) / 2.0;
    for (int r = 0; r < side; ++r)
      for (int c = 0; c < side; ++c) {
        const double radius_m = std::hypot((c - centre) * t.spacing_m, (r - centre) * t.spacing_m);
        if (radius_m < spec.flat_radius_m) CHECK(at(t, r, c) == 0.0);  // the start disc is flat
        if (radius_m >= spec.flat_radius_m + spec.ramp_m) {
          sum_sq += at(t, r, c) * at(t, r, c);
          ++n;
        }
      }
    const double rms_fraction = std::sqrt(sum_sq / n) / kAmplitude_m;
    INFO("RMS height / amplitude " << rms_fraction);
    CHECK(rms_fraction > kMinRmsFraction);
    CHECK(rms_fraction < kMaxRmsFraction);
    // The ramp rises smoothly: along rays from the start, no change between samples 1 cm apart
    // steeper than kMaxSlope, and the ground just past the disc stays near 0.
    constexpr double kSample_m = 0.01;
    constexpr double kMaxSlope = 0.5;  // 5 mm per cm: 3x a 3 cm peak-to-valley sinusoid of 0.6 m wavelength at its steepest (0.16)
    // 5 cm into the ramp the weight is 0.028 (0.15 at the grid points 10 cm farther out that the
    // bilinear height also reads); the old plateau stood at full height there.
    constexpr double kNearDisc_m = 0.05;
    constexpr double kNearDiscMax_m = 0.03 * kAmplitude_m;
    for (int ray = 0; ray < 16; ++ray) {
      const double ux = std::cos(ray * M_PI / 8.0), uy = std::sin(ray * M_PI / 8.0);
      double last = 0.0;
      for (double s = 0.0; s <= spec.flat_radius_m + spec.ramp_m + 0.5; s += kSample_m) {
        const double h = sim::terrain_height(t, s * ux, s * uy);
        CHECK(std::abs(h - last) <= kMaxSlope * kSample_m);
        last = h;
      }
      CHECK(std::abs(sim::terrain_height(t, (spec.flat_radius_m + kNearDisc_m) * ux, (spec.flat_radius_m + kNearDisc_m) * uy)) <
            kNearDiscMax_m);
    }
  }
  // Seeded: the same seed gives the same field, another seed another.
  CHECK(sim::build_terrain(spec, 3).heights_m == sim::build_terrain(spec, 3).heights_m);
  CHECK(sim::build_terrain(spec, 3).heights_m != sim::build_terrain(spec, 4).heights_m);
}

TEST_CASE("height field: Bullet's ground follows the grid", "[terrain][heightfield]") {
  const sim::Terrain t = sim::build_terrain(field_spec(0.05), 1);
  for (double x : {-2.0, 1.3, 2.7}) check_agrees(t, x, 0.7);
}

TEST_CASE("height field: the ground goes on beyond the patch, flat at its border's height, in Bullet as logged",
          "[terrain][heightfield]") {
  const sim::Terrain spec = field_spec(0.05);
  const sim::Terrain t = sim::build_terrain(spec, 1);
  const int side = t.grid_points();
  const double half_m = (side - 1) * t.spacing_m / 2.0;  // 6 m: the patch is [-6, 6]^2
  // The border is at z = 0 all round, and the field fades to it over the ramp inside it.
  for (int k = 0; k < side; ++k) {
    CHECK(at(t, 0, k) == 0.0);
    CHECK(at(t, side - 1, k) == 0.0);
    CHECK(at(t, k, 0) == 0.0);
    CHECK(at(t, k, side - 1) == 0.0);
  }
  // Before issue 22 the patch simply ended: a ball dropped beyond it fell through, while
  // terrain_height (and so the log and the replay) held the edge's heights.
  for (const auto& [x, y] : {std::pair{half_m + 0.5, 0.3}, {-half_m - 3.0, -2.0}, {1.0, half_m + 20.0},
                             {0.5, -half_m - 0.05}, {half_m + 100.0, half_m + 100.0}, {1900.0, -1900.0}}) {
    INFO("at (" << x << ", " << y << ")");
    CHECK(sim::terrain_height(t, x, y) == 0.0);
    check_agrees(t, x, y);
  }
  // Across the border, the field's last cell and the flat ground beside it.
  check_agrees(t, half_m - 0.05, 0.7);
}

TEST_CASE("a step's levels reach sim::kGroundReach_m (2 km) each way, not 50 m", "[terrain][step]") {
  sim::Terrain spec;
  spec.type = sim::Terrain::Type::kStep;
  spec.step_height_m = 0.05;
  const sim::Terrain t = sim::build_terrain(spec, 1);
  // 200 m is 133 s at 1.5 m/s; the upper level's slab used to end at x = 101 m and y = +-50 m.
  for (const auto& [x, y] : {std::pair{200.0, 0.0}, {20.0, 120.0}, {-150.0, -80.0}, {1900.0, 1900.0}}) {
    INFO("at (" << x << ", " << y << ")");
    check_agrees(t, x, y);
  }
}

TEST_CASE("Terrain::check refuses a height field whose flat disc leaves no grid point free to rise", "[terrain][heightfield][check]") {
  sim::Terrain t = field_spec(0.05);
  CHECK_FALSE(t.check());  // the defaults: a 12 m patch around a 0.6 m disc
  // A 1 m patch of 0.1 m spacing: the grid points off its border lie at most 0.566 m from the
  // start, inside the 0.6 m disc, so every height is 0 and the 5 cm asked for never shows.
  t.size_m = 1.0;
  const std::optional<config::Problem> p = t.check();
  REQUIRE(p);
  CHECK(p->key == "flat_radius_m");
  CHECK_THAT(p->text, Catch::Contains("value 0.6 m") && Catch::Contains("size_m 1") && Catch::Contains("spacing_m 0.1") &&
                          Catch::Contains("amplitude_m 0.05") && Catch::Contains("expected flat_radius_m below 0.565685"));
  // What check() refuses is what the generator makes of it: a flat field.
  const sim::Terrain built = sim::build_terrain(t, 1);
  CHECK(*std::max_element(built.heights_m.begin(), built.heights_m.end()) == 0.0);
  CHECK(*std::min_element(built.heights_m.begin(), built.heights_m.end()) == 0.0);
  // Just inside the reach the field rises, and check() lets it through.
  t.flat_radius_m = 0.5;
  CHECK_FALSE(t.check());
  const sim::Terrain rising = sim::build_terrain(t, 1);
  CHECK(*std::max_element(rising.heights_m.begin(), rising.heights_m.end()) > 0.0);
  // A flat field asked for (amplitude 0), or another type, has nothing to refuse.
  t.flat_radius_m = 0.6;
  t.amplitude_m = 0.0;
  CHECK_FALSE(t.check());
  t.amplitude_m = 0.05;
  t.type = sim::Terrain::Type::kStep;
  CHECK_FALSE(t.check());
}

TEST_CASE("build_terrain fills only a height field's heights; the rest is the terrain as described", "[terrain][heightfield]") {
  sim::Terrain step;
  step.type = sim::Terrain::Type::kStep;
  step.step_x_m = 0.7;
  step.friction = 0.4;
  const sim::Terrain built_step = sim::build_terrain(step, 1);
  CHECK(built_step.heights_m.empty());
  CHECK(built_step.step_x_m == 0.7);
  CHECK(built_step.friction == 0.4);
  const sim::Terrain field = sim::build_terrain(field_spec(0.05), 1);
  CHECK(field.heights_m.size() == static_cast<std::size_t>(field.grid_points()) * field.grid_points());
  CHECK(field.grid_points() == 121);  // 12 m at 0.1 m
}

TEST_CASE("a height field that was not built is refused, not read past its end", "[terrain][heightfield]") {
  const sim::Terrain unbuilt = field_spec(0.05);
  CHECK_THROWS_AS(sim::terrain_height(unbuilt, 0.0, 0.0), std::logic_error);
  sim::PhysicsOptions o;
  o.terrain = unbuilt;
  CHECK_THROWS_AS(sim::PhysicsWorld(ball(), o), std::invalid_argument);
}
