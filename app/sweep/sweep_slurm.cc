#include "app/sweep/sweep_slurm.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

#include "app/outputs/output_file.h"
#include "app/run/run.h"
#include "app/run/run_common.h"
#include "app/sweep/sweep_files.h"
#include "core/input_error.h"

namespace quadsim::app {
namespace {

namespace fs = std::filesystem;

constexpr double kSbatchDeadline_s = 60.0;
constexpr double kSqueueDeadline_s = 30.0;
constexpr auto kPollPeriod = std::chrono::seconds(1);
// squeue failing this many times in a row means the controller is gone.
constexpr int kMaxSqueueFailures = 30;
// A task's Slurm time limit leaves this much beyond the point's own timeout
// (start-up, writing point.json), so Slurm never kills a point the
// supervisor would have recorded.
constexpr double kTimeMargin_s = 60.0;

}  // namespace

std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(ss, dir, ':');) {
    if (dir.empty()) dir = ".";
    const fs::path candidate = fs::path(dir) / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

namespace {

std::string first_line(const std::string& text) {
  const auto end = text.find('\n');
  return end == std::string::npos ? text : text.substr(0, end);
}

// A command's messages as one line: its distinct lines joined by "; ".
std::string one_line(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && std::find(lines.begin(), lines.end(), line) == lines.end()) lines.push_back(line);
  std::string joined;
  for (const auto& l : lines) joined += (joined.empty() ? "" : "; ") + l;
  return joined;
}

// Runs a Slurm command with its output in OUT/slurm/<stem>.stdout / .stderr;
// returns stdout; throws SlurmError with stderr's first line on failure.
struct SlurmRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};
SlurmRun run_slurm(const std::vector<std::string>& argv, const fs::path& slurm_dir, const std::string& stem,
                   double deadline_s) {
  const fs::path out_file = slurm_dir / (stem + ".stdout");
  const fs::path err_file = slurm_dir / (stem + ".stderr");
  const ChildResult child = run_child(argv, deadline_s, {out_file, err_file});
  SlurmRun r;
  if (!child.started) throw SlurmError(child.error);
  r.out = read_text(out_file).value_or("");
  r.err = read_text(err_file).value_or("");
  if (child.timed_out) {
    r.err = argv[0] + " did not answer within " + std::to_string(static_cast<int>(deadline_s)) + " s";
    return r;
  }
  if (child.interrupted) return r;
  r.exit_code = WIFEXITED(child.status) ? WEXITSTATUS(child.status) : 128 + WTERMSIG(child.status);
  return r;
}

bool shell_safe(const std::string& path) {
  for (const char c : path)
    if (c == ' ' || c == '\t' || c == '\n' || c == '\'' || c == '"' || c == '\\' || c == '$' || c == '`') return false;
  return true;
}

int done_count(const fs::path& out_dir, const std::vector<int>& todo, int& failed) {
  int done = 0;
  failed = 0;
  const Summary plan_j = load_plan(out_dir);
  for (const int i : todo) {
    const PointRead read = read_point(out_dir, plan_j["points"][i]);
    if (read.state != PointState::kDone && read.state != PointState::kRetry) continue;
    ++done;
    if (read.record["exit_code"] != 0) ++failed;
  }
  return done;
}

}  // namespace

SlurmSiteLimits parse_slurm_limits(const std::string& text) {
  SlurmSiteLimits limits;
  std::istringstream in(text);
  // Lines "MaxArraySize            = 1001"; a value that is not a positive number keeps the default.
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string key, eq;
    long value = 0;
    if (!(words >> key >> eq >> value) || eq != "=" || value <= 0) continue;
    if (key == "MaxArraySize") limits.max_array_size = static_cast<int>(std::min<long>(value, 1L << 30));
    if (key == "MaxJobCount") limits.max_job_count = static_cast<int>(std::min<long>(value, 1L << 30));
  }
  return limits;
}

std::size_t SlurmBatches::tasks() const {
  std::size_t n = 0;
  for (const auto& a : arrays) n += a.size();
  return n;
}

namespace {
// The default batch keeps Slurm's per-task cost within this share of a task's time.
constexpr double kTaskOverheadShare = 0.05;
// ... and a task's points within this share of its time limit (an estimate may be low).
constexpr double kTaskTimeShare = 0.5;
// ... and leaves at least this many tasks, so batching never takes away the cluster's parallelism.
constexpr int kMinTasks = 64;
}  // namespace

SlurmBatches slurm_batches(const std::vector<int>& todo, const SlurmOptions& options, const SlurmSiteLimits& site,
                           double point_wall_s, const std::string& sweep_file) {
  SlurmBatches b;
  const long n = static_cast<long>(todo.size());
  const long queue = options.max_queued_tasks > 0 ? options.max_queued_tasks : std::max(1, site.max_job_count / 2);
  auto ceil_div = [](long a, long d) { return (a + d - 1) / d; };
  if (options.points_per_task > 0) {
    b.points_per_task = options.points_per_task;
  } else {
    const double wall_s = std::max(point_wall_s, 1e-3);
    const long for_overhead = static_cast<long>(std::ceil(kSlurmTaskOverhead_s / (kTaskOverheadShare * wall_s)));
    const long for_time = std::max(1L, static_cast<long>(kTaskTimeShare * options.time_min * 60.0 / wall_s));
    const long for_parallel = std::max(1L, ceil_div(n, kMinTasks));
    const long for_queue = std::max(1L, ceil_div(n, queue));
    b.points_per_task = static_cast<int>(std::max(for_queue, std::min({for_overhead, for_time, for_parallel})));
  }
  const long tasks = ceil_div(n, b.points_per_task);
  if (tasks > queue)
    throw input_error(sweep_file, options.points_per_task > 0 ? "slurm.points_per_task" : "slurm.max_queued_tasks",
                      "value " + std::to_string(options.points_per_task > 0 ? options.points_per_task : options.max_queued_tasks) +
                          " gives " + std::to_string(tasks) + " tasks for " + std::to_string(n) +
                          " points, more than the queue limit of " + std::to_string(queue) +
                          " tasks; expected points_per_task >= " + std::to_string(ceil_div(n, queue)));
  for (long t = 0; t < tasks; ++t) {
    if (t % site.max_array_size == 0) b.arrays.emplace_back();
    const auto first = todo.begin() + t * b.points_per_task;
    b.arrays.back().emplace_back(first, first + std::min<long>(b.points_per_task, n - t * b.points_per_task));
  }
  return b;
}

std::string slurm_batch_script(const fs::path& out_dir, const std::string& name, int array, int tasks,
                               const SweepOptions& options, double timeout_s, int points_per_task) {
  const SlurmOptions& s = options.slurm;
  const fs::path task_list = out_dir / "slurm" / ("array_" + std::to_string(array) + ".tasks");
  std::string script = "#!/bin/bash\n";
  script += "# quadsim sweep " + name + ", array " + std::to_string(array) + ": each task runs up to " +
            std::to_string(points_per_task) + " point(s), those on line $SLURM_ARRAY_TASK_ID + 1 of " + task_list.string() +
            " (written by quadsim " + std::string(git_revision()) + ").\n# Each point runs its `quadsim run` under a timeout of " +
            std::to_string(std::lround(timeout_s)) + " s and is recorded in points/<id>/point.json.\n";
  script += "#SBATCH --job-name=quadsim-" + name + "\n";
  script += "#SBATCH --array=0-" + std::to_string(tasks - 1) + (s.throttle > 0 ? "%" + std::to_string(s.throttle) : "") + "\n";
  script += "#SBATCH --time=" + std::to_string(static_cast<long>(std::ceil(s.time_min))) + "\n";
  script += "#SBATCH --mem=" + std::to_string(s.mem_mb) + "M\n";
  script += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
  script += "#SBATCH --output=" + (out_dir / "slurm" / "task_%A_%a.out").string() + "\n";
  if (!s.partition.empty()) script += "#SBATCH --partition=" + s.partition + "\n";
  script += "mapfile -t -s \"$SLURM_ARRAY_TASK_ID\" -n 1 points < '" + task_list.string() + "'\n";
  script += "[ -n \"${points[0]:-}\" ] || { echo \"quadsim sweep: no line $SLURM_ARRAY_TASK_ID in " + task_list.string() +
            "\" >&2; exit 1; }\n";
  // Unquoted on purpose: the line is the indices, split into arguments.
  script += "exec '" + options.quadsim.string() + "' sweep point '" + out_dir.string() + "' ${points[0]}\n";
  return script;
}

void check_slurm_submission(const fs::path& out_dir, const SweepPlan& plan, const SweepOptions& options) {
  if (options.slurm.time_min * 60.0 < plan.spec.timeout_s + kTimeMargin_s)
  {
    char text[160];
    std::snprintf(text, sizeof text, "value %g min is shorter than timeout_s (%g s) + 1 min; Slurm would kill points the sweep times out",
                  options.slurm.time_min, plan.spec.timeout_s);
    throw input_error(plan.file.string(), "slurm.time_min (or --time-min)", text);
  }
  for (const auto& path : {out_dir.string(), options.quadsim.string()})
    if (!shell_safe(path))
      throw input_error("command line", "--out", "'" + path + "': the slurm backend needs paths without spaces or quotes");
  for (const char c : options.slurm.partition)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == ','))
      throw input_error(plan.file.string(), "slurm.partition", "'" + options.slurm.partition + "': expected a partition name");
  if (find_on_path("sbatch").empty())
    throw SlurmError("sbatch not found on PATH; install slurm-client, or use --backend local");
}

namespace {

// The site's limits: `scontrol show config` when scontrol answers, else Slurm's defaults (said on stderr).
SlurmSiteLimits site_limits(const fs::path& slurm_dir, bool quiet) {
  const std::string scontrol = find_on_path("scontrol");
  if (!scontrol.empty()) {
    const SlurmRun r = run_slurm({scontrol, "show", "config"}, slurm_dir, "scontrol", kSqueueDeadline_s);
    if (r.exit_code == 0) return parse_slurm_limits(r.out);
  }
  if (!quiet) std::fprintf(stderr, "sweep: scontrol show config did not answer; assuming Slurm's default limits\n");
  return {};
}

}  // namespace

std::vector<std::string> submit_slurm_arrays(const fs::path& out_dir, const SweepPlan& plan, const std::vector<int>& todo,
                                             const SweepOptions& options, double point_wall_s) {
  check_slurm_submission(out_dir, plan, options);
  const std::string sbatch = find_on_path("sbatch");
  const fs::path slurm_dir = out_dir / "slurm";
  std::error_code ec;
  fs::create_directories(slurm_dir, ec);
  if (ec) throw OutputError("cannot create " + slurm_dir.string() + ": " + ec.message());
  const SlurmSiteLimits site = site_limits(slurm_dir, options.quiet);
  const SlurmBatches batches = slurm_batches(todo, options.slurm, site, point_wall_s, plan.file.string());
  // An earlier submission's scripts and lists would read as this one's.
  for (const auto& e : fs::directory_iterator(slurm_dir, ec)) {
    const std::string f = e.path().filename().string();
    if ((f.rfind("sweep_", 0) == 0 && e.path().extension() == ".sbatch") || e.path().extension() == ".tasks") fs::remove(e.path(), ec);
  }
  std::vector<std::string> jobs;
  std::string job_lines;
  for (std::size_t a = 0; a < batches.arrays.size(); ++a) {
    const auto& tasks = batches.arrays[a];
    std::string list;
    for (const auto& task : tasks) {
      for (std::size_t i = 0; i < task.size(); ++i) list += (i ? " " : "") + std::to_string(task[i]);
      list += "\n";
    }
    write_file_atomically(slurm_dir / ("array_" + std::to_string(a) + ".tasks"), list);
    const fs::path script = slurm_dir / ("sweep_" + std::to_string(a) + ".sbatch");
    write_file_atomically(script, slurm_batch_script(out_dir, plan.file.stem().string(), static_cast<int>(a),
                                                     static_cast<int>(tasks.size()), options, plan.spec.timeout_s,
                                                     batches.points_per_task));
    const SlurmRun r = run_slurm({sbatch, "--parsable", script.string()}, slurm_dir, "sbatch", kSbatchDeadline_s);
    if (r.exit_code != 0)
      throw SlurmError("sbatch failed" + (r.exit_code >= 0 ? " (exit " + std::to_string(r.exit_code) + ")" : std::string()) +
                       " for array " + std::to_string(a) + " of " + std::to_string(batches.arrays.size()) +
                       (jobs.empty() ? "" : " (submitted before it: " + job_lines.substr(0, job_lines.size() - 1) + ")") +
                       ": " + one_line(r.err.empty() ? r.out : r.err));
    // --parsable: "jobid" or "jobid;cluster".
    std::string job = first_line(r.out);
    job = job.substr(0, job.find(';'));
    if (job.empty() || job.find_first_not_of("0123456789") != std::string::npos)
      throw SlurmError("sbatch printed no job id: '" + first_line(r.out) + "'");
    jobs.push_back(job);
    job_lines += job + "\n";
    // Written as each is submitted: a failure later still leaves the ids to scancel.
    write_file_atomically(slurm_dir / "job_id", job_lines);
  }
  if (!options.quiet)
    std::fprintf(stderr, "sweep: submitted %zu Slurm job array(s) (%s), %zu tasks of up to %d point(s) (MaxArraySize %d)\n",
                 jobs.size(), job_lines.empty() ? "" : job_lines.substr(0, job_lines.size() - 1).c_str(), batches.tasks(),
                 batches.points_per_task, site.max_array_size);
  return jobs;
}

void wait_slurm_arrays(const fs::path& out_dir, const std::vector<std::string>& job_ids, const std::vector<int>& todo,
                       const SweepOptions& options) {
  const std::string squeue = find_on_path("squeue");
  if (squeue.empty()) throw SlurmError("squeue not found on PATH; install slurm-client");
  const fs::path slurm_dir = out_dir / "slurm";
  std::string list;
  for (const auto& j : job_ids) list += (list.empty() ? "" : ",") + j;
  const auto start = std::chrono::steady_clock::now();
  int failures = 0;
  for (;;) {
    if (stop_signal() != 0) {
      std::fprintf(stderr, "sweep: stopped waiting; job(s) %s go on (scancel %s to stop them); later: quadsim sweep aggregate %s\n",
                   list.c_str(), list.c_str(), out_dir.c_str());
      return;
    }
    // A job that has left the controller's memory is "Invalid job id": finished.
    auto left_queue = [&](const std::string& jobs, SlurmRun& r) {
      r = run_slurm({squeue, "-h", "-j", jobs, "-o", "%i %T"}, slurm_dir, "squeue", kSqueueDeadline_s);
      return (r.exit_code == 0 && r.out.find_first_not_of(" \n") == std::string::npos) ||
             r.err.find("Invalid job id") != std::string::npos;
    };
    SlurmRun r;
    bool gone = left_queue(list, r);
    // One id of several gone may fail the whole list: then each on its own.
    if (gone && job_ids.size() > 1 && r.exit_code != 0) {
      SlurmRun one;
      for (const auto& j : job_ids) gone = gone && left_queue(j, one);
      r = one;
    }
    int failed = 0;
    const int done = done_count(out_dir, todo, failed);
    if (!options.quiet) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr, "sweep: Slurm job(s) %s: %d/%zu points done (%d failed), %.0f s\n", list.c_str(), done,
                   todo.size(), failed, elapsed);
    }
    if (gone) return;
    if (r.exit_code != 0) {
      if (++failures >= kMaxSqueueFailures)
        throw SlurmError("squeue keeps failing (" + std::to_string(failures) + " times): " + first_line(r.err));
    } else {
      failures = 0;
    }
    std::this_thread::sleep_for(kPollPeriod);
  }
}

namespace {

// Wall seconds per simulated second of quadsim's slowest scenario (a trot, about 10x real time on one core).
constexpr double kWallPerSimS = 0.1;

class SlurmArrays : public PointBackend {
 public:
  explicit SlurmArrays(const SweepOptions& options) : options_(options) {}
  const char* name() const override { return "slurm"; }
  void check(const fs::path& out_dir, const SweepPlan& plan) const override {
    check_slurm_submission(out_dir, plan, options_);
  }
  bool run(const PointsToRun& points, SweepOutcome& outcome) override {
    // A point's wall time: the mean of those done, else their simulated time at quadsim's slowest pace.
    double point_wall_s = points.done_wall_s_mean;
    if (point_wall_s <= 0.0) {
      for (const int i : points.todo)
        point_wall_s += points.plan.points[i].duration_s * kWallPerSimS / static_cast<double>(points.todo.size());
    }
    const std::vector<std::string> jobs = submit_slurm_arrays(points.out_dir, points.plan, points.todo, options_, point_wall_s);
    for (const auto& j : jobs) outcome.slurm_job_id += (outcome.slurm_job_id.empty() ? "" : ",") + j;
    if (!options_.wait) return false;
    wait_slurm_arrays(points.out_dir, jobs, points.todo, options_);
    outcome.interrupted_by = stop_signal();
    outcome.ran = static_cast<int>(points.todo.size());
    for (const int i : points.todo) {
      const PointRead read = read_point(points.out_dir, points.plan_json["points"][i]);
      const bool ended = read.state == PointState::kDone || read.state == PointState::kRetry;
      if (!ended || read.record["exit_code"] != 0) ++outcome.failed;
    }
    return true;
  }

 private:
  const SweepOptions& options_;
};

}  // namespace

std::unique_ptr<PointBackend> make_slurm_backend(const SweepOptions& options) {
  return std::make_unique<SlurmArrays>(options);
}

}  // namespace quadsim::app
