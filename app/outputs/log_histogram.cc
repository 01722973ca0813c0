#include "app/outputs/log_histogram.h"

#include <algorithm>
#include <cmath>

namespace quadsim::app {

const double LogHistogram::kRelativeError = std::pow(10.0, 0.5 / kBucketsPerDecade) - 1.0;

void LogHistogram::add(double x) {
  // NaN and anything below kMin land in the first bucket, as does zero.
  const double position = x > kMin ? std::log10(x / kMin) * kBucketsPerDecade : 0.0;
  const int bucket = static_cast<int>(std::clamp(position, 0.0, static_cast<double>(kBuckets - 1)));
  ++counts_[bucket];
  ++n_;
}

double LogHistogram::quantile(double p) const {
  if (n_ == 0) return 0.0;
  const double last = static_cast<double>(n_ - 1);
  const auto rank = static_cast<std::int64_t>(std::clamp(p * last, 0.0, last));
  std::int64_t below = 0;
  int bucket = 0;
  for (; bucket < kBuckets - 1; ++bucket) {
    below += counts_[bucket];
    if (below > rank) break;
  }
  return kMin * std::pow(10.0, (bucket + 0.5) / kBucketsPerDecade);
}

}  // namespace quadsim::app
