// How a sweep runs: its backend, workers and the Slurm options, and how a
// point's run is called. Shared by the runner (app/sweep/sweep_run.h) and the Slurm
// backend (app/sweep/sweep_slurm.h), so neither header includes the other.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "app/sweep/sweep.h"

namespace quadsim::app {

enum class SweepBackend { kLocal, kSlurm };
// Each backend's name, as `quadsim sweep --backend` takes it (app/sweep/point_backend.h: the backends).
inline constexpr std::pair<SweepBackend, const char*> kSweepBackendNames[] = {{SweepBackend::kLocal, "local"},
                                                                             {SweepBackend::kSlurm, "slurm"}};

// Runs one point as `quadsim run BASE --out DIR --quiet --set ...` would, in
// this process, and returns run's exit code (the CLI provides it, so a point
// and a plain run are the same code path with the same exit codes); report:
// whether it writes report.html (the sweep file's `report`).
using PointRunner = std::function<int(const std::string& base, const std::filesystem::path& out_dir,
                                      const std::vector<std::string>& overrides, bool report)>;

struct SweepOptions {
  std::filesystem::path out_dir;
  SweepBackend backend = SweepBackend::kLocal;
  int jobs = 0;                  // local workers; 0 = the number of cores
  bool resume = false;           // insist that OUT holds an earlier run of a sweep
  bool wait = false;             // slurm: poll until the array ends, then aggregate
  bool quiet = false;
  SlurmOptions slurm;            // the sweep file's, with the command line's overrides applied
  std::filesystem::path quadsim; // the executable Slurm's array tasks run (absolute)
  PointRunner runner;            // how a point runs (in a worker, a forked child of the supervisor)
};

}  // namespace quadsim::app
