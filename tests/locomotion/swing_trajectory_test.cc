// Swing trajectories and footholds.
#include <catch2/catch.hpp>

#include "controllers/locomotion/swing_trajectory.h"

using namespace quadsim;

TEST_CASE("swing trajectory: ends at rest, apex height, exact derivatives", "[swing-trajectory]") {
  const SwingTrajectory s{Vec3(0.1, -0.1, 0.03), Vec3(0.25, -0.12, 0.05), 0.1, 0.2};
  // Rounding only: the polynomials are evaluated in closed form.
  constexpr double kExact = 1e-12;
  CHECK((s.at(0.0).p - s.p0_W).norm() < kExact);
  CHECK((s.at(0.2).p - s.p1_W).norm() < kExact);
  CHECK(s.at(0.0).v.norm() < kExact);
  CHECK(s.at(0.2).v.norm() < kExact);
  CHECK(s.at(0.0).a.norm() < kExact);
  CHECK(s.at(0.2).a.norm() < kExact);
  // Apex at mid-swing, 0.1 m above the higher end point.
  CHECK(s.at(0.1).p.z() == Approx(0.05 + 0.1).margin(kExact));
  // Central differences of p and v, step 1e-6 s: truncation ~1e-8 relative.
  constexpr double kStep_s = 1e-6;
  constexpr double kFdTolerance = 1e-5;
  for (double t : {0.013, 0.05, 0.1, 0.17, 0.199}) {
    const Vec3 v_fd = (s.at(t + kStep_s).p - s.at(t - kStep_s).p) / (2 * kStep_s);
    const Vec3 a_fd = (s.at(t + kStep_s).v - s.at(t - kStep_s).v) / (2 * kStep_s);
    INFO("t = " << t);
    CHECK((v_fd - s.at(t).v).norm() < kFdTolerance);
    CHECK((a_fd - s.at(t).a).norm() < kFdTolerance * 100);  // a is ~100x larger than v
  }
}

TEST_CASE("Raibert foothold: half a stance ahead plus velocity feedback, clamped", "[foothold]") {
  FootholdParams p;
  p.velocity_gain_s = 0.03;
  p.max_step_m = 0.25;
  const Vec3 nominal(0.2, -0.13, 0.4);
  // At the commanded speed: v T / 2 ahead, on the ground.
  Vec3 f = raibert_foothold(nominal, Vec3(0.5, 0, 0), Vec3(0.5, 0, 0), 0.3, 0.03, p);
  CHECK(f.x() == Approx(0.2 + 0.5 * 0.3 / 2));
  CHECK(f.y() == Approx(-0.13));
  CHECK(f.z() == Approx(0.03));
  // Faster than commanded: step further out, by k (v - v_des).
  f = raibert_foothold(nominal, Vec3(0.7, 0, 0), Vec3(0.5, 0, 0), 0.3, 0.0, p);
  CHECK(f.x() == Approx(0.2 + 0.7 * 0.15 + 0.03 * 0.2));
  // A huge velocity is clamped to the maximum step.
  f = raibert_foothold(nominal, Vec3(10, 0, 0), Vec3(0, 0, 0), 0.3, 0.0, p);
  CHECK((f - nominal).head<2>().norm() == Approx(0.25));
}

TEST_CASE("swing trajectory with a landing speed: lands moving down, goes on down after its end", "[swing-trajectory]") {
  constexpr double kLanding_mps = 0.25;
  const SwingTrajectory s{Vec3(0.1, -0.1, 0.03), Vec3(0.25, -0.12, 0.05), 0.1, 0.2, kLanding_mps};
  const SwingTrajectory rest{s.p0_W, s.p1_W, s.apex_height_m, s.duration_s};
  constexpr double kExact = 1e-12;  // closed-form polynomials: rounding only
  // Lift-off unchanged: at rest at p0.
  CHECK((s.at(0.0).p - s.p0_W).norm() < kExact);
  CHECK(s.at(0.0).v.norm() < kExact);
  CHECK(s.at(0.0).a.norm() < kExact);
  // Touch-down at p1, moving straight down at the landing speed, no acceleration.
  CHECK((s.at(0.2).p - s.p1_W).norm() < kExact);
  CHECK((s.at(0.2).v - Vec3(0, 0, -kLanding_mps)).norm() < kExact);
  CHECK(s.at(0.2).a.norm() < kExact);
  // Past the end: on down at the same speed, continuous with the swing.
  CHECK((s.at(0.23).p - (s.p1_W - Vec3(0, 0, kLanding_mps * 0.03))).norm() < kExact);
  CHECK((s.at(0.23).v - Vec3(0, 0, -kLanding_mps)).norm() < kExact);
  // The landing term only lifts the vertical profile, by 16/81 v_td T at tau = 2/3.
  const double lift_max = 16.0 / 81.0 * kLanding_mps * 0.2;
  CHECK(s.at(0.2 * 2.0 / 3.0).p.z() - rest.at(0.2 * 2.0 / 3.0).p.z() == Approx(lift_max).margin(kExact));
  for (double t : {0.02, 0.07, 0.11, 0.16, 0.19}) {
    INFO("t = " << t);
    CHECK(s.at(t).p.z() >= rest.at(t).p.z());
    CHECK(s.at(t).p.z() - rest.at(t).p.z() <= lift_max + kExact);
    CHECK((s.at(t).p - rest.at(t).p).head<2>().norm() < kExact);  // horizontal unchanged
  }
  // Central differences, as above, across the whole swing.
  constexpr double kStep_s = 1e-6;
  constexpr double kFdTolerance = 1e-5;
  for (double t : {0.013, 0.05, 0.1, 0.17, 0.199, 0.21}) {
    const Vec3 v_fd = (s.at(t + kStep_s).p - s.at(t - kStep_s).p) / (2 * kStep_s);
    const Vec3 a_fd = (s.at(t + kStep_s).v - s.at(t - kStep_s).v) / (2 * kStep_s);
    INFO("t = " << t);
    CHECK((v_fd - s.at(t).v).norm() < kFdTolerance);
    CHECK((a_fd - s.at(t).a).norm() < kFdTolerance * 100);
  }
}
