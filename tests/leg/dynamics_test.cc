// Lagrangian structure of every leg model: M, C, G, energy.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <iostream>

#include "tests/leg/leg_fixtures.h"
#include "laikago_figures.h"

namespace quadsim::test {
namespace {

// Finite-difference step for first derivatives: truncation h^2 ~ 1e-12, rounding eps/h ~ 1e-10.
constexpr double kFdStep = 1e-6;
// What central differences with kFdStep resolve on quantities of order 0.1-1.
constexpr double kFdTol = 1e-8;
// M is assembled as sums of A^T B + (A^T B)^T or A^T W A: symmetric up to rounding of O(0.1) entries.
constexpr double kSymmetryTol = 1e-15;
// Smallest eigenvalue of M seen on these legs is about 3e-3 kg m^2; anything above zero passes, so demand a margin.
constexpr double kMinEigenvalue = 1e-4;
// Gravity vectors to test: the thesis's -z and a tilted one (the base pitched and rolled).
const Vec3 kTiltedGravity_0 = kGravity * Vec3(0.3, -0.2, -0.93).normalized();

TEST_CASE("leg: M is symmetric positive definite", "[leg][dynamics]") {
  std::mt19937 rng(11);
  for (const LegCase& c : all_leg_cases()) {
    double min_eig = 1e9;
    for (int n = 0; n < 100; ++n) {
      const Vec3 q = random_vector(rng, std::numbers::pi);
      const Mat3 M = c.model->mass_matrix(q);
      INFO(c.name << " q " << q.transpose());
      REQUIRE((M - M.transpose()).cwiseAbs().maxCoeff() < kSymmetryTol);
      min_eig = std::min(min_eig, Eigen::SelfAdjointEigenSolver<Mat3>(M).eigenvalues().minCoeff());
    }
    INFO(c.name << " smallest eigenvalue " << min_eig);
    CHECK(min_eig > kMinEigenvalue);
  }
}

TEST_CASE("leg: M' - 2C is skew-symmetric along trajectories", "[leg][dynamics]") {
  std::mt19937 rng(12);
  for (const LegCase& c : all_leg_cases()) {
    for (int n = 0; n < 50; ++n) {
      const Vec3 q = random_vector(rng, std::numbers::pi);
      const Vec3 qd = random_vector(rng, 4.0);
      // M' along q(t) = q + t qd, by central differences.
      const Mat3 Md = (c.model->mass_matrix(q + kFdStep * qd) - c.model->mass_matrix(q - kFdStep * qd)) / (2.0 * kFdStep);
      const Mat3 N = Md - 2.0 * c.model->coriolis(q, qd);
      INFO(c.name << " q " << q.transpose() << " qd " << qd.transpose());
      REQUIRE((N + N.transpose()).cwiseAbs().maxCoeff() < kFdTol);
      // And C q' is the Lagrangian's velocity term: M' q' - dT/dq.
      Vec3 dT_dq;
      for (int k = 0; k < 3; ++k) {
        const Vec3 dq = kFdStep * Vec3::Unit(k);
        dT_dq[k] = (c.model->kinetic_energy(q + dq, qd) - c.model->kinetic_energy(q - dq, qd)) / (2.0 * kFdStep);
      }
      REQUIRE((c.model->coriolis(q, qd) * qd - (Md * qd - dT_dq)).cwiseAbs().maxCoeff() < kFdTol);
    }
  }
}

TEST_CASE("leg: Analytic dM/dq of the rigid chain matches finite differences", "[leg][dynamics]") {
  std::mt19937 rng(13);
  for (Leg leg : kAllLegs) {
    const ChainLeg model(laikago_leg_params(leg));
    for (int n = 0; n < 30; ++n) {
      const Vec3 q = random_vector(rng, std::numbers::pi);
      const auto dM = chain_mass_matrix_derivatives(model.chain(), chain_frames(model.chain(), q));
      for (int k = 0; k < 3; ++k) {
        const Vec3 dq = kFdStep * Vec3::Unit(k);
        const Mat3 fd = (model.mass_matrix(q + dq) - model.mass_matrix(q - dq)) / (2.0 * kFdStep);
        INFO(name(leg) << " q " << q.transpose() << " k " << k);
        REQUIRE((dM[k] - fd).cwiseAbs().maxCoeff() < kFdTol);
      }
    }
  }
}

TEST_CASE("leg: G is the gradient of the potential energy", "[leg][dynamics]") {
  std::mt19937 rng(14);
  for (const LegCase& c : all_leg_cases()) {
    for (const Vec3& g : {kThesisGravity_0, kTiltedGravity_0}) {
      for (int n = 0; n < 30; ++n) {
        const Vec3 q = random_vector(rng, std::numbers::pi);
        Vec3 grad;
        for (int k = 0; k < 3; ++k) {
          const Vec3 dq = kFdStep * Vec3::Unit(k);
          grad[k] = (c.model->potential_energy(q + dq, g) - c.model->potential_energy(q - dq, g)) / (2.0 * kFdStep);
        }
        INFO(c.name << " g " << g.transpose() << " q " << q.transpose());
        REQUIRE((c.model->gravity_torque(q, g) - grad).cwiseAbs().maxCoeff() < kFdTol);
      }
    }
  }
}

TEST_CASE("leg: The Laikago mass matrix holds the full rigid-body kinetic energy", "[leg][dynamics]") {
  // Independent of the link Jacobians: velocities of the link poses by differencing.
  std::mt19937 rng(15);
  for (Leg leg : kAllLegs) {
    const ChainLeg model(laikago_leg_params(leg));
    const ChainGeometry& chain = model.chain();
    for (int n = 0; n < 30; ++n) {
      const Vec3 q = random_vector(rng, std::numbers::pi);
      const Vec3 qd = random_vector(rng, 4.0);
      const ChainFrames f = chain_frames(chain, q);
      const ChainFrames fp = chain_frames(chain, q + kFdStep * qd);
      const ChainFrames fm = chain_frames(chain, q - kFdStep * qd);
      double T = 0.0;
      for (std::size_t i = 0; i < kChainJoints; ++i) {
        const Vec3 v = (fp.c[i] - fm.c[i]) / (2.0 * kFdStep);
        const Mat3 W_skew = (fp.R[i] - fm.R[i]) / (2.0 * kFdStep) * f.R[i].transpose();  // [w]x
        const Vec3 w(W_skew(2, 1), W_skew(0, 2), W_skew(1, 0));
        const Mat3 I_0 = f.R[i] * chain.links[i].inertia * f.R[i].transpose();
        T += 0.5 * chain.links[i].mass * v.squaredNorm() + 0.5 * w.dot(I_0 * w);
      }
      INFO(name(leg) << " q " << q.transpose() << " qd " << qd.transpose());
      REQUIRE(std::abs(model.kinetic_energy(q, qd) - T) < kFdTol);
    }
  }
}

TEST_CASE("leg: Forward and inverse dynamics are inverses", "[leg][dynamics]") {
  // Solving with M's Cholesky factor loses about cond(M) ~ 1e3 times eps.
  constexpr double kInverseTol = 1e-11;
  std::mt19937 rng(16);
  for (const LegCase& c : all_leg_cases()) {
    const Vec3 q = random_vector(rng, std::numbers::pi), qd = random_vector(rng, 4.0), qdd = random_vector(rng, 20.0);
    const Vec3 tau = c.model->inverse_dynamics(q, qd, qdd, kTiltedGravity_0);
    INFO(c.name);
    CHECK((c.model->forward_dynamics(q, qd, tau, kTiltedGravity_0) - qdd).norm() < kInverseTol * qdd.norm());
  }
}

struct State {
  Vec3 q, qd;
};

State rk4_step(const LegModel& leg, const State& s, double dt, const Vec3& g) {
  const auto f = [&](const State& x) {
    return State{x.qd, leg.forward_dynamics(x.q, x.qd, Vec3::Zero(), g)};
  };
  const auto add = [](const State& x, const State& d, double h) { return State{x.q + h * d.q, x.qd + h * d.qd}; };
  const State k1 = f(s);
  const State k2 = f(add(s, k1, dt / 2));
  const State k3 = f(add(s, k2, dt / 2));
  const State k4 = f(add(s, k3, dt));
  return {s.q + dt / 6 * (k1.q + 2 * k2.q + 2 * k3.q + k4.q), s.qd + dt / 6 * (k1.qd + 2 * k2.qd + 2 * k3.qd + k4.qd)};
}

TEST_CASE("leg: The unforced model conserves energy under RK4 at 1 kHz for 10 s", "[leg][dynamics]") {
  constexpr double kDt_s = 1e-3;
  constexpr int kSteps = 10000;
  // Measured worst relative drift of any leg is below 1e-8 (docs/design/legs.md); bound with two decades of margin.
  constexpr double kMaxRelativeDrift = 1e-6;
  for (const LegCase& c : all_leg_cases()) {
    const bool laikago = dynamic_cast<const ChainLeg*>(c.model.get()) != nullptr;
    State s{laikago ? Vec3(0.3, 0.4, -1.2) : Vec3(0.3, 0.5, 1.0), Vec3(2.0, -3.0, 4.0)};
    const auto energy = [&](const State& x) {
      return c.model->kinetic_energy(x.q, x.qd) + c.model->potential_energy(x.q, kThesisGravity_0);
    };
    const double E0 = energy(s);
    // Scale: the energy that moves between kinetic and potential (initial kinetic energy plus a gravity swing).
    const double scale = c.model->kinetic_energy(s.q, s.qd) + std::abs(c.model->potential_energy(Vec3::Zero(), kThesisGravity_0));
    double drift = 0.0;
    for (int n = 0; n < kSteps; ++n) {
      s = rk4_step(*c.model, s, kDt_s, kThesisGravity_0);
      drift = std::max(drift, std::abs(energy(s) - E0));
    }
    std::cout << "energy drift over 10 s, " << c.name << ": " << drift << " J of scale " << scale
              << " J (relative " << drift / scale << ")\n";
    INFO(c.name << " drift " << drift << " J, scale " << scale << " J");
    CHECK(drift / scale < kMaxRelativeDrift);
  }
}

}  // namespace
}  // namespace quadsim::test

namespace quadsim::test {
namespace {

// chain_coriolis_torque against the Christoffel C q': the same sums in another
// order, so rounding of a few products of terms of the largest size.
constexpr double kNewtonEulerRelTol = 1e-13;

// A chain with full (non-diagonal) inertia tensors and offsets on every axis,
// so that no term of C q' vanishes by symmetry.
ChainGeometry skewed_chain(std::mt19937& rng) {
  ChainGeometry g = ChainLeg(laikago_leg_params(Leg::FR)).chain();
  for (RigidBody& b : g.links) {
    const Mat3 R = Eigen::AngleAxisd(1.0, random_vector(rng, 1.0).normalized()).toRotationMatrix();
    b.inertia = R * b.inertia * R.transpose();
    b.com += random_vector(rng, 0.03);
  }
  for (Vec3& o : g.joint_origin) o += random_vector(rng, 0.02);
  return g;
}

}  // namespace

TEST_CASE("leg: Newton-Euler C q' equals the Christoffel C q' on every chain", "[leg][dynamics]") {
  std::mt19937 rng(31);
  std::vector<std::pair<std::string, ChainGeometry>> chains;
  for (Leg leg : kAllLegs) chains.emplace_back("Laikago " + std::string(name(leg)), ChainLeg(laikago_leg_params(leg)).chain());
  for (int n = 0; n < 3; ++n) chains.emplace_back("skewed " + std::to_string(n), skewed_chain(rng));
  for (const auto& [chain_name, g] : chains) {
    for (int n = 0; n < 50; ++n) {
      const Vec3 q = random_vector(rng, std::numbers::pi);
      const Vec3 qd = random_vector(rng, 10.0);
      const ChainFrames f = chain_frames(g, q);
      const Mat3 C = christoffel_coriolis(chain_mass_matrix_derivatives(g, f), qd);
      const Vec3 expected = C * qd;
      const Vec3 actual = chain_coriolis_torque(g, f, qd);
      INFO(chain_name << " q " << q.transpose() << " qd " << qd.transpose() << " Christoffel " << expected.transpose()
                      << " Newton-Euler " << actual.transpose());
      const double scale = (C.cwiseAbs() * qd.cwiseAbs()).maxCoeff();
      REQUIRE(scale > 0.0);
      CHECK((actual - expected).cwiseAbs().maxCoeff() <= kNewtonEulerRelTol * scale);
    }
  }
}

}  // namespace quadsim::test
