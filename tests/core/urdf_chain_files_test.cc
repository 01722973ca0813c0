// leg_chain_params and composite_body on the URDF files: the project's Laikago
// must give laikago_leg_params() exactly, the PyBullet Laikago (rotated joint
// frames) the same geometry up to its rounded pi/2.
#include <catch2/catch.hpp>

#include <numbers>

#include "controllers/leg/chain_leg.h"
#include "core/input_error.h"
#include "core/urdf_chain.h"
#include "sim/urdf.h"
#include "test_paths.h"
#include "laikago_figures.h"

namespace quadsim {
namespace {

// combine() re-adds the toe to the calf: a few roundings of O(0.01) numbers (as tests/leg/urdf_test.cc).
constexpr double kCombineTol = 1e-15;
// PyBullet writes pi/2 as 1.57079 (2.7e-6 rad short, docs/design/legs.md): axes at q = 0 are off by
// sqrt(2) * 2.7e-6 = 3.8e-6 (two such turns); accept 1e-5 for that file only.
constexpr double kPyBulletAxisTol = 1e-5;
// The same turn moves 0.25 m offsets by 0.25 m * 2 * 3.8e-6 = 1.9e-6 m; bound at 3e-6 m.
constexpr double kPyBulletOffsetTol_m = 3e-6;
// and turns inertias of 0.016 kg m^2 by 2 * 3.8e-6: 1.2e-7 kg m^2 off-diagonal; bound at 2e-7.
constexpr double kPyBulletInertiaTol = 2e-7;
// Masses are read, not computed; COMs move like the offsets (0.16 m lever): 1.2e-6 m.
constexpr double kPyBulletComTol_m = 2e-6;
// PyBullet's FR upper leg is diag(0.01, 0.015, 0.007), the model's diag(0.011, 0.016, 0.007) (chain_leg.h).
constexpr double kFrUpperLegInertiaDifference = 0.001;

std::array<std::string, 3> project_joints(Leg leg) {
  const std::string l(name(leg));
  return {l + "_abduction", l + "_hip", l + "_knee"};
}

TEST_CASE("core: leg_chain_params of robots/laikago/laikago.urdf equals laikago_leg_params", "[core][urdf_chain]") {
  const RobotDescription d = sim::load_urdf(test::source_dir() / "robots/laikago/laikago.urdf");
  for (Leg leg : kAllLegs) {
    INFO(name(leg));
    const LegChainParams expected = laikago_leg_params(leg);
    const LegChainParams p = leg_chain_params(d, "chassis", project_joints(leg), std::string(name(leg)) + "_toe");
    CHECK(p.p_BH == expected.p_BH);
    CHECK(p.abduction_axis_sign == expected.abduction_axis_sign);
    CHECK(p.hip_pitch_axis_sign == expected.hip_pitch_axis_sign);
    CHECK(p.knee_axis_sign == expected.knee_axis_sign);
    CHECK(p.p_hip_to_pitch == expected.p_hip_to_pitch);
    CHECK(p.p_pitch_to_knee == expected.p_pitch_to_knee);
    CHECK(p.p_knee_to_toe == expected.p_knee_to_toe);
    for (const auto& [got, want] : {std::pair{p.hip_motor, expected.hip_motor}, std::pair{p.upper_leg, expected.upper_leg},
                                    std::pair{p.lower_leg, expected.lower_leg}}) {
      CHECK(std::abs(got.mass - want.mass) <= kCombineTol);
      CHECK((got.com - want.com).cwiseAbs().maxCoeff() <= kCombineTol);
      CHECK((got.inertia - want.inertia).cwiseAbs().maxCoeff() <= kCombineTol);
    }
  }
}

TEST_CASE("core: leg_chain_params of the PyBullet Laikago (rotated frames) gives the model's geometry", "[core][urdf_chain][shared]") {
  const auto urdf = test::require_shared("robots/laikago-pybullet/laikago_toes_zup.urdf");
  const RobotDescription d = sim::load_urdf(urdf);
  const std::array<std::string, 4> toes = {"toeFR", "toeFL", "toeRR", "toeRL"};
  for (Leg leg : kAllLegs) {
    const std::string l(name(leg));
    INFO(l);
    const std::array<std::string, 3> joints = {l + "_hip_motor_2_chassis_joint", l + "_upper_leg_2_hip_motor_joint",
                                               l + "_lower_leg_2_upper_leg_joint"};
    // Its rounded pi/2 is outside the default tolerance, and the message says by how much.
    try {
      leg_chain_params(d, "chassis", joints, toes[index(leg)]);
      FAIL("the default axis tolerance accepted PyBullet's 1.57079");
    } catch (const InputError& e) {
      CHECK_THAT(e.what(), Catch::Contains("joint '" + joints[0] + "': axis") && Catch::Contains("not +-x within 1e-09"));
    }
    const LegChainParams p = leg_chain_params(d, "chassis", joints, toes[index(leg)], kPyBulletAxisTol);
    const LegChainParams expected = laikago_leg_params(leg);
    CHECK(p.p_BH == expected.p_BH);  // the chassis joint's origin is not rotated
    CHECK(p.abduction_axis_sign == expected.abduction_axis_sign);
    CHECK(p.hip_pitch_axis_sign == expected.hip_pitch_axis_sign);
    CHECK(p.knee_axis_sign == expected.knee_axis_sign);
    CHECK((p.p_hip_to_pitch - expected.p_hip_to_pitch).cwiseAbs().maxCoeff() <= kPyBulletOffsetTol_m);
    CHECK((p.p_pitch_to_knee - expected.p_pitch_to_knee).cwiseAbs().maxCoeff() <= kPyBulletOffsetTol_m);
    CHECK((p.p_knee_to_toe - expected.p_knee_to_toe).cwiseAbs().maxCoeff() <= kPyBulletOffsetTol_m);
    Mat3 upper_leg_inertia = expected.upper_leg.inertia;
    if (leg == Leg::FR) upper_leg_inertia.diagonal() -= Vec3(kFrUpperLegInertiaDifference, kFrUpperLegInertiaDifference, 0.0);
    for (const auto& [got, want, want_inertia] :
         {std::tuple{p.hip_motor, expected.hip_motor, expected.hip_motor.inertia},
          std::tuple{p.upper_leg, expected.upper_leg, upper_leg_inertia},
          std::tuple{p.lower_leg, expected.lower_leg, expected.lower_leg.inertia}}) {
      CHECK(std::abs(got.mass - want.mass) <= kCombineTol);
      CHECK((got.com - want.com).cwiseAbs().maxCoeff() <= kPyBulletComTol_m);
      CHECK((got.inertia - want_inertia).cwiseAbs().maxCoeff() <= kPyBulletInertiaTol);
    }
  }
}

TEST_CASE("core: composite_body of the Laikago carries the URDF's total mass", "[core][composite]") {
  // Summing 17 link masses in another order than total_mass_kg(): a few roundings of 25 kg.
  constexpr double kMassSumTol_kg = 1e-13;
  const RobotDescription d = sim::load_urdf(test::source_dir() / "robots/laikago/laikago.urdf");
  JointAngles q;
  for (Leg leg : kAllLegs)
    for (const std::string& j : project_joints(leg)) q[j] = 0.3;
  for (const JointAngles& angles : {JointAngles{}, q}) {
    const CompositeBody c = composite_body(d, "chassis", angles);
    CHECK(std::abs(c.mass_kg - d.total_mass_kg()) <= kMassSumTol_kg);
    CHECK(c.inertia_B.trace() > 0.0);
  }
  // Mirror symmetry at q = 0: the composite COM lies in the x-z plane up to the per-side hip offsets.
  const CompositeBody c0 = composite_body(d, "chassis");
  INFO("Laikago at q = 0: mass " << c0.mass_kg << " kg, COM " << c0.com_B.transpose() << " m, inertia diag "
                                 << c0.inertia_B.diagonal().transpose() << " kg m^2");
  CHECK(c0.com_B.z() < 0.0);  // the legs hang below the chassis origin
}

}  // namespace
}  // namespace quadsim
