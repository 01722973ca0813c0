// Golden-log regression of law (ii) on the analytic plant, 2 s (tests/golden/cases.txt,
// regenerated only by scripts/regenerate_golden.sh).
#include <catch2/catch.hpp>

#include "golden/golden_log.h"
#include "swing_run.h"

using namespace quadsim;

namespace {

// Per-channel tolerances by unit suffix. The analytic plant is deterministic;
// these absorb another compiler's or libm's rounding (the log keeps 12 digits),
// and are far below anything physical (the foot error itself is ~1e-5 m).
constexpr double kAngleTol_rad = 1e-9;
constexpr double kRateTol_rps = 1e-7;       // rates carry the Kd-scaled transient
constexpr double kAccelTol_rps2 = 1e-7;     // reference accelerations: closed form, ~4 rad/s^2
constexpr double kTorqueTol_Nm = 1e-7;      // M Kd e' amplifies rounding of e' by ~10
constexpr double kPositionTol_m = 1e-10;
constexpr double kFlagTol = 0.5;            // booleans must agree exactly
constexpr double kTimeTol_s = 1e-12;

double tolerance(const std::string& channel) {
  auto ends = [&](const char* s) {
    const std::string suffix(s);
    return channel.size() >= suffix.size() && channel.compare(channel.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (channel == "time_s") return kTimeTol_s;
  if (ends("_rps2")) return kAccelTol_rps2;
  if (ends("_rad")) return kAngleTol_rad;
  if (ends("_rps")) return kRateTol_rps;
  if (ends("_Nm")) return kTorqueTol_Nm;
  if (ends("_m")) return kPositionTol_m;
  if (ends("_bool")) return kFlagTol;
  return 0.0;  // an unknown channel must match exactly
}

}  // namespace

TEST_CASE("swing: golden log of law (ii) on the analytic plant, 2 s", "[swing][golden]") {
  const test::GoldenCase c = test::golden_case("swing_leg_analytic");
  app::RunOptions o;
  o.config_path = c.config;
  o.out_dir = test::scratch_dir("swing_golden");
  o.progress = false;
  const app::RunResult r = app::run_scenario(app::load_run_config(c.config, c.overrides), o);
  REQUIRE_FALSE(r.diverged);
  const auto golden_file = test::source_dir() / "tests/golden" / (c.name + ".csv");
  REQUIRE(std::filesystem::exists(golden_file));
  const auto problems = test::compare_logs(test::read_csv(o.out_dir / "log.csv"), test::read_csv(golden_file), tolerance);
  for (const auto& p : problems) UNSCOPED_INFO(p);
  CHECK(problems.empty());
}
