// One simulation run: config in, out directory filled.
//
// The out directory receives config.resolved.yaml (every value, defaults
// included), log.csv (the time series) and summary.json (written last, so
// its presence means the run finished; it says whether the run fell or
// diverged and what produced it).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/outputs/summary.h"

#include "app/config/run_config.h"
#include "core/types.h"

namespace quadsim::app {

struct RunOptions {
  std::filesystem::path config_path;  // for provenance
  std::filesystem::path out_dir;
  bool progress = true;               // on stderr, for runs longer than a few seconds
  bool report = true;                 // report.html; off for a sweep's points unless the sweep asks
};

struct RunResult {
  Summary summary;
  bool diverged = false;
  bool fell = false;
  bool video_failed = false;  // a video was asked for and ffmpeg failed; the other outputs are written
};


// The log's channels for a robot state, names carrying their units.
std::vector<std::string> state_channels();
void append_state(const RobotState& state, std::vector<double>& row);

// Revision of the source tree the binary was built from.
const char* git_revision();

}  // namespace quadsim::app
