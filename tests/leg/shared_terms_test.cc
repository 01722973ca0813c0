// The leg model's shared evaluations (issue 25): terms(), joint_rates_and_accelerations()
// and the Laikago's jacobian_and_gravity_torque() give the separate calls' numbers bit
// for bit, and the swing law and the reference evaluate each term once.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "controllers/swing/circle_reference.h"
#include "controllers/swing/swing_controller.h"
#include "tests/leg/leg_fixtures.h"
#include "laikago_figures.h"

namespace quadsim::test {
namespace {

// Random configurations per leg case; enough to cross both knee branches on every leg.
constexpr int kSamples = 50;
// Joint-rate and gravity magnitudes of the samples (rad/s, m/s^2): a brisk swing, tilted gravity.
constexpr double kRate_rps = 5.0;
constexpr double kGravityMagnitude_mps2 = 9.81;

// A leg that counts the calls to its model's terms, delegating to a Laikago leg.
class CountingLeg final : public LegModel {
 public:
  Vec3 foot_position(const Vec3& q) const override { return leg_.foot_position(q); }
  Vec3 hip_pitch_position(const Vec3& q) const override { return leg_.hip_pitch_position(q); }
  Vec3 knee_position(const Vec3& q) const override { return leg_.knee_position(q); }
  Mat3 jacobian(const Vec3& q) const override {
    ++jacobians;
    return leg_.jacobian(q);
  }
  Mat3 jacobian_dot(const Vec3& q, const Vec3& qd) const override {
    ++jacobian_dots;
    return leg_.jacobian_dot(q, qd);
  }
  KneeBranch knee_branch(const Vec3& q) const override { return leg_.knee_branch(q); }
  Vec3 inverse_kinematics(const Vec3& p, KneeBranch b) const override { return leg_.inverse_kinematics(p, b); }
  Mat3 mass_matrix(const Vec3& q) const override {
    ++mass_matrices;
    return leg_.mass_matrix(q);
  }
  Mat3 coriolis(const Vec3& q, const Vec3& qd) const override {
    ++coriolis_matrices;
    return leg_.coriolis(q, qd);
  }
  Vec3 gravity_torque(const Vec3& q, const Vec3& g) const override { return leg_.gravity_torque(q, g); }
  double potential_energy(const Vec3& q, const Vec3& g) const override { return leg_.potential_energy(q, g); }

  mutable int jacobians = 0, jacobian_dots = 0, mass_matrices = 0, coriolis_matrices = 0;

 private:
  ChainLeg leg_{laikago_leg_params(Leg::FL)};
};

bool same(const Mat3& a, const Mat3& b) { return (a.array() == b.array()).all(); }
bool same(const Vec3& a, const Vec3& b) { return (a.array() == b.array()).all(); }

}  // namespace

// C q' from terms() against dynamics()'s C times q': the Laikago's Newton-Euler C q'
// sums the same terms in another order, so its rounding is that of a few products
// of 3x3 terms (N m, relative to the largest term of the product).
constexpr double kCoriolisTorqueRelTol = 1e-13;

TEST_CASE("leg: terms() equals dynamics(), jacobian() and jacobian_dot() bit for bit, C q' to rounding",
          "[leg][terms]") {
  std::mt19937 rng(25);
  for (const LegCase& c : all_leg_cases()) {
    for (int n = 0; n < kSamples; ++n) {
      const Vec3 q = random_configuration(rng, c);
      const Vec3 qd = random_vector(rng, kRate_rps);
      const Vec3 g = kGravityMagnitude_mps2 * random_vector(rng, 1.0).normalized();
      INFO(c.name << " q " << q.transpose() << " qd " << qd.transpose());
      const LegTerms t = c.model->terms(q, qd, g);
      const LegDynamics d = c.model->dynamics(q, qd, g);
      CHECK(same(t.M, d.M));
      CHECK(same(t.G, d.G));
      const Vec3 C_qd = d.C * qd;
      const double scale = (d.C.cwiseAbs() * qd.cwiseAbs()).maxCoeff();
      INFO("C q' " << C_qd.transpose() << " terms " << t.C_qd.transpose());
      CHECK((t.C_qd - C_qd).cwiseAbs().maxCoeff() <= kCoriolisTorqueRelTol * scale);
      CHECK(same(t.J, c.model->jacobian(q)));
      CHECK(same(t.J_dot, c.model->jacobian_dot(q, qd)));
    }
  }
}

TEST_CASE("leg: joint_rates_and_accelerations equals the two separate solves bit for bit", "[leg][terms]") {
  std::mt19937 rng(26);
  for (const LegCase& c : all_leg_cases()) {
    for (int n = 0; n < kSamples; ++n) {
      const Vec3 q = random_configuration(rng, c);
      const Vec3 v = random_vector(rng, 1.0);
      const Vec3 a = random_vector(rng, 20.0);
      INFO(c.name << " q " << q.transpose());
      const JointRates r = c.model->joint_rates_and_accelerations(q, v, a);
      const Vec3 qd = c.model->joint_rates_from_foot_velocity(q, v);
      CHECK(same(r.qd, qd));
      CHECK(same(r.qdd, c.model->joint_accelerations(q, qd, a)));
    }
  }
  // At full stretch J is singular: the same error as the separate calls.
  const ThesisLeg leg;
  CHECK_THROWS_AS(leg.joint_rates_and_accelerations(Vec3::Zero(), Vec3::UnitX(), Vec3::Zero()), std::domain_error);
}

TEST_CASE("leg: a chain leg's joint_rates_and_accelerations (frames once) equals LegModel's bit for bit",
          "[leg][terms]") {
  std::mt19937 rng(28);
  for (Leg which : kAllLegs) {
    const ChainLeg leg(laikago_leg_params(which));
    for (int n = 0; n < kSamples; ++n) {
      const Vec3 q = random_vector(rng, 1.0);
      const Vec3 v = random_vector(rng, 1.0);
      const Vec3 a = random_vector(rng, 20.0);
      INFO(name(which) << " q " << q.transpose());
      const JointRates shared = leg.joint_rates_and_accelerations(q, v, a);
      const JointRates generic = leg.LegModel::joint_rates_and_accelerations(q, v, a);
      CHECK(same(shared.qd, generic.qd));
      CHECK(same(shared.qdd, generic.qdd));
    }
  }
  // At full stretch (calf in line with the thigh) J is singular: the same error as LegModel's.
  const LegChainParams p = laikago_leg_params(Leg::FR);
  const ChainLeg leg(p);
  const double thigh_angle = std::atan2(p.p_pitch_to_knee.z(), p.p_pitch_to_knee.x());
  const double calf_angle = std::atan2(p.p_knee_to_toe.z(), p.p_knee_to_toe.x());
  const Vec3 stretched(0.0, 0.0, p.knee_axis_sign * (calf_angle - thigh_angle));
  CHECK_THROWS_AS(leg.LegModel::joint_rates_and_accelerations(stretched, Vec3::UnitX(), Vec3::Zero()), std::domain_error);
  CHECK_THROWS_AS(leg.joint_rates_and_accelerations(stretched, Vec3::UnitX(), Vec3::Zero()), std::domain_error);
}

TEST_CASE("leg: factor_leg_jacobian throws exactly where Eigen's rcond estimate is at most 1e-9", "[leg][terms]") {
  // J = U diag(1, s2, s3) V^T with random rotations and s3 from 1e-14 to 1:
  // singular, near the threshold, and well conditioned.
  constexpr double kMinJacobianRcond = 1e-9;  // leg_model.cc's threshold
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> log_sigma(-14.0, 0.0);
  const auto rotation = [&rng] {
    return Eigen::Quaterniond(Eigen::Vector4d(random_vector(rng, 1.0).x(), random_vector(rng, 1.0).x(),
                                              random_vector(rng, 1.0).x(), random_vector(rng, 1.0).x()).normalized())
        .toRotationMatrix();
  };
  int thrown = 0, near_threshold = 0;
  for (int n = 0; n < 20000; ++n) {
    const double s3 = std::pow(10.0, log_sigma(rng)), s2 = std::max(s3, std::pow(10.0, 0.5 * log_sigma(rng)));
    const Mat3 J = 0.3 * rotation() * Vec3(1.0, s2, s3).asDiagonal() * rotation().transpose();
    const double estimate = Eigen::PartialPivLU<Mat3>(J).rcond();
    const bool singular = !(estimate > kMinJacobianRcond);
    near_threshold += estimate > 0.1 * kMinJacobianRcond && estimate < 1e4 * kMinJacobianRcond;
    bool threw = false;
    try {
      const Eigen::PartialPivLU<Mat3> lu = factor_leg_jacobian(J, Vec3::Zero());
      CHECK((lu.matrixLU().array() == Eigen::PartialPivLU<Mat3>(J).matrixLU().array()).all());
    } catch (const std::domain_error&) {
      threw = true;
    }
    INFO("J\n" << J << "\nrcond estimate " << estimate);
    CHECK(threw == singular);
    thrown += threw;
  }
  CHECK(thrown > 0);
  CHECK(near_threshold > 0);
}

TEST_CASE("leg: the Laikago's jacobian_and_gravity_torque equals jacobian() and gravity_torque() bit for bit",
          "[leg][terms]") {
  std::mt19937 rng(27);
  for (Leg which : kAllLegs) {
    const ChainLeg leg(laikago_leg_params(which));
    for (int n = 0; n < kSamples; ++n) {
      const Vec3 q = random_vector(rng, 1.0);
      const Vec3 g = kGravityMagnitude_mps2 * random_vector(rng, 1.0).normalized();
      Vec3 G;
      const Mat3 J = leg.jacobian_and_gravity_torque(q, g, &G);
      CHECK(same(J, leg.jacobian(q)));
      CHECK(same(G, leg.gravity_torque(q, g)));
    }
  }
}

TEST_CASE("leg: the swing reference and the proposed law evaluate each term of the leg once", "[leg][terms]") {
  const CountingLeg leg;
  const swing::FootReference foot{leg.foot_position(Vec3(0.1, 0.6, -1.2)), Vec3(0.2, 0.0, -0.1), Vec3(1.0, 0.0, 2.0)};
  const swing::SwingReference ref = swing::reference_from_foot(leg, foot, KneeBranch::kBackward);
  // Before issue 25: two Jacobians (one per solve) and two factorisations.
  CHECK(leg.jacobians == 1);
  CHECK(leg.jacobian_dots == 1);
  leg.jacobians = leg.jacobian_dots = 0;
  swing::SwingInput in;
  in.q = ref.joint.q + Vec3(0.01, -0.02, 0.03);
  in.qd = Vec3(0.5, -1.0, 2.0);
  in.ref = ref;
  const swing::SwingTorque out = swing::proposed_swing_torque(leg, in, swing::ProposedGains{});
  CHECK(out.tau.allFinite());
  // Before issue 25: M twice (the feed-forward's and the feedback's).
  CHECK(leg.mass_matrices == 1);
  CHECK(leg.coriolis_matrices == 1);
  CHECK(leg.jacobians == 1);
  CHECK(leg.jacobian_dots == 1);
}

}  // namespace quadsim::test
