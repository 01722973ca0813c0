// The files of a sweep's out directory (app/sweep/sweep_run.h lists them), shared
// by the runner, the Slurm backend and the aggregate.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/outputs/summary.h"

namespace quadsim::app {

inline constexpr const char* kPlanFile = "plan.json";
inline constexpr const char* kPointFile = "point.json";
inline constexpr const char* kPointsDir = "points";

// A file's text, or nullopt when it cannot be read.
std::optional<std::string> read_text(const std::filesystem::path& file);
// A JSON file, or nullopt when it is missing or not whole JSON (a point killed mid-write has none).
std::optional<Summary> read_json(const std::filesystem::path& file);
// OUT/plan.json, every field checked (types, point ids: index and hash, so no
// id can name a folder outside OUT/points); InputError when OUT is not a
// sweep's out directory or its plan is not whole.
Summary load_plan(const std::filesystem::path& out_dir);

// A point's folder as the resume and the aggregate see it.
enum class PointState {
  kNotRun,       // no point.json
  kInterrupted,  // stopped by the sweep or a signal: run again
  kDamaged,      // point.json or summary.json cut, missing or not JSON: run again (damage says why)
  kRetry,        // failed for the machine's reasons (output_failed, video_failed, killed by SIGKILL, could not
                 // start): a result in the table, run again by the next sweep
  kDone,         // a result: ok, fell, diverged, bad_input, timeout, crashed, error
};

struct PointRead {
  PointState state = PointState::kNotRun;
  Summary record;                  // point.json (kRetry, kDone; kInterrupted when readable)
  std::optional<Summary> summary;  // summary.json, when the record says the run wrote one
  std::string damage;              // kDamaged: what is wrong, one line
  // Set (with kDamaged) when a file is whole JSON but of the wrong shape or a
  // field of the wrong type: "<file>: <key>: value ..., expected ...". The
  // aggregate refuses it as bad input (exit 2); the next sweep runs the point again.
  std::string bad_input;
};

// Reads OUT/points/<id>/point.json and summary.json of a plan point (as load_plan checked it).
PointRead read_point(const std::filesystem::path& out_dir, const Summary& plan_point);

// Whether the next sweep runs the point (again).
inline bool needs_run(const PointRead& p) { return p.state != PointState::kDone; }

}  // namespace quadsim::app
