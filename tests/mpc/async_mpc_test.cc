// AsyncMpc gives bit-identical results to solving synchronously.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <thread>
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

TEST_CASE("MPC: AsyncMpc's kAuto rule: a busy window sends the solves to the caller for a spell that doubles, a free one back",
          "[mpc][async]") {
  using W = AsyncMpc::Where;
  using P = AsyncMpc::AutoPlacement;
  P rule;
  std::vector<double> shares;  // what share_since_last() returns, in turn
  std::size_t asked = 0;
  auto share = [&] { return asked < shares.size() ? shares[asked++] : 0.0; };
  // Runs n submits; returns how many solved on the caller.
  auto run = [&](int n) {
    int on_caller = 0;
    for (int i = 0; i < n; ++i) on_caller += rule.submit(share) == W::kCaller;
    return on_caller;
  };
  shares = {0.0,                 // the first submit starts the clock
            0.02,                // the first window: a core free
            0.40,                // the second: none
            0.0,                 // the end of the spell (not judged)
            0.30,                // the try: none still
            0.0,                 // the end of the second spell
            0.01};               // the try: a core free again
  // Windows of kWindowSubmits solves, each judged at the submit after it.
  CHECK(run(2 * P::kWindowSubmits) == 0);
  CHECK(asked == 2);
  CHECK(run(1) == 1);  // the second window was busy
  CHECK(asked == 3);
  CHECK(run(P::kFirstSpellSubmits - 1) == P::kFirstSpellSubmits - 1);
  CHECK(run(P::kWindowSubmits) == 0);  // the try
  CHECK(asked == 4);
  CHECK(rule.next_spell_submits() == 2 * P::kFirstSpellSubmits);
  CHECK(run(2 * P::kFirstSpellSubmits) == 2 * P::kFirstSpellSubmits);  // the try failed: twice as long
  CHECK(asked == 5);
  CHECK(run(P::kWindowSubmits) == 0);
  CHECK(asked == 6);
  CHECK(run(1) == 0);  // the try passed ...
  CHECK(asked == 7);
  CHECK(rule.next_spell_submits() == P::kFirstSpellSubmits);  // ... and the next spell starts short
  // Spells stop doubling at the longest.
  P busy;
  auto always_busy = [] { return 1.0; };
  for (int i = 0; i < 100000; ++i) busy.submit(always_busy);
  CHECK(busy.next_spell_submits() == P::kLongestSpellSubmits);
}

TEST_CASE("MPC: the calling thread's time waiting for a CPU grows when other threads keep every CPU busy", "[mpc][async]") {
  ThreadCpuTimes before, after;
  REQUIRE(read_thread_cpu_times(before));
  // As many spinning threads as CPUs, besides this one, which spins too.
  std::atomic<bool> stop{false};
  std::vector<std::thread> hogs;
  for (int i = 0; i < usable_cpus(); ++i)
    hogs.emplace_back([&stop] { while (!stop.load(std::memory_order_relaxed)) {} });
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(400)) {}
  stop = true;
  for (std::thread& h : hogs) h.join();
  REQUIRE(read_thread_cpu_times(after));
  const double on_cpu_s = after.on_cpu_s - before.on_cpu_s, waiting_s = after.waiting_for_cpu_s - before.waiting_for_cpu_s;
  // A spinning thread is runnable all along: on a CPU or waiting for one for
  // the 0.4 s, whatever else the machine runs, give or take the reads.
  CHECK(on_cpu_s > 0.0);
  CHECK(on_cpu_s + waiting_s > 0.38);
  CHECK(on_cpu_s + waiting_s < 0.45);
  // n + 1 spinning threads on n CPUs: each waits about 1 / (n + 1) of the time.
  CHECK(waiting_s / (on_cpu_s + waiting_s) > AsyncMpc::AutoPlacement::kNoCoreFreeWaitShare);
}

TEST_CASE("MPC: AsyncMpc (kAuto) solves on the caller while no core is free, tries the worker after the spell, bit-identical",
          "[mpc][async]") {
  using P = AsyncMpc::AutoPlacement;
  const MpcParams params = testing::laikago_params();
  if (usable_cpus() < 2) {  // with one CPU kAuto always solves on the caller
    CHECK(AsyncMpc(params).where() == AsyncMpc::Where::kCaller);
    return;
  }
  const int count = 8 * P::kWindowSubmits + 2 * P::kFirstSpellSubmits;
  const auto seq = testing::trot_sequence(params, count, 6);
  std::vector<MpcResult> sync;
  {
    ConvexMpc mpc(params);
    for (const MpcInput& in : seq) sync.push_back(mpc.solve(in));
  }
  AsyncMpc async(params);
  REQUIRE(async.where() == AsyncMpc::Where::kWorker);
  std::size_t next = 0;
  auto solve = [&] {
    const std::size_t i = next++;
    async.submit(seq[i], 0.025 * static_cast<double>(i + 1));
    // 1 ms of this thread's work meanwhile, as physics would be.
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(1)) {}
    const MpcResult r = async.collect();
    CHECK(r.iterations == sync[i].iterations);
    CHECK(r.objective == sync[i].objective);
    for (int k = 0; k < params.horizon_steps; ++k)
      for (Leg leg : kAllLegs) CHECK(r.plan[k][index(leg)] == sync[i].plan[k][index(leg)]);
  };
  // Every CPU kept busy by two spinning threads: this thread (or the worker,
  // never both) and the 2n spinning ones share n CPUs, so it waits for a CPU
  // about half its runnable time (less, as the scheduler favours a thread that
  // sleeps), and the solves move within a few windows.
  std::atomic<bool> stop{false};
  std::vector<std::thread> hogs;
  for (int i = 0; i < 2 * usable_cpus(); ++i)
    hogs.emplace_back([&stop] { while (!stop.load(std::memory_order_relaxed)) {} });
  while (next < static_cast<std::size_t>(6 * P::kWindowSubmits + 1) && async.where() == AsyncMpc::Where::kWorker) solve();
  stop = true;
  for (std::thread& h : hogs) h.join();
  REQUIRE(async.where() == AsyncMpc::Where::kCaller);
  const AsyncMpc::SolveCounts moved = async.solve_counts();
  CHECK(moved.on_caller == 1);
  // The spell on the caller, then the worker is tried again.
  for (int i = 1; i < P::kFirstSpellSubmits; ++i) solve();
  CHECK(async.solve_counts().on_caller == P::kFirstSpellSubmits);
  CHECK(async.solve_counts().on_worker == moved.on_worker);
  solve();
  CHECK(async.solve_counts().on_worker == moved.on_worker + 1);
  while (next < seq.size()) solve();
  const AsyncMpc::SolveCounts all = async.solve_counts();
  CHECK(all.on_worker + all.on_caller == count);
  CHECK(async.stats().solves == count);
}
