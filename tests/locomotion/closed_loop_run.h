// A closed-loop run through the app, for the locomotion tests: a shipped config
// with --set overrides (plots off), its summary and its log.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "app/run/run.h"
#include "app/config/run_config.h"
#include "app/simulation/simulation_impl.h"
#include "golden_log.h"
#include "test_paths.h"

namespace quadsim::test {

struct Run {
  nlohmann::json summary;
  CsvTable log;
  std::vector<double> column(const std::string& name) const {
    const auto it = std::find(log.channels.begin(), log.channels.end(), name);
    REQUIRE(it != log.channels.end());
    const auto i = static_cast<std::size_t>(it - log.channels.begin());
    std::vector<double> out;
    for (const auto& r : log.rows) out.push_back(r[i]);
    return out;
  }
};

// Runs configs/<config> into the scratch directory `scratch`.
inline Run run(const std::string& config, std::vector<std::string> overrides, const std::string& scratch) {
  overrides.push_back("locomotion.plots=false");
  app::RunOptions o;
  o.config_path = source_dir() / "configs" / config;
  o.out_dir = scratch_dir(scratch);
  o.progress = false;
  Run r;
  r.summary = app::run_scenario(app::load_run_config(o.config_path, overrides), o).summary;
  r.log = read_csv(o.out_dir / "log.csv");
  return r;
}

}  // namespace quadsim::test
