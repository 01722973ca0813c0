// The Unitree A1 (robots/a1/a1.urdf) through the URDF reader: ChainLeg built
// from leg_chain_params must put the foot where Bullet puts the toe link, and
// have Bullet's mass matrix, on every leg at random joint angles (fixed base).
#include <catch2/catch.hpp>

#include <random>

#include "controllers/leg/chain_leg.h"
#include "core/urdf_chain.h"
#include "sim/physics.h"
#include "sim/urdf.h"
#include "test_paths.h"

using namespace quadsim;

namespace {

constexpr int kSamples = 50;
constexpr unsigned kSeed = 11;
// Same rigid chain, two formulations: the foot (0.4 m from the hip) agrees to a few roundings.
constexpr double kFootTolerance_m = 1e-12;
// As tests/sim/leg_crosscheck_test.cc: ABA and the closed forms each carry ~1e-15 relative error.
constexpr double kMassMatrixTolerance = 1e-10;
// Published total mass of the A1 model (scripts/make_a1_urdf.py): 4.713 + 4 (0.696 + 1.013 + 0.166 + 0.06) kg.
constexpr double kA1Mass_kg = 12.453;
constexpr double kMassSumTol_kg = 1e-12;  // a sum of 17 masses

TEST_CASE("A1 legs from the URDF reader: foot and mass matrix equal Bullet's", "[crosscheck][a1]") {
  const RobotDescription d = sim::load_urdf(test::source_dir() / "robots/a1/a1.urdf");
  CHECK(std::abs(d.total_mass_kg() - kA1Mass_kg) <= kMassSumTol_kg);
  sim::PhysicsOptions o;
  o.fixed_base = true;
  o.ground = false;
  o.gravity_W.setZero();
  sim::PhysicsWorld world(d, o);
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (Leg leg : kAllLegs) {
    const std::string l(name(leg));
    INFO(l);
    const std::array<std::string, 3> names = {l + "_hip_joint", l + "_thigh_joint", l + "_calf_joint"};
    const ChainLeg model(leg_chain_params(d, "trunk", names, l + "_toe"), "A1 " + l);
    std::array<int, 3> joint{};
    std::array<double, 3> lo{}, hi{};
    for (std::size_t k = 0; k < 3; ++k) {
      joint[k] = world.joint_index(names[k]);
      REQUIRE(joint[k] >= 0);
      const JointDescription& jd = d.joints[d.find_joint(names[k])];
      lo[k] = jd.lower_rad;
      hi[k] = jd.upper_rad;
    }
    const int toe = d.find_link(l + "_toe");
    REQUIRE(toe >= 0);
    double foot_error = 0.0, M_error = 0.0;
    for (int i = 0; i < kSamples; ++i) {
      Eigen::VectorXd Q = Eigen::VectorXd::Zero(world.num_joints());
      Vec3 q;
      for (std::size_t k = 0; k < 3; ++k) Q[joint[k]] = q[k] = lo[k] + (hi[k] - lo[k]) * u(rng);
      world.reset(Eigen::Isometry3d::Identity(), Q);
      const Vec3 foot_B = world.link_pose(toe).translation();
      foot_error = std::max(foot_error, (foot_B - model.params().p_BH - model.foot_position(q)).cwiseAbs().maxCoeff());
      const Eigen::MatrixXd Mb = world.mass_matrix(Q);
      Mat3 M;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) M(r, c) = Mb(joint[r], joint[c]);
      M_error = std::max(M_error, (M - model.mass_matrix(q)).cwiseAbs().maxCoeff());
    }
    INFO("max |d foot| " << foot_error << " m, max |dM| " << M_error << " kg m^2");
    CHECK(foot_error <= kFootTolerance_m);
    CHECK(M_error <= kMassMatrixTolerance);
  }
}

}  // namespace
