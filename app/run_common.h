// Pieces every scenario's run shares: out directory, progress, statistics,
// provenance. Each scenario kind has its own run_<kind>.cc built from these.
#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "app/summary.h"

#include "app/run.h"
#include "app/simulate.h"

namespace quadsim::app {

// Writes file via a temporary and a rename, so readers never see half a file.
void write_atomically(const std::filesystem::path& file, const std::string& text);

// Creates the out directory, removes a stale summary.json and writes
// config.resolved.yaml. Call only once all inputs have been loaded.
void prepare_out_dir(const RunConfig& config, const RunOptions& options);

// Adds git revision, config path and seed to a summary; then writes it last.
void finish_summary(Summary& summary, const RunConfig& config, const RunOptions& options);

// How a run ended: when it stopped and whether it fell or diverged (times < 0: it did not).
struct RunOutcome {
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  long steps = 0;
  double fell_at_s = -1.0;
  double diverged_at_s = -1.0;
  std::string diverged_where;
};
// Fills result.fell / diverged and the summary's timing and outcome keys.
void record_outcome(const RunOutcome& outcome, RunResult& result);
// The outcome of a loop that took wall_s; fell_at_s < 0: it did not fall.
RunOutcome outcome(const LoopResult& loop, double wall_s, double fell_at_s);

// Running mean and standard deviation (Welford).
struct Stats {
  long n = 0;
  double mean = 0.0;
  double m2 = 0.0;
  void add(double x);
  double stddev() const;
};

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

// Runs /usr/bin/python3 scripts/<script> OUT_DIR --title TITLE [EXTRA...]
// without a shell (Debian's matplotlib; the pyenv python3 on PATH lacks it).
// Returns "" on success, else what went wrong, for a message; the run's
// outputs stay. A script exits 3 when it cannot import matplotlib.
std::string run_plot_script(const std::string& script, const std::filesystem::path& out_dir, const std::string& title,
                            const std::vector<std::string>& extra_args = {});

// The p-quantile (0..1, nearest rank below) of samples; 0 for none.
double percentile(std::vector<double> samples, double p);

// Number of physics steps between two log rows.
long log_decimation(double rate_hz, double dt_s);

}  // namespace quadsim::app
