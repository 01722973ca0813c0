// Running a sweep: its out directory, the local pool (one of the two
// PointBackends, app/sweep/point_backend.h; its workers: sweep_workers.h)
// and the aggregate.
//
// OUT/
//   plan.json            the expanded points (what `sweep point` runs; written first)
//   points/<id>/         one run's outputs, plus point.json (how it ended) and run.stderr
//   slurm/               sweep_<a>.sbatch and array_<a>.tasks per array, the tasks' stdout/stderr, job ids
//   sweep.csv, sweep.json, sweep_*.png / .svg   the aggregate (written atomically)
//
// A point is done when its point.json exists, carries the plan's hash and was
// not interrupted; a re-run into the same OUT (or --resume) runs only the
// points that are not done. Failed points (exit code != 0, timeout, crash)
// are results: they are done and tabulated, never retried silently.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "app/sweep/sweep.h"
#include "app/sweep/point_backend.h"
#include "app/sweep/sweep_options.h"

namespace quadsim::app {

// Writes plan.json, runs the points that are not done (locally, or submits
// them to Slurm), and aggregates (local, or slurm with wait). Throws
// InputError for an unusable out directory or a failed submission, and
// OutputError when an output cannot be written.
SweepOutcome run_sweep(const SweepPlan& plan, const SweepOptions& options);

// `quadsim sweep point OUT INDEX...` (what a Slurm array task runs): runs
// the points of OUT/plan.json one after another in one worker (a forked child; a fresh one after a crash)
// (killed past the sweep's timeout_s), writes each one's point.json and
// prints one line for it on stdout. A stop signal ends the batch (the points
// not reached stay not done). Returns 0, whatever the runs did.
int run_points(const std::filesystem::path& out_dir, const std::vector<int>& indices, const PointRunner& runner);

// Rebuilds sweep.csv, sweep.json and the plots from plan.json and the point
// directories. Returns the number of points that are done.
int aggregate_sweep(const std::filesystem::path& out_dir, bool quiet);

// The points as `--dry-run` prints them: one line each.
std::string describe_points(const SweepPlan& plan);

}  // namespace quadsim::app
