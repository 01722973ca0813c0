// Never break the loop: injected failures, garbage, overruns and bad input.
#include <catch2/catch.hpp>

#include <limits>
#include <random>

#include "controllers/mpc/convex_mpc.h"
#include "mpc_test_problems.h"

using namespace quadsim;
using namespace quadsim::mpc;

namespace {

// Fallback plans are clamped exactly into the constraints.
constexpr double kConstraintTol_N = 1e-9;

void check_safe(const MpcParams& params, const MpcInput& in, const MpcResult& r) {
  REQUIRE(r.plan.size() == static_cast<std::size_t>(params.horizon_steps));
  for (const auto& step : r.plan) {
    for (const Vec3& f : step) REQUIRE(f.allFinite());
  }
  CHECK(constraint_violation(params, in.contact, r.plan) <= kConstraintTol_N);
  for (Leg leg : kAllLegs) CHECK(r.f_W[index(leg)] == r.plan[0][index(leg)]);
}

}  // namespace

TEST_CASE("MPC: Injected solver failure without a previous plan: static weight share", "[mpc][fallback]") {
  const MpcParams params = testing::laikago_params();
  ConvexMpc mpc(params);
  mpc.set_fault_injector([](long) { return InjectedFault::kSolverFailure; });
  MpcInput in = testing::standing_problem(params);
  in.contact[0] = {true, false, false, true};
  const MpcResult r = mpc.solve(in);
  CHECK(r.status == MpcStatus::kFallbackSolverFailed);
  check_safe(params, in, r);
  const double share = params.mass_kg * kGravity / 2;
  CHECK(r.f_W[index(Leg::FR)] == Vec3(0, 0, share));
  CHECK(r.f_W[index(Leg::FL)] == Vec3::Zero());
  CHECK(mpc.stats().failures == 1);
  CHECK(mpc.stats().fallbacks == 1);
}

TEST_CASE("MPC: Injected failure after good solves: previous plan shifted one step", "[mpc][fallback]") {
  const MpcParams params = testing::laikago_params();
  ConvexMpc mpc(params);
  const auto seq = testing::trot_sequence(params, 8, 2);
  mpc.set_fault_injector([](long i) { return i == 4 ? InjectedFault::kSolverFailure : InjectedFault::kNone; });
  MpcResult previous;
  for (int i = 0; i < 8; ++i) {
    const MpcResult r = mpc.solve(seq[i]);
    check_safe(params, seq[i], r);
    if (i == 4) {
      REQUIRE(r.status == MpcStatus::kFallbackSolverFailed);
      for (int k = 0; k < params.horizon_steps; ++k) {
        const int src = std::min(k + 1, params.horizon_steps - 1);
        for (Leg leg : kAllLegs) {
          const std::size_t l = index(leg);
          if (!seq[i].contact[k][l]) {
            CHECK(r.plan[k][l].isZero(0.0));
          } else if (previous.plan[src][l].z() > 0) {
            CHECK(r.plan[k][l] == clamp_stance_force(params, previous.plan[src][l]));
          }
        }
      }
    } else {
      CHECK(r.status == MpcStatus::kSolved);  // recovers right after the failure
    }
    previous = r;
  }
  CHECK(mpc.stats().fallbacks == 1);
  CHECK(mpc.stats().solved == 7);
}

TEST_CASE("MPC: At 100 Hz (no shift) a fallback repeats the previous plan", "[mpc][fallback]") {
  MpcParams params = testing::laikago_params();
  params.solver.shift_steps = 0;
  ConvexMpc mpc(params);
  const MpcInput in = testing::standing_problem(params);
  mpc.set_fault_injector([](long i) { return i == 1 ? InjectedFault::kSolverFailure : InjectedFault::kNone; });
  const MpcResult first = mpc.solve(in);
  const MpcResult second = mpc.solve(in);
  REQUIRE(second.status == MpcStatus::kFallbackSolverFailed);
  for (int k = 0; k < params.horizon_steps; ++k) {
    for (Leg leg : kAllLegs) CHECK(second.plan[k][index(leg)] == first.plan[k][index(leg)]);
  }
  CHECK(mpc.solve(in).status == MpcStatus::kSolved);
}

TEST_CASE("MPC: Injected garbage (NaN) is caught and never reaches the forces", "[mpc][fallback]") {
  const MpcParams params = testing::laikago_params();
  ConvexMpc mpc(params);
  mpc.set_fault_injector([](long i) { return i % 2 == 1 ? InjectedFault::kGarbage : InjectedFault::kNone; });
  for (const MpcInput& in : testing::trot_sequence(params, 6, 3)) {
    const MpcResult r = mpc.solve(in);
    check_safe(params, in, r);
  }
  CHECK(mpc.stats().fallbacks == 3);
  CHECK(mpc.stats().failures == 3);
}

TEST_CASE("MPC: Budget overruns: fall back in real-time mode, count only by default", "[mpc][fallback]") {
  const auto seq = testing::trot_sequence(testing::laikago_params(), 4, 4);
  const auto overrun_at_2 = [](long i) { return i == 2 ? InjectedFault::kBudgetOverrun : InjectedFault::kNone; };
  SECTION("kFallBack stops Ipopt at the budget") {
    MpcParams params = testing::laikago_params();
    params.solver.budget_policy = BudgetPolicy::kFallBack;
    params.solver.wall_time_budget_s = 1.0;  // only the injected overrun, even on a loaded machine
    ConvexMpc mpc(params);
    mpc.set_fault_injector(overrun_at_2);
    for (int i = 0; i < 4; ++i) {
      const MpcResult r = mpc.solve(seq[i]);
      check_safe(params, seq[i], r);
      CHECK(r.status == (i == 2 ? MpcStatus::kFallbackBudget : MpcStatus::kSolved));
    }
    CHECK(mpc.stats().budget_overruns == 1);
    CHECK(mpc.stats().fallbacks == 1);
    CHECK(mpc.stats().failures == 0);
  }
  SECTION("kCountOnly keeps the solution") {
    MpcParams params = testing::laikago_params();
    params.solver.wall_time_budget_s = 1.0;
    ConvexMpc mpc(params);
    mpc.set_fault_injector(overrun_at_2);
    for (int i = 0; i < 4; ++i) CHECK(mpc.solve(seq[i]).status == MpcStatus::kSolved);
    CHECK(mpc.stats().budget_overruns == 1);
    CHECK(mpc.stats().fallbacks == 0);
  }
}

TEST_CASE("MPC: Malformed input falls back instead of throwing", "[mpc][fallback]") {
  const MpcParams params = testing::laikago_params();
  ConvexMpc mpc(params);
  MpcInput in = testing::standing_problem(params);
  in.x0[kPz] = std::numeric_limits<double>::quiet_NaN();
  MpcResult r = mpc.solve(in);
  CHECK(r.status == MpcStatus::kFallbackBadInput);
  check_safe(params, in, r);
  in = testing::standing_problem(params);
  in.contact.pop_back();  // wrong size: every foot assumed in stance
  r = mpc.solve(in);
  CHECK(r.status == MpcStatus::kFallbackBadInput);
  for (const Vec3& f : r.f_W) CHECK(f.z() > 0);
  CHECK(mpc.stats().fallbacks == 2);
}

TEST_CASE("MPC: Random faults over a long run: always finite and feasible", "[mpc][fallback]") {
  MpcParams params = testing::laikago_params();
  params.solver.budget_policy = BudgetPolicy::kFallBack;
  params.solver.wall_time_budget_s = 1.0;  // only injected overruns, even on a loaded machine
  ConvexMpc mpc(params);
  std::mt19937 rng(9);
  std::discrete_distribution<int> pick({6, 1, 1, 1});
  std::vector<InjectedFault> injected;
  mpc.set_fault_injector([&](long) {
    injected.push_back(static_cast<InjectedFault>(pick(rng)));
    return injected.back();
  });
  for (const MpcInput& in : testing::trot_sequence(params, 40, 8)) check_safe(params, in, mpc.solve(in));
  const long faults = std::count_if(injected.begin(), injected.end(), [](InjectedFault f) { return f != InjectedFault::kNone; });
  INFO("failures " << mpc.stats().failures << ", overruns " << mpc.stats().budget_overruns);
  CHECK(mpc.stats().fallbacks == faults);
  CHECK(mpc.stats().solves == 40);
}

TEST_CASE("MPC: Flight phase (no stance foot): zero forces, no solve", "[mpc][fallback]") {
  const MpcParams params = testing::laikago_params();
  ConvexMpc mpc(params);
  MpcInput in = testing::standing_problem(params);
  in.contact.assign(params.horizon_steps, PerLeg<bool>{false, false, false, false});
  const MpcResult r = mpc.solve(in);
  CHECK(r.status == MpcStatus::kNoStance);
  for (const Vec3& f : r.f_W) CHECK(f.isZero(0.0));
  CHECK(mpc.stats().fallbacks == 0);
}
