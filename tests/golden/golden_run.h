// Running a golden case (tests/golden/cases.txt) and comparing its log with
// tests/golden/<name>.csv; tolerances come per channel from its unit suffix.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "app/run/run.h"
#include "app/config/run_config.h"
#include "app/simulation/simulation_impl.h"
#include "golden_log.h"

namespace quadsim::test {

// (suffix, tolerance) pairs, first match wins; "time_s" and unknown channels
// fall back to exact_tolerance.
using SuffixTolerances = std::vector<std::pair<std::string, double>>;

inline double tolerance_by_suffix(const std::string& channel, const SuffixTolerances& table, double exact_tolerance) {
  for (const auto& [suffix, tol] : table)
    if (channel.size() >= suffix.size() && channel.compare(channel.size() - suffix.size(), suffix.size(), suffix) == 0)
      return tol;
  return exact_tolerance;
}

struct GoldenOutcome {
  app::RunResult result;
  std::vector<std::string> problems;  // empty when the log matches
};

// Runs the case into scratch_dir(scratch) and compares it with its golden log.
inline GoldenOutcome run_golden_case(const std::string& name, const std::string& scratch,
                                     const std::function<double(const std::string&)>& tolerance) {
  const GoldenCase c = golden_case(name);
  app::RunOptions o;
  o.config_path = c.config;
  o.out_dir = scratch_dir(scratch);
  o.progress = false;
  GoldenOutcome out{app::run_scenario(app::load_run_config(c.config, c.overrides), o), {}};
  const auto golden_file = source_dir() / "tests/golden" / (c.name + ".csv");
  if (!std::filesystem::exists(golden_file)) {
    out.problems.push_back(golden_file.string() + " is missing; run scripts/regenerate_golden.sh " + name);
    return out;
  }
  out.problems = compare_logs(read_csv(o.out_dir / "log.csv"), read_csv(golden_file), tolerance);
  return out;
}

}  // namespace quadsim::test
