// The benchmark times a recorded sequence of MPC problems solved again in the
// loop's order, and says whether every solve returned what the loop's did.
#include <catch2/catch.hpp>

#include <cmath>

#include "controllers/mpc/convex_mpc.h"
#include "controllers/mpc/mpc_benchmark.h"
#include "mpc_test_problems.h"

using namespace quadsim;
using namespace quadsim::mpc;

namespace {

constexpr int kProblems = 30;
constexpr std::size_t kWarmup = 5;

// A "loop": one MPC solving a trot-like sequence in order, its results kept.
MpcRecording loop_recording(const MpcParams& params) {
  MpcRecording rec;
  rec.robot = "test";
  rec.params = params;
  rec.inputs = testing::trot_sequence(params, kProblems, 1);
  ConvexMpc loop(params);
  for (std::size_t i = 0; i < rec.inputs.size(); ++i) {
    rec.t_s.push_back(static_cast<double>(i) * params.dt_s);
    rec.loop_results.push_back(loop.solve(rec.inputs[i]));
  }
  rec.first_timed = kWarmup;
  return rec;
}

}  // namespace

TEST_CASE("MPC: benchmark times the recorded problems after the warm-up and reports the required fields", "[mpc][bench]") {
  const MpcParams params = testing::laikago_params();
  const MpcRecording rec = loop_recording(params);
  const MpcBenchmarkReport j = run_mpc_benchmark(rec, params);
  CHECK(j.problems == kProblems - static_cast<int>(kWarmup));
  CHECK(j.warmup_problems == static_cast<int>(kWarmup));
  CHECK(j.passes == 3);
  CHECK(j.fallbacks == 0);
  CHECK(j.iterations_mean > 0);
  CHECK(j.solve_ms_p50 > 0);
  CHECK(j.solve_ms_p99 >= j.solve_ms_p50);
  CHECK_FALSE(j.formulation.empty());
  CHECK(j.linear_solver == "sparse_ldl");
  CHECK(j.mass_kg == params.mass_kg);
  CHECK(j.sim_from_s == rec.t_s[kWarmup]);
  CHECK(j.sim_to_s == rec.t_s.back());
  CHECK(j.robot == "test");
  // Solved again in order on a fresh MPC, every solve is the loop's, bit for bit.
  CHECK(j.matches_loop);
  CHECK_THROWS_AS(run_mpc_benchmark(rec, params, 0), std::invalid_argument);
  MpcRecording none = rec;
  none.first_timed = none.inputs.size();
  CHECK_THROWS_AS(run_mpc_benchmark(none, params), std::invalid_argument);
}

TEST_CASE("MPC: benchmark's matches_loop is false when one solve differs from the loop's in its last bit", "[mpc][bench]") {
  const MpcParams params = testing::laikago_params();
  MpcRecording rec = loop_recording(params);
  REQUIRE(solve_in_sequence(params, rec.inputs).size() == rec.inputs.size());
  MpcResult& r = rec.loop_results[kWarmup + 3];
  for (Vec3& f : r.f_W)
    if (f.z() != 0.0) {
      f.z() = std::nextafter(f.z(), 0.0);
      break;
    }
  CHECK_FALSE(same_solution(r, solve_in_sequence(params, rec.inputs)[kWarmup + 3]));
  CHECK_FALSE(run_mpc_benchmark(rec, params, 1).matches_loop);
}
