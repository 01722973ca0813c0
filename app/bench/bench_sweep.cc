// `quadsim bench sweep`: how fast a sweep goes through points, with one and
// with two workers, what a point costs beyond its simulation, and (when a
// Slurm controller answers) how long Slurm takes to start a submitted task.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "app/bench/bench.h"
#include "app/outputs/output_file.h"
#include "app/config/data_dir.h"
#include "app/run/run_common.h"
#include "app/sweep/sweep.h"
#include "app/sweep/sweep_files.h"
#include "app/sweep/sweep_run.h"
#include "app/sweep/sweep_slurm.h"
#include "controllers/mpc/cpu_affinity.h"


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
  // Rounds alternate 1 and 2 workers, so both see the same machine. Every figure is a median over
  // rounds of that round's own figure (never a mean of one side against a median of the other).
  // With two CPUs or more, each round also runs one worker pinned to each of the first two: the
  // two CPUs need not be equally fast (a VM's vCPUs), and two workers can at best do what the
  // two CPUs do alone, one each.
  constexpr int kRounds = 5;
  const bool per_cpu = mpc::usable_cpus() >= 2;
  std::vector<double> walls[3], pool_overhead_s, round_point_cpu_s[3], supervisor_cpu_s[3];
  std::vector<double> pinned_walls[2];
  std::vector<double> overhead_fraction, overhead_s, report_s, cpu_s, cpu_overhead_fraction;
  struct Variant {
    int jobs;
    int cpu;  // the nth CPU of the mask the sweep is pinned to, or -1
  };
  for (int round = 0; round < kRounds; ++round)
  for (const Variant variant : {Variant{1, -1}, Variant{2, -1}, Variant{1, 0}, Variant{1, 1}}) {
    const int jobs = variant.jobs, cpu = variant.cpu;
    if (cpu >= 0 && !per_cpu) continue;
    SweepOptions options;
    options.out_dir = dir / ("round" + std::to_string(round) + "_jobs" + std::to_string(jobs) +
                             (cpu >= 0 ? "_cpu" + std::to_string(cpu) : ""));
    options.jobs = jobs;
    options.quiet = true;
    options.quadsim = self;
    options.runner = runner;
    if (cpu >= 0) {
      // The supervisor and its worker (forked meanwhile) on that CPU alone.
      const mpc::ScopedSingleCpu pin(cpu);
      if (!pin.pinned()) throw std::runtime_error("bench sweep: cannot pin to CPU " + std::to_string(cpu) + " of this process's mask");
      pinned_walls[cpu].push_back(run_sweep(plan, options).points_wall_s);
      continue;
    }
    const double self_cpu0 = process_cpu_s();
    // The points' wall time, without the aggregate's plots (serial, and not per point).
    const double wall_s = run_sweep(plan, options).points_wall_s;
    walls[jobs].push_back(wall_s);
    supervisor_cpu_s[jobs].push_back((process_cpu_s() - self_cpu0) / kPoints);
    double round_point_wall_s = 0.0, round_cpu_s = 0.0;
    int read = 0;
    for (const auto& p : plan.points) {
      const fs::path point = options.out_dir / kPointsDir / p.id();
      const auto record = read_json(point / kPointFile);
      const auto summary = read_json(point / "summary.json");
      if (!record || !summary) continue;
      ++read;
      const double point_s = (*record)["wall_s"].get<double>();
      const double point_cpu_s = (*record)["cpu_s"].get<double>();
      round_point_wall_s += point_s;
      round_cpu_s += point_cpu_s;
      if (jobs != 1) continue;
      // A point's wall time (as its supervisor measured it) minus its simulation loop's.
      const double loop_s = (*summary)["wall_time_s"].get<double>();
      overhead_s.push_back(point_s - loop_s);
      overhead_fraction.push_back((point_s - loop_s) / point_s);
      report_s.push_back(summary->value("report_wall_s", 0.0));
      cpu_s.push_back(point_cpu_s);
      // CPU beyond the loop's: the loop runs on one core, so its wall time is (at most) its CPU time.
      cpu_overhead_fraction.push_back((point_cpu_s - loop_s) / point_cpu_s);
    }
    if (read != kPoints) throw std::runtime_error("bench sweep: a point left no point.json or summary.json in " + options.out_dir.string());
    round_point_cpu_s[jobs].push_back(round_cpu_s / kPoints);
    // One worker runs the points one after another: what the round took beyond its points' own wall times.
    if (jobs == 1) pool_overhead_s.push_back((wall_s - round_point_wall_s) / kPoints);
  }
  const double wall[3] = {0.0, percentile(walls[1], 0.5), percentile(walls[2], 0.5)};
  result["rounds"] = kRounds;
  result["wall_s_1_worker"] = wall[1];
  result["wall_s_2_workers"] = wall[2];
  result["wall_s_1_worker_rounds"] = walls[1];
  result["wall_s_2_workers_rounds"] = walls[2];
  result["points_per_minute_1_worker"] = kPoints / wall[1] * 60.0;
  result["points_per_minute_2_workers"] = kPoints / wall[2] * 60.0;
  // Per round pair (1 and 2 workers back to back), then the median: one statistic on both sides.
  std::vector<double> efficiency;
  for (int r = 0; r < kRounds; ++r) efficiency.push_back(walls[1][r] / (2.0 * walls[2][r]));
  result["parallel_efficiency_2_workers"] = percentile(efficiency, 0.5);
  result["parallel_efficiency_2_workers_rounds"] = efficiency;
  if (per_cpu) {
    // Two workers' throughput against the sum of one worker's on each CPU, per round, then the median.
    std::vector<double> against_cpus, speed_ratio;
    for (int r = 0; r < kRounds; ++r) {
      against_cpus.push_back((1.0 / walls[2][r]) / (1.0 / pinned_walls[0][r] + 1.0 / pinned_walls[1][r]));
      speed_ratio.push_back(std::max(pinned_walls[0][r], pinned_walls[1][r]) / std::min(pinned_walls[0][r], pinned_walls[1][r]));
    }
    result["wall_s_1_worker_on_cpu"] = {percentile(pinned_walls[0], 0.5), percentile(pinned_walls[1], 0.5)};
    result["cpu_speed_ratio"] = percentile(speed_ratio, 0.5);
    result["parallel_efficiency_2_workers_against_each_cpu"] = percentile(against_cpus, 0.5);
  } else {
    result["wall_s_1_worker_on_cpu"] = nullptr;
    result["cpu_speed_ratio"] = nullptr;
    result["parallel_efficiency_2_workers_against_each_cpu"] = nullptr;
  }
  result["cores"] = std::thread::hardware_concurrency();
  result["pool_overhead_s_per_point_1_worker"] = percentile(pool_overhead_s, 0.5);
  result["pool_overhead_s_per_point_1_worker_rounds"] = pool_overhead_s;
  result["cpu_s_per_point_1_worker"] = percentile(round_point_cpu_s[1], 0.5);
  result["cpu_s_per_point_2_workers"] = percentile(round_point_cpu_s[2], 0.5);
  result["supervisor_cpu_s_per_point_1_worker"] = percentile(supervisor_cpu_s[1], 0.5);
  result["supervisor_cpu_s_per_point_2_workers"] = percentile(supervisor_cpu_s[2], 0.5);
  result["per_point_overhead_s_median"] = percentile(overhead_s, 0.5);
  result["per_point_overhead_fraction_median"] = percentile(overhead_fraction, 0.5);
  result["per_point_overhead_fraction_max"] = percentile(overhead_fraction, 1.0);
  // The mean counts each worker's first point, which also pays for the fork (the max, usually).
  Stats fraction;
  for (const double f : overhead_fraction) fraction.add(f);
  result["per_point_overhead_fraction_mean"] = mean_or_null(fraction);
  result["per_point_cpu_overhead_fraction_median"] = percentile(cpu_overhead_fraction, 0.5);
  result["per_point_report_s_median"] = percentile(report_s, 0.5);
  result["overhead_is"] = "a point's wall time (sent to its worker to reported back, as its supervisor measures it) minus its simulation loop's, "
                          "as a fraction of the point's: config, robot and URDF load, controller set-up, writing outputs "
                          "(report.html only with report: true); a worker's first point also pays for its fork (mean and max); cpu: the point process's user + system time (wait4) "
                          "beyond the loop's wall time; pool overhead: a 1-worker round's wall beyond its points' own; "
                          "supervisor cpu: the sweep process's own CPU per point (polling, point.json, the aggregate); "
                          "parallel efficiency: one worker's wall over twice two workers'; against each cpu: two workers' "
                          "throughput over the sum of one worker's pinned to each of the first two CPUs of the mask (whose "
                          "wall times cpu_speed_ratio compares, slower over faster)";
  result["slurm"] = slurm_latency(dir);
  fs::remove_all(dir, ec);
  return result;
}

}  // namespace quadsim::app
