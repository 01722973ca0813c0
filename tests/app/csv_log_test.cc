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

  constexpr std::size_t kPerRow = 10;
  while (values.size() % kPerRow != 0) values.push_back(0.5);
  const std::filesystem::path file = scratch_dir("csv_log_format") / "log.csv";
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
      if (field != printf_12g(values[k])) {
        UNSCOPED_INFO("value " << k << ": wrote '" << field << "', printf writes '" << printf_12g(values[k]) << "'");
        ++mismatches;
      }
      ++k;
    }
  }
  CHECK(k == values.size());
  CHECK(mismatches == 0);
}

}  // namespace
}  // namespace quadsim::app
