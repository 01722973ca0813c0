// The files of a sweep's out directory (app/sweep_run.h lists them), shared
// by the runner, the Slurm backend and the aggregate.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "app/summary.h"

namespace quadsim::app {

inline constexpr const char* kPlanFile = "plan.json";
inline constexpr const char* kPointFile = "point.json";
inline constexpr const char* kPointsDir = "points";

// A file's text, or nullopt when it cannot be read.
std::optional<std::string> read_text(const std::filesystem::path& file);
// A JSON file, or nullopt when it is missing or not whole JSON (a point killed mid-write has none).
std::optional<Summary> read_json(const std::filesystem::path& file);
// OUT/plan.json; InputError when OUT is not a sweep's out directory.
Summary load_plan(const std::filesystem::path& out_dir);

}  // namespace quadsim::app
