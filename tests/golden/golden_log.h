// Golden-log regression: the cases of tests/golden/cases.txt and a channel-by-
// channel comparison of a log.csv against tests/golden/<name>.csv. Tolerances
// are per channel, chosen by the test; mismatches report actual and golden values.
#pragma once

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_paths.h"

namespace quadsim::test {

struct GoldenCase {
  std::string name;
  std::filesystem::path config;         // absolute
  std::vector<std::string> overrides;   // key=value, as load_run_config takes them
};

// The named line of tests/golden/cases.txt, its --duration and --set arguments as overrides.
inline GoldenCase golden_case(const std::string& name) {
  std::ifstream in(source_dir() / "tests/golden/cases.txt");
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string first;
    if (!(words >> first) || first[0] == '#' || first != name) continue;
    GoldenCase c;
    c.name = name;
    std::string config;
    words >> config;
    c.config = source_dir() / config;
    for (std::string w; words >> w;) {
      std::string value;
      words >> value;
      if (w == "--duration") c.overrides.push_back("duration_s=" + value);
      else if (w == "--set") c.overrides.push_back(value);
      else throw std::runtime_error("tests/golden/cases.txt: " + name + ": unknown argument " + w);
    }
    return c;
  }
  throw std::runtime_error("tests/golden/cases.txt has no case " + name);
}

struct CsvTable {
  std::vector<std::string> channels;
  std::vector<std::vector<double>> rows;
};

inline CsvTable read_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  CsvTable t;
  std::string line;
  std::getline(in, line);
  std::stringstream header(line);
  for (std::string c; std::getline(header, c, ',');) t.channels.push_back(c);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) row.push_back(std::stod(c));
    t.rows.push_back(std::move(row));
  }
  return t;
}

// Compares actual against golden; returns one line per channel that differs
// beyond tolerance(channel) (first offending row, actual, golden, worst difference).
inline std::vector<std::string> compare_logs(const CsvTable& actual, const CsvTable& golden,
                                             const std::function<double(const std::string&)>& tolerance) {
  std::vector<std::string> problems;
  if (actual.channels != golden.channels) problems.push_back("channel lists differ");
  if (actual.rows.size() != golden.rows.size())
    problems.push_back("row counts differ: actual " + std::to_string(actual.rows.size()) + ", golden " +
                       std::to_string(golden.rows.size()));
  if (!problems.empty()) return problems;
  for (std::size_t c = 0; c < golden.channels.size(); ++c) {
    const double tol = tolerance(golden.channels[c]);
    double worst = 0.0;
    std::size_t first = golden.rows.size();
    for (std::size_t r = 0; r < golden.rows.size(); ++r) {
      const double d = std::abs(actual.rows[r][c] - golden.rows[r][c]);
      if (!(d <= tol) && first == golden.rows.size()) first = r;
      if (!(d <= worst)) worst = d;
    }
    if (first == golden.rows.size()) continue;
    std::ostringstream s;
    s.precision(12);
    s << golden.channels[c] << ": row " << first << " (t = " << golden.rows[first][0] << " s) actual "
      << actual.rows[first][c] << ", golden " << golden.rows[first][c] << "; worst |diff| " << worst
      << " > tolerance " << tol;
    problems.push_back(s.str());
  }
  return problems;
}

}  // namespace quadsim::test
