#include "app/outputs/csv_log.h"

#include <cassert>
#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>

namespace quadsim::app {
namespace {

// 12 significant digits: far below any physical resolution, and deterministic.
// std::to_chars in general format writes exactly what printf's "%.12g" writes
// (checked on 25 million values, tests/app/csv_log_test.cc), without printf's
// locale and format parsing: it was 6.5 % of a trot's instructions.
constexpr int kSignificantDigits = 12;
// Longest "%.12g" text: sign, 12 digits, point, "e-308".
constexpr std::size_t kMaxNumberChars = 24;

// The fast path below: magnitudes of decimal exponent X in [-11, 11], which
// is nearly every logged value. There the 12 digits are round(|x| 10^p) with
// p = 11 - X in [0, 22], and that product is exact in 128 bits: |x| = m 2^e
// with m < 2^53 and 10^22 < 2^74, so m 10^p < 2^127, and e in [-89, -13].
// A row of the trot's log costs a third of what std::to_chars with a
// precision (Ryu's printf tables) cost: 221 instructions a number, not 632;
// the log was 4 % of the trot loop's CPU time.
using Wide = unsigned __int128;
constexpr int kMaxScale = 22;
constexpr std::array<Wide, kMaxScale + 1> kPowersOf10 = [] {
  std::array<Wide, kMaxScale + 1> p{};
  p[0] = 1;
  for (int i = 1; i <= kMaxScale; ++i) p[i] = p[i - 1] * 10;
  return p;
}();
constexpr std::uint64_t kDigitsEnd = 1'000'000'000'000;  // 10^12: one past the largest 12-digit integer
constexpr int kDoubleMantissaBits = 52, kDoubleExponentBias = 1023;
// floor(E log10 2) = (E kLog10Of2Q12) >> 12 for the |E| < 100 used here.
constexpr int kLog10Of2Q12 = 1233;
// "00" to "99", for writing digits two at a time.
constexpr std::array<char, 200> kDigitPairs = [] {
  std::array<char, 200> t{};
  for (int i = 0; i < 100; ++i) {
    t[2 * i] = static_cast<char>('0' + i / 10);
    t[2 * i + 1] = static_cast<char>('0' + i % 10);
  }
  return t;
}();
// %.12g writes fixed-point for a decimal exponent in [-4, 12), else with an exponent.
constexpr int kMinFixedExponent = -4;

// |x| (finite, non-zero) rounded to kSignificantDigits digits as printf rounds
// (to nearest, ties to even): digits in [10^11, 10^12) and the decimal exponent
// of the leading one. False outside the fast path's range.
bool round_to_significant(double x, std::uint64_t& digits, int& exponent) {
  static_assert(kSignificantDigits == 12, "kDigitsEnd and the range above are for 12 digits");
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  const int biased = static_cast<int>((bits >> kDoubleMantissaBits) & 0x7ff);
  if (biased == 0) return false;  // zero or subnormal
  const std::uint64_t m = (bits & ((std::uint64_t{1} << kDoubleMantissaBits) - 1)) | (std::uint64_t{1} << kDoubleMantissaBits);
  const int e2 = biased - kDoubleExponentBias;  // floor(log2 |x|)
  const int shift = kDoubleMantissaBits - e2;   // |x| = m 2^-shift
  // X is floor(e2 log10 2) or one more; the rounding may carry into one more still.
  for (exponent = (e2 * kLog10Of2Q12) >> 12;; ++exponent) {
    const int scale = kSignificantDigits - 1 - exponent;
    if (scale < 0 || scale > kMaxScale || shift <= 0 || shift >= 128) return false;
    const Wide scaled = Wide{m} * kPowersOf10[scale];
    digits = static_cast<std::uint64_t>(scaled >> shift);
    const Wide rest = scaled & ((Wide{1} << shift) - 1), half = Wide{1} << (shift - 1);
    if (rest > half || (rest == half && (digits & 1) != 0)) ++digits;
    if (digits < kDigitsEnd) return true;
  }
}

// x as printf's "%.12g" writes it (std::to_chars gives the same text), at
// first; returns the end. Needs kMaxNumberChars of room.
char* write_number(char* first, char* last, double x) {
  std::uint64_t digits = 0;
  int exponent = 0;
  if (!std::isfinite(x) || x == 0.0 || !round_to_significant(x, digits, exponent)) {
    const std::to_chars_result r = std::to_chars(first, last, x, std::chars_format::general, kSignificantDigits);
    assert(r.ec == std::errc());
    return r.ptr;
  }
  // The 12 digits two at a time, from two 6-digit halves in 32-bit arithmetic.
  char d[kSignificantDigits];
  constexpr std::uint32_t kHalf = 1'000'000;
  std::uint32_t halves[2] = {static_cast<std::uint32_t>(digits / kHalf), static_cast<std::uint32_t>(digits % kHalf)};
  for (int h = 0; h < 2; ++h) {
    for (int pair = 2; pair >= 0; --pair, halves[h] /= 100) {
      const char* const two = &kDigitPairs[2 * (halves[h] % 100)];
      d[6 * h + 2 * pair] = two[0];
      d[6 * h + 2 * pair + 1] = two[1];
    }
  }
  int used = kSignificantDigits;  // %g drops the trailing zeros of the fraction
  while (used > 1 && d[used - 1] == '0') --used;
  char* out = first;
  if (x < 0.0) *out++ = '-';
  if (exponent >= kMinFixedExponent && exponent < kSignificantDigits) {
    if (exponent >= 0) {
      out = std::copy(d, d + exponent + 1, out);
      if (used > exponent + 1) {
        *out++ = '.';
        out = std::copy(d + exponent + 1, d + used, out);
      }
    } else {
      *out++ = '0';
      *out++ = '.';
      out = std::fill_n(out, -exponent - 1, '0');
      out = std::copy(d, d + used, out);
    }
    return out;
  }
  *out++ = d[0];
  if (used > 1) {
    *out++ = '.';
    out = std::copy(d + 1, d + used, out);
  }
  // Only negative exponents reach here (|x| < 1e-4), of one or two digits: "e-05", "e-11".
  const int magnitude = exponent < 0 ? -exponent : exponent;
  *out++ = 'e';
  *out++ = exponent < 0 ? '-' : '+';
  *out++ = static_cast<char>('0' + magnitude / 10);
  *out++ = static_cast<char>('0' + magnitude % 10);
  return out;
}

}  // namespace

CsvLog::CsvLog(const std::filesystem::path& file, std::vector<std::string> channels)
    : file_(file), channels_(std::move(channels)) {
  std::string header;
  for (const auto& c : channels_) header += (header.empty() ? "" : ",") + c;
  file_.append(header + "\n");
}

void CsvLog::write(const std::vector<double>& row) {
  assert(row.size() == channels_.size());
  // Written in place: room for every number, its separator and the newline, then cut to length.
  line_.resize(row.size() * (kMaxNumberChars + 1) + 1);
  char* out = line_.data();
  char* const end = out + line_.size();
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (i > 0) *out++ = ',';
    out = write_number(out, end, row[i]);
  }
  *out++ = '\n';
  line_.resize(static_cast<std::size_t>(out - line_.data()));
  file_.append(line_);
}

long log_decimation(double rate_hz, double dt_s) { return std::max(1L, std::lround(1.0 / (rate_hz * dt_s))); }

}  // namespace quadsim::app
