// The constant-memory quantiles of a run's MPC solve times (app/outputs/log_histogram.h)
// against the exact ones over every sample (app::percentile).
#include <catch2/catch.hpp>

#include <limits>
#include <random>
#include <vector>

#include "app/outputs/log_histogram.h"
#include "app/run/run_common.h"

using namespace quadsim;

namespace {
// The header's documented precision, plus rounding in pow/log10 at a bucket edge.
const double kQuantileRelativeTolerance = app::LogHistogram::kRelativeError + 1e-12;
}  // namespace

TEST_CASE("log-histogram quantiles are within their stated precision of the exact ones", "[summary][soak]") {
  std::mt19937_64 rng(7);
  // Solve times spread over three decades, as a trot's cold and warm starts are.
  std::lognormal_distribution<double> solve_s(std::log(2e-3), 1.0);
  app::LogHistogram histogram;
  std::vector<double> samples;
  for (int i = 0; i < 200000; ++i) {
    const double x = solve_s(rng);
    histogram.add(x);
    samples.push_back(x);
  }
  REQUIRE(histogram.count() == static_cast<std::int64_t>(samples.size()));
  for (double p : {0.0, 0.01, 0.1, 0.5, 0.9, 0.99, 0.999, 1.0}) {
    INFO("p = " << p);
    const double exact = app::percentile(samples, p);
    CHECK(std::abs(histogram.quantile(p) / exact - 1.0) <= kQuantileRelativeTolerance);
  }
  CHECK(app::LogHistogram::kRelativeError < 0.006);  // what the summary's documentation promises
}

TEST_CASE("log-histogram edge cases: empty, one sample, out of range", "[summary][soak]") {
  app::LogHistogram h;
  CHECK(h.quantile(0.5) == 0.0);  // as app::percentile of no samples
  h.add(3e-3);
  CHECK(std::abs(h.quantile(0.0) / 3e-3 - 1.0) <= kQuantileRelativeTolerance);
  CHECK(std::abs(h.quantile(1.0) / 3e-3 - 1.0) <= kQuantileRelativeTolerance);
  // Outside [kMin, kMax): clamped into the end buckets, never out of the array.
  app::LogHistogram edges;
  edges.add(0.0);
  edges.add(-1.0);
  edges.add(std::numeric_limits<double>::quiet_NaN());
  edges.add(1e9);
  CHECK(edges.count() == 4);
  CHECK(edges.quantile(0.0) < 2.0 * app::LogHistogram::kMin);
  CHECK(edges.quantile(1.0) > 0.5 * app::LogHistogram::kMax);
}
