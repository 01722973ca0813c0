// AsyncMpc gives bit-identical results to solving synchronously.
#include <catch2/catch.hpp>

#include <vector>

#include "controllers/mpc/async_mpc.h"
#include "controllers/mpc/cpu_affinity.h"
#include "mpc_test_problems.h"

using namespace quadsim;
using namespace quadsim::mpc;

TEST_CASE("MPC: AsyncMpc is bit-identical to ConvexMpc, on the worker and on the caller's thread", "[mpc][async]") {
  const AsyncMpc::Placement placement = GENERATE(AsyncMpc::Placement::kWorker, AsyncMpc::Placement::kCaller);
  const MpcParams params = testing::laikago_params();
  const auto seq = testing::trot_sequence(params, 20, 6);
  std::vector<MpcResult> sync;
  {
    ConvexMpc mpc(params);
    for (const MpcInput& in : seq) sync.push_back(mpc.solve(in));
  }
  AsyncMpc async(params, placement);
  CHECK((async.where() == AsyncMpc::Where::kWorker) == (placement == AsyncMpc::Placement::kWorker));
  volatile double physics = 0.0;  // stands in for physics steps done meanwhile
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const double t = 0.025 * static_cast<double>(i);
    async.submit(seq[i], t + 0.025);
    CHECK(async.pending());
    CHECK(async.apply_time_s() == t + 0.025);
    for (int s = 0; s < static_cast<int>(i % 3) * 20000; ++s) physics = physics + 1e-9 * s;
    const MpcResult r = async.collect();
    CHECK_FALSE(async.pending());
    CHECK(r.status == sync[i].status);
    CHECK(r.iterations == sync[i].iterations);
    CHECK(r.objective == sync[i].objective);
    for (int k = 0; k < params.horizon_steps; ++k) {
      for (Leg leg : kAllLegs) CHECK(r.plan[k][index(leg)] == sync[i].plan[k][index(leg)]);
    }
  }
  CHECK(async.stats().solves == 20);
}

TEST_CASE("MPC: AsyncMpc misuse is an error; destruction with a pending solve joins", "[mpc][async]") {
  const MpcParams params = testing::laikago_params();
  const auto seq = testing::trot_sequence(params, 2, 1);
  AsyncMpc async(params);
  CHECK_THROWS_AS(async.collect(), std::logic_error);
  async.submit(seq[0], 0.025);
  CHECK_THROWS_AS(async.submit(seq[1], 0.05), std::logic_error);
  { AsyncMpc dropped(params); dropped.submit(seq[0], 0.025); }  // must not hang or crash
  CHECK(async.collect().status == MpcStatus::kSolved);
}

TEST_CASE("MPC: AsyncMpc solves on the caller's thread when the process may use one CPU only", "[mpc][async]") {
  const MpcParams params = testing::laikago_params();
  AsyncMpc::Where pinned;
  int cpus = 0;
  {
    const ScopedSingleCpu one_cpu;
    REQUIRE(one_cpu.pinned());
    CHECK(usable_cpus() == 1);
    cpus = one_cpu.cpus_before();
    AsyncMpc async(params);
    pinned = async.where();
  }
  CHECK(usable_cpus() == cpus);  // the mask is restored
  CHECK(pinned == AsyncMpc::Where::kCaller);
  if (cpus >= 2) CHECK(AsyncMpc(params).where() == AsyncMpc::Where::kWorker);
}

TEST_CASE("MPC: ScopedSingleCpu(n) pins to the nth CPU of the mask, and not past its last", "[mpc][async]") {
  cpu_set_t mask;
  CPU_ZERO(&mask);
  REQUIRE(sched_getaffinity(0, sizeof mask, &mask) == 0);
  std::vector<int> cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &mask)) cpus.push_back(c);
  for (int nth = 0; nth < static_cast<int>(cpus.size()); ++nth) {
    const ScopedSingleCpu pin(nth);
    REQUIRE(pin.pinned());
    cpu_set_t now;
    CPU_ZERO(&now);
    REQUIRE(sched_getaffinity(0, sizeof now, &now) == 0);
    CHECK(CPU_COUNT(&now) == 1);
    CHECK(CPU_ISSET(cpus[nth], &now));
  }
  {
    const ScopedSingleCpu past(static_cast<int>(cpus.size()));
    CHECK_FALSE(past.pinned());
    CHECK(usable_cpus() == static_cast<int>(cpus.size()));
  }
  CHECK(usable_cpus() == static_cast<int>(cpus.size()));
}
