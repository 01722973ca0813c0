// `quadsim bench sweep`: how fast a sweep goes through points, with one and
// with two workers, what a point costs beyond its simulation, and (when a
// Slurm controller answers) how long Slurm takes to start a submitted task.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "app/bench.h"
#include "app/output_file.h"
#include "app/data_dir.h"
#include "app/run_common.h"
#include "app/sweep.h"
#include "app/sweep_files.h"
#include "app/sweep_run.h"
#include "app/sweep_slurm.h"


namespace quadsim::app {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr int kPoints = 8;              // 4 commanded speeds x 2 seeds
constexpr double kPointDuration_s = 5.0;  // the "5 s trot point"
constexpr double kSlurmDeadline_s = 60.0;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Submission to the first instant the task runs, for a one-task array; null with the reason when no cluster answers.
Json slurm_latency(const fs::path& dir) {
  const std::string sbatch = find_on_path("sbatch");
  if (sbatch.empty()) return {{"submit_to_first_task_s", nullptr}, {"why_not", "sbatch not on PATH"}};
  const fs::path stamp = dir / "slurm_started";
  const fs::path script = dir / "latency.sbatch";
  write_file_atomically(script, "#!/bin/bash\n#SBATCH --array=0-0\n#SBATCH --time=1\n#SBATCH --mem=64M\n#SBATCH --output=/dev/null\n"
                                "touch '" + stamp.string() + "'\n");
  const auto t0 = std::chrono::steady_clock::now();
  const ChildResult r = run_child({sbatch, "--parsable", script.string()}, kSlurmDeadline_s,
                                  {dir / "sbatch.stdout", dir / "sbatch.stderr"});
  if (!r.started || r.timed_out || !WIFEXITED(r.status) || WEXITSTATUS(r.status) != 0)
    return {{"submit_to_first_task_s", nullptr},
            {"why_not", "sbatch failed: " + read_text(dir / "sbatch.stderr").value_or(r.error)}};
  while (!fs::exists(stamp) && seconds_since(t0) < kSlurmDeadline_s)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (!fs::exists(stamp)) return {{"submit_to_first_task_s", nullptr}, {"why_not", "the task did not start within 60 s"}};
  return {{"submit_to_first_task_s", seconds_since(t0)}};
}

}  // namespace

Summary bench_sweep(const PointRunner& runner) {
  char tmpl[] = "/tmp/quadsim_bench_sweep.XXXXXX";
  if (::mkdtemp(tmpl) == nullptr) throw std::runtime_error("bench sweep: cannot create a temporary directory");
  const fs::path dir = tmpl;
  const fs::path file = dir / "bench.yaml";
  // Plots off: a point's plots are post-processing, not the per-point overhead measured here.
  write_file_atomically(file, "base: " + (data_dir() / "configs/trot.yaml").string() +
                                  "\nset: [duration_s=" + std::to_string(static_cast<int>(kPointDuration_s)) +
                                  ", locomotion.plots=false, estimation.velocity_noise_mps=0.01]\n"
                                  "axes: [{key: 'locomotion.commands[1].vx_mps', values: [0.3, 0.5, 0.7, 0.9]}]\n"
                                  "seeds: 2\nmetrics: [vx_mean_mps]\n");
  const SweepPlan plan = load_sweep(file);
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  Json result;
  result["points"] = kPoints;
  result["point"] = "configs/trot.yaml, 5 s, plots off";
  // Rounds alternate 1 and 2 workers, so both see the same machine; medians over rounds.
  constexpr int kRounds = 3;
  std::vector<double> walls[3];
  std::vector<double> overhead_fraction, overhead_s;
  double mean_loop_s = 0.0;
  std::vector<double> report_s, setup_fraction;
  for (int round = 0; round < kRounds; ++round)
  for (const int jobs : {1, 2}) {
    SweepOptions options;
    options.out_dir = dir / ("round" + std::to_string(round) + "_jobs" + std::to_string(jobs));
    options.jobs = jobs;
    options.quiet = true;
    options.quadsim = self;
    options.runner = runner;
    // The points' wall time, without the aggregate's plots (serial, and not per point).
    walls[jobs].push_back(run_sweep(plan, options).points_wall_s);
    if (jobs == 1) {
      // A point's wall time (as its supervisor measured it) minus its simulation loop's.
      for (const auto& p : plan.points) {
        const fs::path point = options.out_dir / kPointsDir / p.id();
        const auto record = read_json(point / kPointFile);
        const auto summary = read_json(point / "summary.json");
        if (!record || !summary) continue;
        const double point_s = (*record)["wall_s"].get<double>();
        const double loop_s = (*summary)["wall_time_s"].get<double>();
        overhead_s.push_back(point_s - loop_s);
        report_s.push_back(summary->value("report_wall_s", 0.0));
        setup_fraction.push_back((point_s - loop_s - report_s.back()) / point_s);
        mean_loop_s += loop_s / (kPoints * kRounds);
        overhead_fraction.push_back((point_s - loop_s) / point_s);
      }
    }
  }
  const double wall[3] = {0.0, percentile(walls[1], 0.5), percentile(walls[2], 0.5)};
  result["rounds"] = kRounds;
  result["wall_s_1_worker"] = wall[1];
  result["wall_s_2_workers"] = wall[2];
  result["points_per_minute_1_worker"] = kPoints / wall[1] * 60.0;
  result["points_per_minute_2_workers"] = kPoints / wall[2] * 60.0;
  result["parallel_efficiency_2_workers"] = wall[1] / (2.0 * wall[2]);
  result["cores"] = std::thread::hardware_concurrency();
  // What the pool itself adds per point (the supervisor process, polling), beyond the points' own wall time.
  double points_s = 0.0;
  for (const double o : overhead_s) points_s += o;
  result["wall_s_1_worker_rounds"] = walls[1];
  result["wall_s_2_workers_rounds"] = walls[2];
  result["pool_overhead_s_per_point_1_worker"] = wall[1] / kPoints - (points_s / std::max<std::size_t>(1, overhead_s.size()) +
                                                              mean_loop_s);
  result["per_point_overhead_s_median"] = percentile(overhead_s, 0.5);
  result["per_point_overhead_fraction_median"] = percentile(overhead_fraction, 0.5);
  result["per_point_overhead_fraction_max"] = percentile(overhead_fraction, 1.0);
  result["per_point_report_s_median"] = percentile(report_s, 0.5);
  result["per_point_start_load_setup_fraction_median"] = percentile(setup_fraction, 0.5);
  result["overhead_is"] = "a point's wall time (fork to exit, as its supervisor measures it) minus its simulation loop's, "
                          "as a fraction of the point's: process start, config, robot and URDF load, controller set-up, "
                          "writing outputs and report.html; start_load_setup leaves out the report";
  result["slurm"] = slurm_latency(dir);
  fs::remove_all(dir, ec);
  return result;
}

}  // namespace quadsim::app
