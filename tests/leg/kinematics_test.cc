// Kinematics of every leg: FK/IK round trip, knee branches, Jacobian and J'.
#include <catch2/catch.hpp>

#include <cmath>

#include "tests/leg/leg_fixtures.h"
#include "laikago_figures.h"

namespace quadsim::test {
namespace {

// FK(IK(p)) is exact up to the rounding of a few trig calls on lengths < 1 m.
constexpr double kRoundTripTol_m = 1e-12;
// Finite-difference step for first derivatives: truncation h^2 ~ 1e-12, rounding eps/h ~ 1e-10.
constexpr double kFdStep = 1e-6;
// What central differences with kFdStep resolve on O(1) quantities.
constexpr double kFdTol = 1e-8;
// Closed-form and general-chain formulas differ only by rounding.
constexpr double kSameFormulaTol = 1e-14;
// Exact-inverse checks (J^-1 (J x) = x) lose a condition number's worth of digits.
constexpr double kSolveTol = 1e-9;
// Grid points per joint for the workspace sweep (9^3 per branch per leg keeps the suite fast).
constexpr int kGridPoints = 9;

double grid_value(Range r, int i) { return r.lo + (r.hi - r.lo) * i / (kGridPoints - 1); }

// ((foot - hip pitch) x (knee - hip pitch)) . n > 0 on kBackward, n = body y carried by the abduction.
bool knee_trails(const LegModel& leg, const Vec3& q, const Vec3& lateral_0) {
  const Vec3 pitch = leg.hip_pitch_position(q);
  return (leg.foot_position(q) - pitch).cross(leg.knee_position(q) - pitch).dot(lateral_0) > 0.0;
}

// The sagittal-plane normal: body y turned by the geometric abduction angle, which is
// +q1 about +x for the thesis leg and the Laikago's left legs, -q1 for its right legs.
Vec3 lateral_axis(const LegCase& c, const Vec3& q) {
  double sign = 1.0;
  if (const auto* laikago = dynamic_cast<const ChainLeg*>(c.model.get()))
    sign = laikago->params().abduction_axis_sign;
  return Vec3(0.0, std::cos(sign * q[0]), std::sin(sign * q[0]));
}

TEST_CASE("leg: FK(IK(p)) = p over the reachable workspace for both knee branches", "[leg][kinematics]") {
  for (const LegCase& c : all_leg_cases()) {
    for (KneeBranch branch : {KneeBranch::kBackward, KneeBranch::kForward}) {
      const Range q3 = branch == KneeBranch::kBackward ? c.q3_backward : c.q3_forward;
      double worst_m = 0.0;
      for (int i = 0; i < kGridPoints; ++i)
        for (int j = 0; j < kGridPoints; ++j)
          for (int k = 0; k < kGridPoints; ++k) {
            const Vec3 q_grid(grid_value(c.q1, i), grid_value(c.q2, j), grid_value(q3, k));
            const Vec3 p = c.model->foot_position(q_grid);
            const Vec3 q = c.model->inverse_kinematics(p, branch);
            worst_m = std::max(worst_m, (c.model->foot_position(q) - p).norm());
            INFO(c.name << " q_grid " << q_grid.transpose() << " -> q " << q.transpose());
            REQUIRE(c.model->knee_branch(q) == branch);
            REQUIRE(knee_trails(*c.model, q, lateral_axis(c, q)) == (branch == KneeBranch::kBackward));
          }
      INFO(c.name << " worst FK(IK(p)) error " << worst_m << " m");
      CHECK(worst_m < kRoundTripTol_m);
    }
  }
}

TEST_CASE("leg: IK on a Cartesian grid either solves exactly or reports the target out of reach", "[leg][kinematics]") {
  constexpr double kHalfWidth_m = 0.5;  // covers every leg's reach (thesis 0.48 m, Laikago 0.47 m)
  constexpr int kCartesianPoints = 15;
  for (const LegCase& c : all_leg_cases()) {
    int solved = 0, unreachable = 0;
    for (int i = 0; i < kCartesianPoints; ++i)
      for (int j = 0; j < kCartesianPoints; ++j)
        for (int k = 0; k < kCartesianPoints; ++k) {
          const auto coord = [](int n) { return -kHalfWidth_m + 2.0 * kHalfWidth_m * n / (kCartesianPoints - 1); };
          const Vec3 p(coord(i), coord(j), coord(k));
          for (KneeBranch branch : {KneeBranch::kBackward, KneeBranch::kForward}) {
            try {
              const Vec3 q = c.model->inverse_kinematics(p, branch);
              INFO(c.name << " p " << p.transpose());
              REQUIRE((c.model->foot_position(q) - p).norm() < kRoundTripTol_m);
              ++solved;
            } catch (const UnreachableError&) {
              ++unreachable;
            }
          }
        }
    INFO(c.name);
    CHECK(solved > 0);
    CHECK(unreachable > 0);
  }
}

TEST_CASE("leg: IK throws UnreachableError naming the target and the reach", "[leg][kinematics]") {
  for (const LegCase& c : all_leg_cases()) {
    INFO(c.name);
    for (KneeBranch branch : {KneeBranch::kBackward, KneeBranch::kForward}) {
      const Vec3 too_far(0.1, 0.05, -0.9);
      try {
        c.model->inverse_kinematics(too_far, branch);
        FAIL("no UnreachableError for a target 0.9 m away");
      } catch (const UnreachableError& e) {
        const std::string what = e.what();
        CHECK_THAT(what, Catch::Contains("out of reach"));
        CHECK_THAT(what, Catch::Contains("-0.9"));
        CHECK_THAT(what, Catch::Contains("reach is ["));
      }
    }
  }
  // The Laikago foot cannot come closer to the abduction axis than its lateral offset.
  for (Leg leg : kAllLegs) {
    const ChainLeg model(laikago_leg_params(leg));
    CHECK_THROWS_AS(model.inverse_kinematics(Vec3(0.0, 0.0, -0.02), KneeBranch::kBackward), UnreachableError);
  }
}

TEST_CASE("leg: Jacobian and its time derivative match central finite differences", "[leg][kinematics]") {
  std::mt19937 rng(3);
  constexpr int kSamples = 50;
  for (const LegCase& c : all_leg_cases()) {
    for (int n = 0; n < kSamples; ++n) {
      const Vec3 q = random_configuration(rng, c);
      const Vec3 qd = random_vector(rng, 3.0);
      const Mat3 J_fd = central_difference_jacobian([&](const Vec3& x) { return c.model->foot_position(x); }, q, kFdStep);
      const Mat3 Jd_fd = (c.model->jacobian(q + kFdStep * qd) - c.model->jacobian(q - kFdStep * qd)) / (2.0 * kFdStep);
      INFO(c.name << " q " << q.transpose() << " qd " << qd.transpose());
      REQUIRE((c.model->jacobian(q) - J_fd).cwiseAbs().maxCoeff() < kFdTol);
      REQUIRE((c.model->jacobian_dot(q, qd) - Jd_fd).cwiseAbs().maxCoeff() < kFdTol);
    }
  }
}

TEST_CASE("leg: IK reference derivatives: q' = J^-1 v and q'' = J^-1 (a - J' q')", "[leg][kinematics]") {
  std::mt19937 rng(4);
  for (const LegCase& c : all_leg_cases()) {
    for (int n = 0; n < 20; ++n) {
      const Vec3 q = random_configuration(rng, c);
      const Vec3 qd = random_vector(rng, 3.0);
      const Vec3 qdd = random_vector(rng, 20.0);
      const Vec3 v = c.model->jacobian(q) * qd;
      const Vec3 a = c.model->jacobian(q) * qdd + c.model->jacobian_dot(q, qd) * qd;
      INFO(c.name << " q " << q.transpose());
      REQUIRE((c.model->joint_rates_from_foot_velocity(q, v) - qd).norm() < kSolveTol * qd.norm());
      REQUIRE((c.model->joint_accelerations(q, qd, a) - qdd).norm() < kSolveTol * qdd.norm());
    }
  }
  // Along a foot circle, the analytic rates equal the differentiated IK solution.
  const ThesisLeg leg;
  const Vec3 centre = leg.foot_position(Vec3(0.0, 0.3, 0.8));
  constexpr double kRadius_m = 0.025, kOmega_rps = 2.0 * std::numbers::pi;
  const auto p_of = [&](double t) { return Vec3(centre + kRadius_m * Vec3(std::cos(kOmega_rps * t), 0.0, std::sin(kOmega_rps * t))); };
  const auto v_of = [&](double t) { return Vec3(kRadius_m * kOmega_rps * Vec3(-std::sin(kOmega_rps * t), 0.0, std::cos(kOmega_rps * t))); };
  const auto q_of = [&](double t) { return leg.inverse_kinematics(p_of(t), KneeBranch::kBackward); };
  for (double t = 0.0; t < 1.0; t += 0.1) {
    const Vec3 qd_fd = (q_of(t + kFdStep) - q_of(t - kFdStep)) / (2.0 * kFdStep);
    CHECK((leg.joint_rates_from_foot_velocity(q_of(t), v_of(t)) - qd_fd).norm() < kFdTol);
  }
  CHECK_THROWS_AS(leg.joint_rates_from_foot_velocity(Vec3::Zero(), Vec3::UnitX()), std::domain_error);
}

TEST_CASE("leg: Thesis closed forms equal the general rigid chain", "[leg][kinematics]") {
  std::mt19937 rng(5);
  const ThesisLeg leg;
  for (int n = 0; n < 50; ++n) {
    const Vec3 q = random_vector(rng, 3.0);
    const Vec3 qd = random_vector(rng, 3.0);
    const ChainFrames f = chain_frames(leg.chain(), q);
    CHECK((leg.foot_position(q) - f.foot).norm() < kSameFormulaTol);
    CHECK((leg.hip_pitch_position(q) - f.o[1]).norm() < kSameFormulaTol);
    CHECK((leg.knee_position(q) - f.o[2]).norm() < kSameFormulaTol);
    CHECK((leg.jacobian(q) - chain_foot_jacobian(f)).cwiseAbs().maxCoeff() < kSameFormulaTol);
    CHECK((leg.jacobian_dot(q, qd) - chain_foot_jacobian_dot(f, qd)).cwiseAbs().maxCoeff() < kSameFormulaTol);
  }
}

TEST_CASE("leg: Laikago geometry: zero pose, outward abduction, mirrored legs", "[leg][kinematics]") {
  // At q = 0: hip-pitch offset, then the knee offset, then the toe, all in body axes.
  const ChainLeg fr(laikago_leg_params(Leg::FR));
  const Vec3 expected_fr(-0.1422 - 0.022, -0.053565 + 0.02069, -0.20833 - 0.25);
  CHECK((fr.foot_position(Vec3::Zero()) - expected_fr).norm() < kSameFormulaTol);
  CHECK((fr.params().p_BH - Vec3(0.199095, -0.0817145, -0.03)).norm() == 0.0);
  CHECK((ChainLeg(laikago_leg_params(Leg::RL)).params().p_BH - Vec3(-0.238195, 0.0817145, -0.03)).norm() == 0.0);

  for (Leg leg : kAllLegs) {
    const ChainLeg model(laikago_leg_params(leg));
    const double outward = side_sign(leg);
    INFO(name(leg));
    CHECK(outward * (model.foot_position(Vec3(0.2, 0.0, -1.0)).y() - model.foot_position(Vec3(0.0, 0.0, -1.0)).y()) > 0.0);
    // Positive hip pitch swings the foot backward.
    CHECK(model.foot_position(Vec3(0.0, 0.2, -1.0)).x() < model.foot_position(Vec3(0.0, 0.0, -1.0)).x());
    CHECK(model.knee_branch(Vec3(0.0, 0.07, -0.59)) == KneeBranch::kBackward);  // standing pose
  }

  // With the per-side numbers made equal, the left legs are exact mirror images (y -> -y).
  std::mt19937 rng(6);
  for (Leg right : {Leg::FR, Leg::RR}) {
    const Leg left = right == Leg::FR ? Leg::FL : Leg::RL;
    LegChainParams p_left = laikago_leg_params(left);
    const LegChainParams p_right = laikago_leg_params(right);
    p_left.p_hip_to_pitch.y() = -p_right.p_hip_to_pitch.y();
    p_left.upper_leg.inertia = p_right.upper_leg.inertia;
    const ChainLeg model_left(p_left), model_right(p_right);
    const Mat3 mirror = Vec3(1.0, -1.0, 1.0).asDiagonal();
    for (int n = 0; n < 20; ++n) {
      const Vec3 q = random_vector(rng, 2.0);
      CHECK((model_left.foot_position(q) - mirror * model_right.foot_position(q)).norm() < kSameFormulaTol);
      CHECK((model_left.mass_matrix(q) - model_right.mass_matrix(q)).cwiseAbs().maxCoeff() < kSameFormulaTol);
    }
  }
}

TEST_CASE("leg: Invalid leg parameters are rejected with the field and value", "[leg][kinematics]") {
  LegChainParams p = laikago_leg_params(Leg::FL);
  p.knee_axis_sign = 0.5;
  CHECK_THROWS_WITH(ChainLeg(p), Catch::Contains("knee_axis_sign = 0.5"));
  p = laikago_leg_params(Leg::FL);
  p.upper_leg.mass = -1.0;
  CHECK_THROWS_WITH(ChainLeg(p), Catch::Contains("upper_leg.mass = -1"));
  ThesisLegParams t;
  t.L2 = 0.0;
  CHECK_THROWS_WITH(ThesisLeg(t), Catch::Contains("L2 = 0"));
}

}  // namespace
}  // namespace quadsim::test
