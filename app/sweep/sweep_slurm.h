// The Slurm backend of a sweep: the points to run, in batches (an array task
// runs points_per_task of them one after another), the tasks in as many job
// arrays as the site's MaxArraySize needs (docs/guides/slurm.md: the rule).
//
// Array <a> is OUT/slurm/sweep_<a>.sbatch and OUT/slurm/array_<a>.tasks, whose
// line k lists the point indices of task k; the task runs `quadsim sweep
// point OUT <those indices>`. The batches are made afresh from the points not
// done, so a resumed sweep submits only those. Paths are absolute, so OUT and
// the quadsim executable must be on a file system the compute nodes share.
// sbatch, squeue and scontrol are found on PATH and run without a shell;
// SLURM_CONF and the rest of the environment pass through (sbatch's default
// --export=ALL).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/sweep/sweep.h"
#include "app/sweep/point_backend.h"
#include "app/sweep/sweep_options.h"

namespace quadsim::app {

// sbatch or squeue could not do what was asked (not installed, no controller,
// a bad partition); the message is one line with Slurm's own words.
class SlurmError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A program on PATH, as a shell would find it (sbatch, squeue); "" if none.
std::string find_on_path(const std::string& name);

// What the site allows, from `scontrol show config`.
struct SlurmSiteLimits {
  int max_array_size = 1001;  // MaxArraySize: array indices 0 .. this - 1 (Slurm's default 1001)
  int max_job_count = 10000;  // MaxJobCount: jobs the controller holds at once, everyone's (default 10000)
};
// Parses `scontrol show config` text; keys it lacks keep Slurm's defaults.
SlurmSiteLimits parse_slurm_limits(const std::string& scontrol_show_config);

// Slurm's cost of one array task beyond its points (scheduling it, starting
// slurmstepd and quadsim, reading the plan): 0.95 s measured on the test
// cluster (docs/guides/slurm.md); the default batch keeps it a small share of a task.
inline constexpr double kSlurmTaskOverhead_s = 1.0;

// How a plan's points to run become tasks and arrays.
struct SlurmBatches {
  int points_per_task = 1;
  std::vector<std::vector<std::vector<int>>> arrays;  // arrays[a][task] = point indices
  std::size_t tasks() const;
};
// points_per_task 0 (unset) is chosen (docs/guides/slurm.md) from the per-task
// overhead, point_wall_s (an estimate of one point's wall time), the task's
// time limit and the queue limit (max_queued_tasks, else half of MaxJobCount).
// Throws InputError (naming slurm.points_per_task) when even one task per
// array index and the given batch cannot fit the queue limit.
SlurmBatches slurm_batches(const std::vector<int>& todo, const SlurmOptions& options, const SlurmSiteLimits& site,
                           double point_wall_s, const std::string& sweep_file);

// Array a's batch script.
std::string slurm_batch_script(const std::filesystem::path& out_dir, const std::string& name, int array, int tasks,
                               const SweepOptions& options, double timeout_s, int points_per_task);

// What can be checked before anything is written: the time limit covers the
// point timeout, paths and partition are safe in a batch script (InputError),
// sbatch is on PATH (SlurmError).
void check_slurm_submission(const std::filesystem::path& out_dir, const SweepPlan& plan, const SweepOptions& options);

// Reads the site's limits, batches the points, writes each array's script
// and task list and submits them; returns the job ids (also in
// OUT/slurm/job_id, one a line). point_wall_s: an estimate of one point's
// wall time, for the batch size. Throws SlurmError.
std::vector<std::string> submit_slurm_arrays(const std::filesystem::path& out_dir, const SweepPlan& plan,
                                             const std::vector<int>& todo, const SweepOptions& options, double point_wall_s);

// Polls squeue until the arrays have left the queue (or a stop signal came),
// printing progress from the points' records. Throws SlurmError when squeue
// keeps failing.
void wait_slurm_arrays(const std::filesystem::path& out_dir, const std::vector<std::string>& job_ids,
                       const std::vector<int>& todo, const SweepOptions& options);

// The Slurm backend (app/sweep/point_backend.h): checks, then submits the
// points as arrays of batched tasks; with options.wait, waits for them.
std::unique_ptr<PointBackend> make_slurm_backend(const SweepOptions& options);

}  // namespace quadsim::app
