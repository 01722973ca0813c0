// The circle reference and the joint reference from the IK: exact values and
// derivatives against finite differences, for the thesis leg and every Laikago leg.
#include <catch2/catch.hpp>

#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "controllers/leg/chain_leg.h"
#include "controllers/leg/thesis_leg.h"
#include "controllers/swing/circle_reference.h"
#include "laikago_figures.h"

using namespace quadsim;
using namespace quadsim::swing;

namespace {

// FK(IK(p)) of the closed forms: rounding of a few trigonometric evaluations.
constexpr double kFkTol_m = 1e-12;
// Circle values are a handful of flops on O(1) numbers.
constexpr double kCircleTol = 1e-12;
// Central differences with h = 1e-5 s: truncation h^2 |f'''| / 6 ~ 1e-8, rounding 1e-16 / h ~ 1e-11.
constexpr double kStep1_s = 1e-5;
constexpr double kFirstDiffTol = 1e-7;
// Second central difference with h = 1e-4 s: truncation h^2 |f''''| / 12 < 1e-5 for
// |f''''| < 1e4 rad/s^4 (0.5 s circles), rounding 4e-16 / h^2 ~ 4e-8.
constexpr double kStep2_s = 1e-4;
constexpr double kSecondDiffTol = 1e-4;

struct Case {
  std::string name;
  std::unique_ptr<const LegModel> model;
  CircleParams circle;
  KneeBranch branch;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  // The swing_leg configs' nominal circle.
  out.push_back({"thesis leg", std::make_unique<ThesisLeg>(thesis_leg_params_isotropic()), CircleParams{},
                 KneeBranch::kBackward});
  for (Leg leg : kAllLegs) {
    auto model = std::make_unique<ChainLeg>(laikago_leg_params(leg));
    // Around the standing foot position, 4 cm radius, 0.5 s.
    const CircleParams circle{model->foot_position(Vec3(0.0, 0.07, -0.59)), 0.04, 0.5, 0.3};
    out.push_back({"Laikago " + std::string(name(leg)), std::move(model), circle, KneeBranch::kBackward});
  }
  return out;
}

}  // namespace

TEST_CASE("swing: the circle's position, velocity and acceleration are exact", "[swing][reference]") {
  const CircleParams c{Vec3(0.01, 0.0, -0.4), 0.025, 1.0, -std::numbers::pi / 2.0};
  for (double t = 0.0; t < 2.0; t += 0.0625) {
    const FootReference f = circle_foot_reference(c, t);
    INFO("t = " << t);
    CHECK((f.p_0 - c.centre_0).norm() == Approx(c.radius_m).margin(kCircleTol));
    CHECK(f.p_0.y() == 0.0);
    const Vec3 v_fd =
        (circle_foot_reference(c, t + kStep1_s).p_0 - circle_foot_reference(c, t - kStep1_s).p_0) / (2 * kStep1_s);
    const Vec3 a_fd =
        (circle_foot_reference(c, t + kStep1_s).v_0 - circle_foot_reference(c, t - kStep1_s).v_0) / (2 * kStep1_s);
    CHECK((f.v_0 - v_fd).norm() < kFirstDiffTol);
    CHECK((f.a_0 - a_fd).norm() < kFirstDiffTol);
  }
  // Starts at the bottom, moving backward (clockwise seen from -y: forward along the top).
  const FootReference f0 = circle_foot_reference(c, 0.0);
  CHECK((f0.p_0 - (c.centre_0 - Vec3(0, 0, c.radius_m))).norm() < kCircleTol);
  CHECK(f0.v_0.x() < 0.0);
  CHECK(circle_foot_reference(c, 0.5).v_0.x() > 0.0);
}

TEST_CASE("swing: q_ref, q'_ref, q''_ref are the IK and its exact derivatives, for every leg", "[swing][reference]") {
  for (const Case& k : cases()) {
    INFO(k.name);
    const LegModel& m = *k.model;
    auto ik = [&](double t) { return m.inverse_kinematics(circle_foot_reference(k.circle, t).p_0, k.branch); };
    double worst_fk = 0.0, worst_qd = 0.0, worst_qdd = 0.0;
    for (int i = 0; i < 64; ++i) {
      const double t = k.circle.period_s * i / 64.0;
      const SwingReference r = circle_reference(m, k.circle, k.branch, t);
      worst_fk = std::max(worst_fk, (m.foot_position(r.joint.q) - r.foot.p_0).norm());
      const Vec3 qd_fd = (ik(t + kStep1_s) - ik(t - kStep1_s)) / (2 * kStep1_s);
      const Vec3 qdd_fd = (ik(t + kStep2_s) - 2.0 * ik(t) + ik(t - kStep2_s)) / (kStep2_s * kStep2_s);
      worst_qd = std::max(worst_qd, (r.joint.qd - qd_fd).cwiseAbs().maxCoeff());
      worst_qdd = std::max(worst_qdd, (r.joint.qdd - qdd_fd).cwiseAbs().maxCoeff());
      CHECK(m.knee_branch(r.joint.q) == k.branch);
    }
    INFO("worst FK " << worst_fk << " m, q' " << worst_qd << " rad/s, q'' " << worst_qdd << " rad/s^2");
    CHECK(worst_fk < kFkTol_m);
    CHECK(worst_qd < kFirstDiffTol);
    CHECK(worst_qdd < kSecondDiffTol);
  }
}

TEST_CASE("swing: the thesis circle keeps the abduction at zero and the knee bent", "[swing][reference]") {
  const ThesisLeg leg(thesis_leg_params_isotropic());
  const SwingReference r0 = circle_reference(leg, CircleParams{}, KneeBranch::kBackward, 0.0);
  // Knee bend of the nominal centre, far from the straight knee (q3 = 0) and the folded one (q3 = pi).
  constexpr double kMinKneeBend_rad = 1.0;
  for (int i = 0; i < 32; ++i) {
    const SwingReference r = circle_reference(leg, CircleParams{}, KneeBranch::kBackward, i / 32.0);
    CHECK(r.joint.q.x() == Approx(0.0).margin(kFkTol_m));
    CHECK(r.joint.qd.x() == Approx(0.0).margin(kFkTol_m));
    CHECK(r.joint.q.z() > kMinKneeBend_rad);
  }
  CHECK(r0.joint.q.y() < 0.0);
}

TEST_CASE("swing: a bad circle is rejected", "[swing][reference]") {
  CHECK_THROWS_AS(check_circle({Vec3(0, 0, -0.4), -0.01, 1.0, 0.0}), std::invalid_argument);
  CHECK_THROWS_AS(check_circle({Vec3(0, 0, -0.4), 0.01, 0.0, 0.0}), std::invalid_argument);
  const ThesisLeg leg(thesis_leg_params_isotropic());
  CHECK_THROWS_AS(circle_reference(leg, {Vec3(0, 0, -0.6), 0.025, 1.0, 0.0}, KneeBranch::kBackward, 0.0),
                  UnreachableError);
}
