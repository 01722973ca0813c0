// The benchmark runs, reports its fields and solves every problem.
#include <catch2/catch.hpp>

#include "controllers/mpc/mpc_benchmark.h"

using namespace quadsim::mpc;

TEST_CASE("MPC: benchmark reports the required fields", "[mpc][bench]") {
  const MpcBenchmarkReport j = run_mpc_benchmark(40, 1);
  CHECK(j.problems == 40);
  CHECK(j.passes == 3);
  CHECK(j.fallbacks == 0);
  CHECK(j.iterations_mean > 0);
  CHECK(j.solve_ms_p50 > 0);
  CHECK(j.solve_ms_p99 >= j.solve_ms_p50);
  CHECK_FALSE(j.formulation.empty());
  CHECK(j.linear_solver == "sparse_ldl");
  // The closed loop on the SRB model keeps the robot up (sanity of the problems).
  CHECK(j.height_rms_error_m < 0.05);
  CHECK_THROWS_AS(run_mpc_benchmark(0, 1), std::invalid_argument);
}
