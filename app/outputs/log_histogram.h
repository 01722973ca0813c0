// Quantiles of a run's positive samples (MPC solve times) in constant memory,
// however long the run: a count per log-spaced bucket instead of every sample.
#pragma once

#include <array>
#include <cstdint>

namespace quadsim::app {

// Buckets of equal width in log10, kBucketsPerDecade per decade over
// [kMin, kMax); samples below kMin (zero included) count in the first bucket,
// samples at or above kMax in the last. quantile(p) is the geometric centre of
// the bucket holding the sample of rank floor(p (n - 1)) (0-based, as
// app::percentile picks it), so for samples inside [kMin, kMax) it is within a
// factor kRelativeError of that sample: 10^(1 / (2 * 200)) - 1 = 0.58 %.
class LogHistogram {
 public:
  static constexpr double kMin = 1e-7;  // s: 0.1 us, below any solve clock's resolution
  static constexpr double kMax = 1e3;   // s: longer than any run's timeout
  static constexpr int kBucketsPerDecade = 200;
  static constexpr int kDecades = 10;   // log10(kMax / kMin)
  static constexpr int kBuckets = kBucketsPerDecade * kDecades;
  static const double kRelativeError;   // 10^(1 / (2 kBucketsPerDecade)) - 1

  void add(double x);
  std::int64_t count() const { return n_; }
  // 0 when empty (as app::percentile); p is clamped to [0, 1].
  double quantile(double p) const;

 private:
  std::array<std::int64_t, kBuckets> counts_{};
  std::int64_t n_ = 0;
};

}  // namespace quadsim::app
