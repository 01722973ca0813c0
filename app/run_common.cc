#include "app/run_common.h"
#include "app/config_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace quadsim::app {
namespace {
constexpr double kProgressMinDuration_s = 3.0;
constexpr const char* kPython = "/usr/bin/python3";
// The plot scripts exit with this when matplotlib cannot be imported.
constexpr int kPlotNoMatplotlib = 3;
}  // namespace

std::string run_plot_script(const std::string& script, const std::filesystem::path& out_dir, const std::string& title,
                            const std::vector<std::string>& extra_args) {
  const std::string path = std::string(QUADSIM_SOURCE_DIR) + "/scripts/" + script;
  if (access(kPython, X_OK) != 0) return std::string(kPython) + " not found; install python3-matplotlib";
  std::vector<std::string> args = {kPython, path, out_dir.string(), "--title", title};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) return "cannot fork the plot script";
  if (pid == 0) {
    execv(kPython, argv.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return "lost the plot script";
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  if (WIFEXITED(status) && WEXITSTATUS(status) == kPlotNoMatplotlib)
    return std::string(kPython) + " has no matplotlib; install python3-matplotlib";
  return path + " failed (status " + std::to_string(status) + ")";
}

void write_atomically(const std::filesystem::path& file, const std::string& text) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  std::filesystem::rename(tmp, file);
}

void prepare_out_dir(const RunConfig& config, const RunOptions& options) {
  std::filesystem::create_directories(options.out_dir);
  std::filesystem::remove(options.out_dir / "summary.json");
  write_atomically(options.out_dir / "config.resolved.yaml",
                   "# Resolved configuration of " + options.config_path.string() + " (quadsim " + git_revision() +
                       "): every value, defaults included.\n" + config::to_yaml(config));
}

void finish_summary(nlohmann::json& s, const RunConfig& config, const RunOptions& options) {
  s["scenario"] = name(config.scenario);
  s["seed"] = config.seed;
  s["config_path"] = std::filesystem::absolute(options.config_path).lexically_normal().string();
  s["git_revision"] = git_revision();
  write_atomically(options.out_dir / "summary.json", s.dump(2) + "\n");
}

void record_outcome(const RunOutcome& o, RunResult& result) {
  result.fell = o.fell_at_s >= 0.0;
  result.diverged = o.diverged_at_s >= 0.0;
  nlohmann::json& s = result.summary;
  s["sim_time_s"] = o.sim_time_s;
  s["wall_time_s"] = o.wall_time_s;
  s["real_time_factor"] = o.wall_time_s > 0.0 ? o.sim_time_s / o.wall_time_s : 0.0;
  s["steps"] = o.steps;
  s["fell"] = result.fell;
  s["fell_at_s"] = result.fell ? nlohmann::json(o.fell_at_s) : nlohmann::json(nullptr);
  s["diverged"] = result.diverged;
  s["diverged_at_s"] = result.diverged ? nlohmann::json(o.diverged_at_s) : nlohmann::json(nullptr);
  s["diverged_where"] = o.diverged_where;
}

RunOutcome outcome(const LoopResult& loop, double wall_s, double fell_at_s) {
  RunOutcome o;
  o.sim_time_s = loop.sim_time_s;
  o.wall_time_s = wall_s;
  o.steps = loop.steps;
  o.fell_at_s = fell_at_s;
  if (loop.stop && loop.stop->kind == Stop::Kind::kDiverged) {
    o.diverged_at_s = loop.sim_time_s;
    o.diverged_where = loop.stop->where;
  }
  return o;
}

void Stats::add(double x) {
  ++n;
  const double d = x - mean;
  mean += d / static_cast<double>(n);
  m2 += d * (x - mean);
}

double Stats::stddev() const { return n > 1 ? std::sqrt(m2 / static_cast<double>(n)) : 0.0; }

Progress::Progress(bool enabled, double duration_s)
    : enabled_(enabled && duration_s >= kProgressMinDuration_s), duration_s_(duration_s) {}

double Progress::wall_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(double sim_s) {
  if (!enabled_) return;
  const double wall = wall_s();
  if (wall < next_wall_s_) return;
  next_wall_s_ = wall + 1.0;
  std::fprintf(stderr, "\r  t = %6.2f / %.2f s  (%3.0f%%)  %.1fx real time   ", sim_s, duration_s_,
               100.0 * sim_s / duration_s_, sim_s / wall);
  std::fflush(stderr);
  printed_ = true;
}

void Progress::done() {
  if (printed_) std::fprintf(stderr, "\n");
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double last = static_cast<double>(v.size() - 1);
  return v[static_cast<std::size_t>(std::clamp(p * last, 0.0, last))];
}

long log_decimation(double rate_hz, double dt_s) { return std::max(1L, std::lround(1.0 / (rate_hz * dt_s))); }

}  // namespace quadsim::app
