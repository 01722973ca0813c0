// Pieces every scenario's run shares: out directory, progress, statistics,
// provenance. Each scenario kind has its own run_<kind>.cc built from these.
#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "app/outputs/summary.h"

#include "app/outputs/output_file.h"
#include "app/run/run.h"
#include "app/plant/simulate.h"

namespace quadsim::app {

// Writes file via a fsynced temporary and a rename, so readers never see half
// a file (app/outputs/output_file.h). Throws OutputError.
void write_atomically(const std::filesystem::path& file, const std::string& text);

// Creates and locks the out directory (the returned lock holds it until the
// run ends) and writes config.resolved.yaml, its output paths relative to the
// out directory. A previous summary.json stays until the new one replaces it.
// Call only once all inputs have been loaded. Throws InputError for an
// unusable or busy out directory, or a config output path outside it.
[[nodiscard]] OutDirLock prepare_out_dir(const RunConfig& config, const RunOptions& options);

// Adds scenario, seed, config path, git revision, the Slurm job, and whether
// the run was interrupted (interrupted, signal, interrupted_at_s): by
// `interrupted_by` (the loop's stop: a signal's name, or "interrupt()") or by a
// stop signal that came after the loop.
void add_provenance(Summary& summary, const RunConfig& config, const std::filesystem::path& config_path,
                    const std::string& interrupted_by);
// add_provenance, then report.html, then summary.json, last.
void finish_summary(Summary& summary, const RunConfig& config, const RunOptions& options, const std::string& interrupted_by);

// SIGINT, SIGTERM and SIGHUP ask the run to stop at its next step (the loop
// turns it into a Stop, app/plant/simulate.h); a second one ends the process at once.
void install_stop_signals();
// The signal that asked the run to stop, 0 if none.
int stop_signal();
// "SIGINT", "SIGTERM", "SIGHUP", else "signal <n>".
std::string signal_name(int signal);

// How a run ended: when it stopped and whether it fell or diverged (times < 0: it did not).
struct RunOutcome {
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double cpu_time_s = 0.0;  // the process's CPU time over the same interval, all threads
  long steps = 0;
  double fell_at_s = -1.0;
  double diverged_at_s = -1.0;
  std::string diverged_where;
};
// Fills result.fell / diverged and the summary's timing and outcome keys.
void record_outcome(const RunOutcome& outcome, RunResult& result);
// The outcome of a loop that took wall_s and cpu_s; fell_at_s < 0: it did not fall.
RunOutcome outcome(const LoopResult& loop, double wall_s, double cpu_s, double fell_at_s);
// CPU time this process has used so far, all threads, s (one clock_gettime).
double process_cpu_s();

// Running mean and standard deviation (Welford).
struct Stats {
  long n = 0;
  double mean = 0.0;
  double m2 = 0.0;
  void add(double x);
  double stddev() const;
};

// A statistic of no samples is null in a summary, never 0 (a run that fell
// before its evaluation window has no mean velocity, and 0 would read as one).
Summary mean_or_null(const Stats& stats);
Summary stddev_or_null(const Stats& stats);

// "t = 3.2 / 10 s (32%) 45x real time" on stderr, once a wall second, for
// runs of at least 3 simulated seconds.
class Progress {
 public:
  Progress(bool enabled, double duration_s);
  void update(double sim_s);
  void done();
  double wall_s() const;

 private:
  bool enabled_;
  double duration_s_;
  double next_wall_s_ = 1.0;
  bool printed_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// How a child process ended.
struct ChildResult {
  bool started = false;
  bool timed_out = false;    // killed (with its process group) past the deadline
  bool interrupted = false;  // killed because a stop signal came
  int status = 0;            // waitpid status when it exited by itself
  std::string error;         // why it did not start
};
// Where a child's stdout and stderr go: a file each ("" = inherited), created
// or truncated, never through a link.
struct ChildOutput {
  std::filesystem::path stdout_file;
  std::filesystem::path stderr_file;
};
// Starts argv[0] (a path, no shell) in its own process group (so a terminal's
// Ctrl-C reaches quadsim only). Returns its pid, or -1 with error set.
int start_child(const std::vector<std::string>& argv, std::string& error, const ChildOutput& output = {});
// start_child, then waits at most deadline_s; kills it (its group) past that
// or on a stop signal.
ChildResult run_child(const std::vector<std::string>& argv, double deadline_s, const ChildOutput& output = {});

// Runs /usr/bin/python3 scripts/<script> OUT_DIR --title TITLE [EXTRA...]
// without a shell (Debian's matplotlib; the pyenv python3 on PATH lacks it),
// killed past kPlotDeadline_s. Returns "" on success, else what went wrong,
// for a message; the run's outputs stay. A script exits 3 when it cannot
// import matplotlib. Not run once a stop signal came.
std::string run_plot_script(const std::string& script, const std::filesystem::path& out_dir, const std::string& title,
                            const std::vector<std::string>& extra_args = {});

// The p-quantile (0..1, nearest rank below) of samples; 0 for none.
double percentile(std::vector<double> samples, double p);

}  // namespace quadsim::app
