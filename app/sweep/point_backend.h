// Where a sweep's points run. run_sweep (app/sweep/sweep_run.h) writes the
// plan and finds the points not done; a backend runs them, or submits them to
// be run, each through the same point supervisor (`quadsim sweep point`'s code
// path), so a point's outputs and point.json are the same whichever backend
// ran it; the sweep then aggregates. Two implementations: the local pool
// (app/sweep/sweep_run.cc) and Slurm job arrays (app/sweep/sweep_slurm.cc). A
// new backend is a class implementing PointBackend, a name in SweepBackend
// (app/sweep/sweep_options.h) and a case in make_point_backend.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/outputs/summary.h"
#include "app/sweep/sweep.h"
#include "app/sweep/sweep_options.h"

namespace quadsim::app {

// What a sweep did, for its exit code and its last line.
struct SweepOutcome {
  int points = 0;
  int skipped = 0;     // already done
  int ran = 0;
  int failed = 0;      // ran and exited non-zero (fell, diverged, crashed, timed out)
  int interrupted_by = 0;  // the stop signal that ended the sweep, 0 if none
  std::string slurm_job_id;  // slurm backend
  double points_wall_s = 0.0;  // local: from the first point's start to the last one's end (no aggregate)
};

// The points a backend is given: those of the plan that are not done.
struct PointsToRun {
  std::filesystem::path out_dir;  // absolute; holds plan.json already
  const SweepPlan& plan;
  const Summary& plan_json;       // plan.json's content
  std::vector<int> todo;          // plan indices, not empty
  double done_wall_s_mean = 0.0;  // mean wall time of the points already done; 0 when none is
};

class PointBackend {
 public:
  virtual ~PointBackend() = default;
  // "local", "slurm": what the sweep's first line says it runs on.
  virtual const char* name() const = 0;
  // What can be checked before anything is written (throws InputError, or the
  // backend's own error for a missing system).
  virtual void check(const std::filesystem::path& out_dir, const SweepPlan& plan) const = 0;
  // Runs or submits the points; sets outcome's ran, failed, interrupted_by and
  // its backend's fields. Returns whether the points have ended (the sweep then
  // aggregates), false when they were submitted and not waited for.
  virtual bool run(const PointsToRun& points, SweepOutcome& outcome) = 0;
};

// The backend options.backend names, with those options.
std::unique_ptr<PointBackend> make_point_backend(const SweepOptions& options);

}  // namespace quadsim::app
