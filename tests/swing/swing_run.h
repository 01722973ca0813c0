// Runs a swing_leg config through the app, as `quadsim run` does, without plots.
#pragma once

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/run/run.h"
#include "app/config/run_config.h"
#include "app/simulation/simulation_impl.h"
#include "test_paths.h"

namespace quadsim::test {

struct SwingRun {
  nlohmann::json summary;
  std::filesystem::path out_dir;
};

inline SwingRun run_swing(const std::string& config, const std::string& scratch,
                          const std::vector<std::string>& overrides = {}) {
  std::vector<std::string> all = {"swing_leg.plots=false"};
  all.insert(all.end(), overrides.begin(), overrides.end());
  app::RunOptions o;
  o.config_path = source_dir() / config;
  o.out_dir = scratch_dir(scratch);
  o.progress = false;
  const app::RunResult r = app::run_scenario(app::load_run_config(o.config_path, all), o);
  return {r.summary, o.out_dir};
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace quadsim::test
