// Golden regression of 3 s of trot (tests/golden/cases.txt, regenerated only by
// scripts/regenerate_golden.sh) and bit-identical repeat runs, MPC on one thread or two.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "app/run/run.h"
#include "app/config/run_config.h"
#include "app/simulation/simulation_impl.h"
#include "golden_run.h"
#include "test_paths.h"

using namespace quadsim;

namespace {

// Per-channel tolerances by unit suffix. The run is deterministic on one machine
// (the determinism test below demands bit-identical logs); these absorb another
// compiler's or libm's rounding, which the closed loop (contacts, Ipopt) amplifies
// over 3 s, while a changed controller or model moves these channels by far more.
constexpr double kTimeTol_s = 1e-9;
constexpr double kPositionTol_m = 2e-3;
constexpr double kAngleTol_rad = 1e-2;
constexpr double kRateTol_rps = 0.1;       // joint and body rates, also m/s for *_mps
constexpr double kTorqueTol_Nm = 2.0;
constexpr double kForceTol_N = 10.0;
constexpr double kIterationTol = 3.0;      // Ipopt iterations: rounding can cost a few
constexpr double kFlagTol = 0.5;           // contact and phase flags must agree

double tolerance(const std::string& channel) {
  if (channel == "time_s") return kTimeTol_s;
  return test::tolerance_by_suffix(channel,
                                   {{"_count", kIterationTol}, {"_rad", kAngleTol_rad}, {"_rps", kRateTol_rps},
                                    {"_mps", kRateTol_rps}, {"_Nm", kTorqueTol_Nm}, {"_N", kForceTol_N},
                                    {"_m", kPositionTol_m}, {"_bool", kFlagTol}},
                                   0.0);  // an unknown channel must match exactly
}

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string run_log(const std::string& scratch, std::vector<std::string> overrides) {
  app::RunOptions o;
  o.config_path = test::source_dir() / "configs/trot.yaml";
  o.out_dir = test::scratch_dir(scratch);
  o.progress = false;
  overrides.push_back("locomotion.plots=false");
  app::run_scenario(app::load_run_config(o.config_path, overrides), o);
  return read(o.out_dir / "log.csv");
}

}  // namespace

TEST_CASE("trot: golden log of 3 s", "[closed-loop][golden]") {
  const test::GoldenOutcome g = test::run_golden_case("trot_3s", "trot_golden", tolerance);
  REQUIRE_FALSE(g.result.fell);
  for (const auto& p : g.problems) UNSCOPED_INFO(p);
  CHECK(g.problems.empty());
}

TEST_CASE("trot: identical runs give bit-identical logs, also with the MPC on a second thread",
          "[closed-loop][determinism]") {
  const std::vector<std::string> args = {"duration_s=2", "log.rate_hz=1000"};
  const std::string a = run_log("trot_det_a", args);
  CHECK(a == run_log("trot_det_b", args));
  std::vector<std::string> async = args;
  async.push_back("locomotion.mpc.async=true");
  const std::string c = run_log("trot_det_async_a", async);
  CHECK(c == run_log("trot_det_async_b", async));
  CHECK(c != a);  // the one-period latency does change the motion
}
