#include "app/sweep_slurm.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

#include "app/output_file.h"
#include "app/run.h"
#include "app/run_common.h"
#include "app/sweep_files.h"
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

std::string slurm_array_list(const std::vector<int>& indices) {
  std::string list;
  for (std::size_t i = 0; i < indices.size();) {
    std::size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    if (!list.empty()) list += ",";
    list += std::to_string(indices[i]);
    if (j > i) list += "-" + std::to_string(indices[j]);
    i = j + 1;
  }
  return list;
}

std::string slurm_batch_script(const fs::path& out_dir, const std::string& name, const std::vector<int>& todo,
                               const SweepOptions& options, double timeout_s) {
  const SlurmOptions& s = options.slurm;
  std::string script = "#!/bin/bash\n";
  script += "# quadsim sweep " + name + ": one array task per point (written by quadsim " + std::string(git_revision()) +
            ").\n# Each task runs its point's `quadsim run` under a timeout of " + std::to_string(std::lround(timeout_s)) +
            " s and records it in points/<id>/point.json.\n";
  script += "#SBATCH --job-name=quadsim-" + name + "\n";
  script += "#SBATCH --array=" + slurm_array_list(todo) + (s.throttle > 0 ? "%" + std::to_string(s.throttle) : "") + "\n";
  script += "#SBATCH --time=" + std::to_string(static_cast<long>(std::ceil(s.time_min))) + "\n";
  script += "#SBATCH --mem=" + std::to_string(s.mem_mb) + "M\n";
  script += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
  script += "#SBATCH --output=" + (out_dir / "slurm" / "task_%A_%a.out").string() + "\n";
  if (!s.partition.empty()) script += "#SBATCH --partition=" + s.partition + "\n";
  script += "exec '" + options.quadsim.string() + "' sweep point '" + out_dir.string() + "' \"$SLURM_ARRAY_TASK_ID\"\n";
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

std::string submit_slurm_array(const fs::path& out_dir, const SweepPlan& plan, const std::vector<int>& todo,
                               const SweepOptions& options) {
  check_slurm_submission(out_dir, plan, options);
  const std::string sbatch = find_on_path("sbatch");
  const fs::path slurm_dir = out_dir / "slurm";
  std::error_code ec;
  fs::create_directories(slurm_dir, ec);
  if (ec) throw OutputError("cannot create " + slurm_dir.string() + ": " + ec.message());
  const fs::path script = slurm_dir / "sweep.sbatch";
  write_file_atomically(script, slurm_batch_script(out_dir, plan.file.stem().string(), todo, options, plan.spec.timeout_s));
  const SlurmRun r = run_slurm({sbatch, "--parsable", script.string()}, slurm_dir, "sbatch", kSbatchDeadline_s);
  if (r.exit_code != 0)
    throw SlurmError("sbatch failed" + (r.exit_code >= 0 ? " (exit " + std::to_string(r.exit_code) + ")" : std::string()) +
                     ": " + one_line(r.err.empty() ? r.out : r.err));
  // --parsable: "jobid" or "jobid;cluster".
  std::string job = first_line(r.out);
  job = job.substr(0, job.find(';'));
  if (job.empty() || job.find_first_not_of("0123456789") != std::string::npos)
    throw SlurmError("sbatch printed no job id: '" + first_line(r.out) + "'");
  write_file_atomically(slurm_dir / "job_id", job + "\n");
  if (!options.quiet)
    std::fprintf(stderr, "sweep: submitted Slurm job %s, %zu array tasks (%s)\n", job.c_str(), todo.size(), script.c_str());
  return job;
}

void wait_slurm_array(const fs::path& out_dir, const std::string& job_id, const std::vector<int>& todo,
                      const SweepOptions& options) {
  const std::string squeue = find_on_path("squeue");
  if (squeue.empty()) throw SlurmError("squeue not found on PATH; install slurm-client");
  const fs::path slurm_dir = out_dir / "slurm";
  const auto start = std::chrono::steady_clock::now();
  int failures = 0;
  for (;;) {
    if (stop_signal() != 0) {
      std::fprintf(stderr, "sweep: stopped waiting; job %s goes on (scancel %s to stop it); later: quadsim sweep aggregate %s\n",
                   job_id.c_str(), job_id.c_str(), out_dir.c_str());
      return;
    }
    const SlurmRun r = run_slurm({squeue, "-h", "-j", job_id, "-o", "%i %T"}, slurm_dir, "squeue", kSqueueDeadline_s);
    // A job that has left the controller's memory is "Invalid job id": finished.
    const bool gone = (r.exit_code == 0 && r.out.find_first_not_of(" \n") == std::string::npos) ||
                      r.err.find("Invalid job id") != std::string::npos;
    int failed = 0;
    const int done = done_count(out_dir, todo, failed);
    if (!options.quiet) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr, "sweep: Slurm job %s: %d/%zu points done (%d failed), %.0f s\n", job_id.c_str(), done,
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

}  // namespace quadsim::app
