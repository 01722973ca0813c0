// The benchmark runs, reports its fields and solves every problem.
#include <catch2/catch.hpp>

#include "controllers/mpc/mpc_benchmark.h"

using namespace quadsim::mpc;

TEST_CASE("MPC: benchmark reports the required fields", "[mpc][bench]") {
  const nlohmann::json j = run_mpc_benchmark(40, 1);
  for (const char* key : {"solve_ms_p50", "solve_ms_p99", "iterations_mean", "fallbacks", "problems", "formulation"}) {
    INFO(key);
    CHECK(j.contains(key));
  }
  CHECK(j["problems"] == 40);
  CHECK(j["fallbacks"] == 0);
  CHECK(j["iterations_mean"].get<double>() > 0);
  // The closed loop on the SRB model keeps the robot up (sanity of the problems).
  CHECK(j["height_rms_error_m"].get<double>() < 0.05);
  CHECK_THROWS_AS(run_mpc_benchmark(0, 1), std::invalid_argument);
}
