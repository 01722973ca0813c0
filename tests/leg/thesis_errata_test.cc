// Each misprint of the thesis that touches the leg model, caught by a test
// (docs/design/legs.md and ../shared/seed/ERRATA.md), and the appendix model checked
// against the general rigid-body formulation.
#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>

#include "tests/leg/leg_fixtures.h"

namespace quadsim::test {
namespace {

// The appendix formulas and the general chain are different sums of the same
// terms (entries up to ~1 in SI units): they agree to rounding.
constexpr double kSameModelTol = 1e-14;
// Finite-difference step and what it resolves (see kinematics_test.cc).
constexpr double kFdStep = 1e-6;
constexpr double kFdTol = 1e-8;
// A misprint must show up far above the finite-difference noise.
constexpr double kMisprintMin = 1e-3;
// FK(IK(p)) and IK(FK(q)) are exact up to the rounding of a few trig calls.
constexpr double kRoundTripTol = 1e-12;

Vec3 probe_configuration() { return {0.4, 0.7, 0.9}; }

TEST_CASE("leg: ERRATA 1: eq. 2.12 entry (2,2) is 0, not 1", "[leg][errata]") {
  const ThesisLegParams p;
  const ThesisLeg leg(p);
  std::mt19937 rng(21);
  for (int n = 0; n < 20; ++n) {
    const Vec3 q = random_vector(rng, 2.0);
    const Eigen::Matrix4d T = thesis::eq_2_15_transform(p, q, 0.0);
    const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
    const double c23 = std::cos(q[1] + q[2]), s23 = std::sin(q[1] + q[2]);
    Mat3 R_eq_2_16;
    R_eq_2_16 << s23, c23, 0.0, c23 * s1, -s23 * s1, -c1, -c23 * c1, s23 * c1, -s1;
    CHECK((T.block<3, 1>(0, 3) - leg.foot_position(q)).norm() < kSameModelTol);
    CHECK((T.block<3, 3>(0, 0) - R_eq_2_16).cwiseAbs().maxCoeff() < kSameModelTol);
  }
  // As printed, A12 is not a rigid transform and the chain misses eq. 2.16.
  const Vec3 q = probe_configuration();
  const Eigen::Matrix4d T_printed = thesis::eq_2_15_transform(p, q, 1.0);
  const Mat3 R = T_printed.block<3, 3>(0, 0);
  CHECK((R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff() > kMisprintMin);
  CHECK((T_printed.block<3, 1>(0, 3) - leg.foot_position(q)).norm() > kMisprintMin);
}

TEST_CASE("leg: ERRATA 2: eq. 2.19 entry (3,2) is c1 (L2 s2 + L3 s23)", "[leg][errata]") {
  const ThesisLegParams p;
  const ThesisLeg leg(p);
  std::mt19937 rng(22);
  for (int n = 0; n < 20; ++n) {
    const Vec3 q = random_vector(rng, 2.0);
    const Mat3 J_fd = central_difference_jacobian([&](const Vec3& x) { return leg.foot_position(x); }, q, kFdStep);
    CHECK((thesis::eq_2_19_jacobian(p, q) - J_fd).cwiseAbs().maxCoeff() < kFdTol);
    CHECK((thesis::eq_2_19_jacobian(p, q) - leg.jacobian(q)).cwiseAbs().maxCoeff() < kSameModelTol);
  }
  const Vec3 q = probe_configuration();
  const double printed_32 = p.L2 * std::cos(q[0]) * std::sin(q[1]) - p.L3 * std::cos(q[0]) * std::sin(q[1] + q[2]);
  const Mat3 J_fd = central_difference_jacobian([&](const Vec3& x) { return leg.foot_position(x); }, q, kFdStep);
  CHECK(std::abs(printed_32 - J_fd(2, 1)) > kMisprintMin);
}

TEST_CASE("leg: ERRATA 6: eq. 2.17 does not invert eq. 2.16; our closed form does", "[leg][errata]") {
  const ThesisLegParams p;
  const ThesisLeg leg(p);
  const double L1 = p.L1, L2 = p.L2, L3 = p.L3;
  const Vec3 q_true = probe_configuration();
  const Vec3 P = leg.foot_position(q_true);
  // Eq. 2.17 with the body offsets L = W = H_B = 0 (the hip at frame 0).
  const double t1 = std::atan(P.y() / P.z());
  const double d2 = P.x() * P.x() + std::pow(P.y() - L1 * std::sin(t1), 2) + std::pow(P.z() + L1 * std::sin(t1), 2);
  const double xi = std::acos((L2 * L2 + d2 - L3 * L3) / (2.0 * L2 * std::sqrt(d2)));
  const double t2 = -xi + std::atan(P.x() / std::sqrt(P.y() * P.y() + P.z() * P.z() - L1 * L1));
  const double t3 = (L2 + L3) / L3 * xi;
  // Here xi's cosine argument exceeds 1 (NaN): the formula is not even defined at this reachable target.
  const double eq_2_17_error = (leg.foot_position(Vec3(t1, t2, t3)) - P).norm();
  CHECK_FALSE(eq_2_17_error <= kMisprintMin);
  CHECK((leg.foot_position(leg.inverse_kinematics(P, KneeBranch::kBackward)) - P).norm() < kSameModelTol);
  CHECK((leg.inverse_kinematics(P, KneeBranch::kBackward) - q_true).norm() < kRoundTripTol);
}

TEST_CASE("leg: Appendices D, E, F equal the exact rigid-body model for isotropic inertia (ERRATA 7)", "[leg][errata]") {
  const ThesisLegParams p = thesis_leg_params_isotropic();
  const ThesisLeg appendix(thesis_leg_params_isotropic(ThesisDynamicsModel::kAppendix));
  const ChainGeometry& chain = appendix.chain();
  std::mt19937 rng(23);
  for (int n = 0; n < 100; ++n) {
    const Vec3 q = random_vector(rng, std::numbers::pi);
    const Vec3 qd = random_vector(rng, 5.0);
    const ChainFrames f = chain_frames(chain, q);
    INFO("q " << q.transpose() << " qd " << qd.transpose());
    REQUIRE((thesis::appendix_d_mass_matrix(p, q) - chain_mass_matrix(chain, f)).cwiseAbs().maxCoeff() < kSameModelTol);
    REQUIRE((thesis::appendix_e_coriolis(p, q, qd) -
             christoffel_coriolis(chain_mass_matrix_derivatives(chain, f), qd)).cwiseAbs().maxCoeff() < kSameModelTol);
    REQUIRE((thesis::appendix_f_gravity(p, q, kGravity) - chain_gravity_torque(chain, f, kThesisGravity_0))
                .cwiseAbs().maxCoeff() < kSameModelTol);
    REQUIRE((appendix.gravity_torque(q, kThesisGravity_0) - thesis::appendix_f_gravity(p, q, kGravity))
                .cwiseAbs().maxCoeff() < kSameModelTol);
    REQUIRE(std::abs(thesis::appendix_c_potential(p, q, kGravity) -
                     chain_potential_energy(chain, f, kThesisGravity_0)) < kSameModelTol);
  }
}

TEST_CASE("leg: Appendix C prints U1 with the wrong sign: only -L1 g m1 c1 / 2 has Appendix F's gradient", "[leg][errata]") {
  const ThesisLegParams p;
  const Vec3 q = probe_configuration();
  const auto U_printed = [&](const Vec3& x) {
    return thesis::appendix_c_potential(p, x, kGravity) + p.L1 * kGravity * p.m1 * std::cos(x[0]);  // flip U1
  };
  const Vec3 dq = kFdStep * Vec3::UnitX();
  const double dU1_corrected =
      (thesis::appendix_c_potential(p, q + dq, kGravity) - thesis::appendix_c_potential(p, q - dq, kGravity)) / (2 * kFdStep);
  const double dU1_printed = (U_printed(q + dq) - U_printed(q - dq)) / (2 * kFdStep);
  const double G1 = thesis::appendix_f_gravity(p, q, kGravity)[0];
  CHECK(std::abs(dU1_corrected - G1) < kFdTol);
  CHECK(std::abs(dU1_printed - G1) > kMisprintMin);
}

TEST_CASE("leg: ERRATA 7: with rod inertia, T_exact - T_appendix has the stated closed form", "[leg][errata]") {
  // The closed form -q1'^2 (L2^2 m2 s2^2 + L3^2 m3 (s2^2 + 2 s2 s3 c23 + s3^2)) / 24 is right:
  // s2^2 + 2 s2 s3 c23 + s3^2 = s23^2, the rod's missing spin about its own axis, q1' s23.
  const ThesisLeg exact(thesis_leg_params_rod(ThesisDynamicsModel::kExact));
  const ThesisLeg appendix(thesis_leg_params_rod(ThesisDynamicsModel::kAppendix));
  const ThesisLegParams& p = exact.params();
  std::mt19937 rng(24);
  double worst_M11 = 0.0, worst_relative_M11 = 0.0;
  for (int n = 0; n < 200; ++n) {
    // The swing experiment's range: thigh within +-1.2 rad, knee bent backward.
    const Vec3 q(std::uniform_real_distribution<double>(-0.8, 0.8)(rng),
                 std::uniform_real_distribution<double>(-1.2, 1.2)(rng),
                 std::uniform_real_distribution<double>(0.2, 2.6)(rng));
    const Vec3 qd = random_vector(rng, 5.0);
    const double s2 = std::sin(q[1]), s3 = std::sin(q[2]), c23 = std::cos(q[1] + q[2]);
    const double closed_form = -qd[0] * qd[0] *
                               (p.L2 * p.L2 * p.m2 * s2 * s2 + p.L3 * p.L3 * p.m3 * s2 * s2 +
                                2 * p.L3 * p.L3 * p.m3 * s2 * s3 * c23 + p.L3 * p.L3 * p.m3 * s3 * s3) / 24.0;
    const double difference = exact.kinetic_energy(q, qd) - appendix.kinetic_energy(q, qd);
    INFO("q " << q.transpose() << " qd " << qd.transpose());
    REQUIRE(std::abs(difference - closed_form) < kSameModelTol);
    // The error sits in M11 alone.
    const Mat3 dM = exact.mass_matrix(q) - appendix.mass_matrix(q);
    REQUIRE(dM.cwiseAbs().maxCoeff() == Approx(std::abs(dM(0, 0))).margin(kSameModelTol));
    worst_M11 = std::max(worst_M11, std::abs(dM(0, 0)));
    worst_relative_M11 = std::max(worst_relative_M11, std::abs(dM(0, 0)) / exact.mass_matrix(q)(0, 0));
  }
  std::cout << "rod inertia: appendix M11 error up to " << worst_M11 << " kg m^2, " << 100.0 * worst_relative_M11
            << " % of M11\n";
  CHECK(worst_relative_M11 > kMisprintMin);
}

}  // namespace
}  // namespace quadsim::test
