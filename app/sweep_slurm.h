// The Slurm backend of a sweep: one job array, a task per point to run.
//
// The batch script (OUT/slurm/sweep.sbatch) runs `quadsim sweep point OUT
// $SLURM_ARRAY_TASK_ID`: the array index is the point's index, so a resumed
// sweep submits only the points that are not done (--array=3,7-9%N). Paths
// are absolute, so OUT and the quadsim executable must be on a file system
// the compute nodes share. sbatch and squeue are found on PATH and run
// without a shell; SLURM_CONF and the rest of the environment pass through
// (sbatch's default --export=ALL).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/sweep_run.h"

namespace quadsim::app {

// sbatch or squeue could not do what was asked (not installed, no controller,
// a bad partition); the message is one line with Slurm's own words.
class SlurmError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A program on PATH, as a shell would find it (sbatch, squeue); "" if none.
std::string find_on_path(const std::string& name);

// "0-3,7,9-12": indices (sorted, distinct) as a Slurm array list.
std::string slurm_array_list(const std::vector<int>& indices);

// The batch script's text.
std::string slurm_batch_script(const std::filesystem::path& out_dir, const std::string& name, const std::vector<int>& todo,
                               const SweepOptions& options, double timeout_s);

// What can be checked before anything is written: the time limit covers the
// point timeout, paths and partition are safe in a batch script (InputError),
// sbatch is on PATH (SlurmError).
void check_slurm_submission(const std::filesystem::path& out_dir, const SweepPlan& plan, const SweepOptions& options);

// Writes the script, submits it; returns the job id. Throws SlurmError.
std::string submit_slurm_array(const std::filesystem::path& out_dir, const SweepPlan& plan, const std::vector<int>& todo,
                               const SweepOptions& options);

// Polls squeue until the array has left the queue (or a stop signal came),
// printing progress from the points' records. Throws SlurmError when squeue
// keeps failing.
void wait_slurm_array(const std::filesystem::path& out_dir, const std::string& job_id, const std::vector<int>& todo,
                      const SweepOptions& options);

}  // namespace quadsim::app
