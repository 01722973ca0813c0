// Golden-log regression of law (ii) on the analytic plant, 2 s (tests/golden/cases.txt,
// regenerated only by scripts/regenerate_golden.sh).
#include <catch2/catch.hpp>

#include "golden/golden_run.h"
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
  if (channel == "time_s") return kTimeTol_s;
  return test::tolerance_by_suffix(channel,
                                   {{"_rps2", kAccelTol_rps2}, {"_rad", kAngleTol_rad}, {"_rps", kRateTol_rps},
                                    {"_Nm", kTorqueTol_Nm}, {"_m", kPositionTol_m}, {"_bool", kFlagTol}},
                                   0.0);  // an unknown channel must match exactly
}

}  // namespace

TEST_CASE("swing: golden log of law (ii) on the analytic plant, 2 s", "[swing][golden]") {
  const test::GoldenOutcome g = test::run_golden_case("swing_leg_analytic", "swing_golden", tolerance);
  REQUIRE_FALSE(g.result.diverged);
  for (const auto& p : g.problems) UNSCOPED_INFO(p);
  CHECK(g.problems.empty());
}
