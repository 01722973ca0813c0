// The log's number format (app/outputs/csv_log.h): std::to_chars must write what
// printf's "%.12g" wrote, byte for byte, so logs and goldens keep their text.
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "app/outputs/csv_log.h"
#include "test_paths.h"

using quadsim::test::scratch_dir;

namespace quadsim::app {
namespace {

std::string printf_12g(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", x);
  return buf;
}

// Writes `values` through a CsvLog, reads them back and counts the fields that
// differ from printf's "%.12g" (each one reported).
std::size_t mismatches_with_printf(std::vector<double> values, const std::string& name) {
  constexpr std::size_t kPerRow = 10;
  while (values.size() % kPerRow != 0) values.push_back(0.5);
  const std::filesystem::path file = scratch_dir(name) / "log.csv";
  std::vector<std::string> channels;
  for (std::size_t i = 0; i < kPerRow; ++i) channels.push_back("c" + std::to_string(i));
  {
    CsvLog log(file, channels);
    for (std::size_t r = 0; r < values.size(); r += kPerRow)
      log.write(std::vector<double>(values.begin() + r, values.begin() + r + kPerRow));
  }
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // header
  std::size_t k = 0, mismatches = 0;
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) {
      if (k >= values.size() || field != printf_12g(values[k])) {
        UNSCOPED_INFO("value " << k << ": wrote '" << field << "', printf writes '"
                               << (k < values.size() ? printf_12g(values[k]) : std::string("nothing")) << "'");
        ++mismatches;
      }
      ++k;
    }
  }
  if (k != values.size()) ++mismatches;
  return mismatches;
}

// CsvLog rounds most numbers itself (decimal exponents -11 to 11, in 128-bit
// integers): these are where its rounding could part from printf's.
TEST_CASE("csv log: numbers at rounding ties, carries and decade edges are written as printf's %.12g writes them", "[csv]") {
  std::vector<double> values;
  // Exact ties at the 13th digit (x 10^(11 - X) = n + 1/2, dyadic): printf rounds them to even.
  for (double tie : {123456789012.5, 123456789013.5, 999999999999.5, 12345678901.25, 12345678902.75, 1234567890.125,
                     1234567890.375, 123456789.0625, 100000000000.5, 100000000001.5})
    values.push_back(tie);
  // Dyadic numbers with short binary mantissas: many end in a 5 at the 13th digit.
  std::mt19937_64 rng(11);
  for (int k = 1; k <= 40; ++k)
    for (int i = 0; i < 500; ++i)
      values.push_back(std::ldexp(static_cast<double>(rng() >> (64 - 44)), -k));
  // Every decade the fast path covers, and beyond it: powers of ten, their
  // neighbours, and the numbers that round up into the next decade (9.99...95).
  for (int x = -14; x <= 14; ++x) {
    const double p = std::pow(10.0, x);
    for (double v : {p, 9.9999999999995 * p, 9.99999999999949 * p, 9.9999999999996 * p, 5.00000000000005 * p}) {
      double below = v, above = v;
      for (int step = 0; step < 4; ++step) {
        values.push_back(below);
        values.push_back(above);
        values.push_back(-above);
        below = std::nextafter(below, 0.0);
        above = std::nextafter(above, 2.0 * above);
      }
    }
  }
  CHECK(mismatches_with_printf(values, "csv_log_ties") == 0);
}

TEST_CASE("csv log: every number is written as printf's %.12g writes it", "[csv]") {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> values = {0.0, -0.0, 1.0, -1.0, 0.1, 1e-5, 1e-4, 1e11, 1e12, 123456789012.5, 999999999999.5,
                                5e-324, std::numeric_limits<double>::min(), std::numeric_limits<double>::max(),
                                kInf, -kInf, std::nan(""), -std::nan("")};
  // Decades a log holds, and raw bit patterns for everything else.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> decade(-30, 30);
  for (int i = 0; i < 40000; ++i) values.push_back(mantissa(rng) * std::pow(10.0, decade(rng)));
  for (int i = 0; i < 10000; ++i) values.push_back(std::bit_cast<double>(static_cast<std::uint64_t>(rng())));
  // Physical magnitudes (the fast path's range) with full 53-bit mantissas.
  std::uniform_int_distribution<int> near_decade(-12, 12);
  for (int i = 0; i < 200000; ++i) values.push_back(mantissa(rng) * std::pow(10.0, near_decade(rng)));
  CHECK(mismatches_with_printf(values, "csv_log_format") == 0);
}

}  // namespace
}  // namespace quadsim::app
