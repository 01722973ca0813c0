// Analytic leg models against Bullet's articulated-body dynamics of the same
// leg loaded from URDF (fixed base): M, C q' and G at random states.
#include <catch2/catch.hpp>

#include <random>

#include "controllers/leg/chain_leg.h"
#include "controllers/leg/thesis_leg.h"
#include "sim/physics.h"
#include "sim/urdf.h"
#include "test_paths.h"
#include "laikago_figures.h"

using namespace quadsim;

namespace {

constexpr int kSamples = 50;
constexpr unsigned kSeed = 7;
// Where the model is exact the two must agree to rounding: Bullet's ABA and the
// closed forms each carry ~1e-15 relative error, amplified by M's conditioning.
constexpr double kExactTolerance = 1e-10;

struct Mismatch {
  double M = 0.0, Cqd = 0.0, G = 0.0;  // max absolute entry differences
};

struct BulletLeg {
  std::unique_ptr<sim::PhysicsWorld> world;
  std::array<int, 3> joints{};
};

BulletLeg load_fixed(const std::filesystem::path& urdf, const std::array<std::string, 3>& joint_names, bool gravity) {
  sim::PhysicsOptions o;
  o.fixed_base = true;
  o.ground = false;
  if (!gravity) o.gravity_W.setZero();
  BulletLeg leg;
  leg.world = std::make_unique<sim::PhysicsWorld>(sim::load_urdf(urdf), o);
  for (int k = 0; k < 3; ++k) {
    leg.joints[k] = leg.world->joint_index(joint_names[k]);
    REQUIRE(leg.joints[k] >= 0);
  }
  return leg;
}

// Bullet's M, C q' (gravity off) and G (q' = 0) for one leg's 3 joints.
void bullet_dynamics(BulletLeg& with_g, BulletLeg& without_g, const Vec3& q, const Vec3& qd, Mat3& M, Vec3& Cqd, Vec3& G) {
  const int n = with_g.world->num_joints();
  Eigen::VectorXd Q = Eigen::VectorXd::Zero(n), QD = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < 3; ++k) {
    Q[with_g.joints[k]] = q[k];
    QD[with_g.joints[k]] = qd[k];
  }
  const Eigen::MatrixXd Mb = without_g.world->mass_matrix(Q);
  const Eigen::VectorXd cb = without_g.world->bias_forces(Q, QD);
  const Eigen::VectorXd gb = with_g.world->bias_forces(Q, Eigen::VectorXd::Zero(n));
  for (int r = 0; r < 3; ++r) {
    Cqd[r] = cb[with_g.joints[r]];
    G[r] = gb[with_g.joints[r]];
    for (int c = 0; c < 3; ++c) M(r, c) = Mb(with_g.joints[r], with_g.joints[c]);
  }
}

Mismatch compare(const LegModel& model, const std::filesystem::path& urdf, const std::array<std::string, 3>& names,
                 const Vec3& q_lo, const Vec3& q_hi) {
  BulletLeg with_g = load_fixed(urdf, names, true);
  BulletLeg without_g = load_fixed(urdf, names, false);
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_real_distribution<double> rate(-10.0, 10.0);
  Mismatch m;
  for (int i = 0; i < kSamples; ++i) {
    Vec3 q, qd;
    for (int k = 0; k < 3; ++k) {
      q[k] = q_lo[k] + (q_hi[k] - q_lo[k]) * u(rng);
      qd[k] = rate(rng);
    }
    Mat3 M;
    Vec3 Cqd, G;
    bullet_dynamics(with_g, without_g, q, qd, M, Cqd, G);
    m.M = std::max(m.M, (M - model.mass_matrix(q)).cwiseAbs().maxCoeff());
    m.Cqd = std::max(m.Cqd, (Cqd - model.coriolis(q, qd) * qd).cwiseAbs().maxCoeff());
    m.G = std::max(m.G, (G - model.gravity_torque(q, Vec3(0, 0, -kGravity))).cwiseAbs().maxCoeff());
  }
  return m;
}

const std::array<std::string, 3> kThesisJoints = {"joint1", "joint2", "joint3"};
const Vec3 kThesisLo(-0.6, -1.2, 0.2), kThesisHi(0.6, 1.2, 2.6);  // swing range, knee bent

}  // namespace

TEST_CASE("thesis leg, isotropic inertia: appendix model equals Bullet", "[crosscheck][thesis]") {
  const ThesisLeg model(thesis_leg_params_isotropic());
  const Mismatch m = compare(model, test::source_dir() / "robots/thesis_leg/thesis_leg_isotropic.urdf", kThesisJoints,
                             kThesisLo, kThesisHi);
  INFO("max |dM| " << m.M << " kg m^2, |d(Cq')| " << m.Cqd << " N m, |dG| " << m.G << " N m");
  CHECK(m.M < kExactTolerance);
  CHECK(m.Cqd < kExactTolerance);
  CHECK(m.G < kExactTolerance);
}

TEST_CASE("thesis leg, rod inertia: exact model equals Bullet, appendix model differs", "[crosscheck][thesis]") {
  const auto urdf = test::source_dir() / "robots/thesis_leg/thesis_leg_rod.urdf";
  const ThesisLeg exact(thesis_leg_params_rod(ThesisDynamicsModel::kExact));
  const Mismatch me = compare(exact, urdf, kThesisJoints, kThesisLo, kThesisHi);
  INFO("exact model: max |dM| " << me.M << ", |d(Cq')| " << me.Cqd << ", |dG| " << me.G);
  CHECK(me.M < kExactTolerance);
  CHECK(me.Cqd < kExactTolerance);
  CHECK(me.G < kExactTolerance);

  const ThesisLeg appendix(thesis_leg_params_rod(ThesisDynamicsModel::kAppendix));
  const Mismatch ma = compare(appendix, urdf, kThesisJoints, kThesisLo, kThesisHi);
  INFO("appendix model: max |dM| " << ma.M << " kg m^2, |d(Cq')| " << ma.Cqd << " N m, |dG| " << ma.G << " N m");
  // ERRATA 7: the appendix keeps each rod's spin about its own axis, (L2^2 m2 s2^2 + L3^2 m3 s23^2)/12 in M11
  // at most (0.2^2 * 0.5 * 2)/12 = 0.0033 kg m^2; measured 0.0030 over this range.
  constexpr double kAppendixRodMismatchBound = 0.0034;
  CHECK(ma.M > 1e-4);  // the mismatch is real
  CHECK(ma.M < kAppendixRodMismatchBound);
  // The same M11 error enters C q' through dM11/dq times rates of up to 10 rad/s; measured 0.110 N m.
  constexpr double kAppendixRodCoriolisBound = 0.12;
  CHECK(ma.Cqd < kAppendixRodCoriolisBound);
  CHECK(ma.G < kExactTolerance);  // gravity does not depend on inertia
}

TEST_CASE("Laikago legs: exact Lagrangian model equals Bullet", "[crosscheck][laikago]") {
  const auto urdf = test::source_dir() / "robots/laikago/laikago.urdf";
  for (Leg leg : kAllLegs) {
    const std::string l(name(leg));
    const ChainLeg model(laikago_leg_params(leg));
    const Mismatch m = compare(model, urdf, {l + "_abduction", l + "_hip", l + "_knee"}, Vec3(-0.8, -1.2, -2.1),
                               Vec3(1.0, 3.0, -0.05));
    INFO(l << ": max |dM| " << m.M << " kg m^2, |d(Cq')| " << m.Cqd << " N m, |dG| " << m.G << " N m");
    CHECK(m.M < kExactTolerance);
    CHECK(m.Cqd < kExactTolerance);
    CHECK(m.G < kExactTolerance);
  }
}
