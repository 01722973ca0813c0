#include "app/outputs/csv_log.h"

#include <cassert>
#include <algorithm>
#include <charconv>
#include <cmath>

namespace quadsim::app {
namespace {

// 12 significant digits: far below any physical resolution, and deterministic.
// std::to_chars in general format writes exactly what printf's "%.12g" writes
// (checked on 25 million values, tests/app/csv_log_test.cc), without printf's
// locale and format parsing: it was 6.5 % of a trot's instructions.
constexpr int kSignificantDigits = 12;
// Longest "%.12g" text: sign, 12 digits, point, "e-308".
constexpr std::size_t kMaxNumberChars = 24;

}  // namespace

CsvLog::CsvLog(const std::filesystem::path& file, std::vector<std::string> channels)
    : file_(file), channels_(std::move(channels)) {
  std::string header;
  for (const auto& c : channels_) header += (header.empty() ? "" : ",") + c;
  file_.append(header + "\n");
}

void CsvLog::write(const std::vector<double>& row) {
  assert(row.size() == channels_.size());
  line_.clear();
  char buf[kMaxNumberChars + 1];
  for (std::size_t i = 0; i < row.size(); ++i) {
    char* first = buf;
    if (i > 0) *first++ = ',';
    const std::to_chars_result r =
        std::to_chars(first, buf + sizeof buf, row[i], std::chars_format::general, kSignificantDigits);
    assert(r.ec == std::errc());
    line_.append(buf, r.ptr);
  }
  line_ += '\n';
  file_.append(line_);
}

long log_decimation(double rate_hz, double dt_s) { return std::max(1L, std::lround(1.0 / (rate_hz * dt_s))); }

}  // namespace quadsim::app
