#include "app/run/run_common.h"
#include "app/report/report.h"
#include "app/config/config_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <stdexcept>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <thread>

#include "app/config/data_dir.h"
#include "core/input_error.h"

extern char** environ;

namespace quadsim::app {
namespace {
constexpr double kProgressMinDuration_s = 3.0;
constexpr const char* kPython = "/usr/bin/python3";
// The plot scripts exit with this when matplotlib cannot be imported.
constexpr int kPlotNoMatplotlib = 3;
// Generous for an hour-long log; past this the script is taken to be stuck.
constexpr double kPlotDeadline_s = 300.0;
// How often a waiting parent looks at its child and the stop flag.
constexpr auto kChildPoll = std::chrono::milliseconds(20);

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int signal) {
  // A second signal: the user insists; die of it as if unhandled.
  if (g_stop_signal != 0) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  g_stop_signal = signal;
}

// An output path from the config, as config.resolved.yaml stores it: relative
// to the out directory. One outside it (named on the command line) keeps only
// its file name, so a re-run of the resolved config writes into its own out
// directory and never over the first run's file.
std::string relative_output(const std::string& path, const std::filesystem::path& out_dir) {
  const std::filesystem::path p(path);
  if (path.empty() || p.is_relative()) return path;
  const std::filesystem::path rel =
      p.lexically_normal().lexically_relative(std::filesystem::absolute(out_dir).lexically_normal());
  if (!rel.empty() && *rel.begin() != "..") return rel.string();
  return p.filename().string();
}

// A relative output path in a config must stay inside the out directory.
void check_inside(const std::string& path, const RunOptions& options, const std::string& key) {
  const std::filesystem::path p = std::filesystem::path(path).lexically_normal();
  if (p.is_relative() && !p.empty() && *p.begin() == "..")
    throw input_error(options.config_path.string(), key,
                      "value '" + path + "' leaves the out directory; outputs stay inside it (name another on the command line)");
}
// For tests of a signal that comes once summary.json is written (tests/app/reliability_test.cc): with
// QUADSIM_TEST_AFTER_SUMMARY_FIFO naming a FIFO, the run writes one line to it there and then waits until
// the test, having sent its signal, opens the FIFO for writing and closes it. Unset: nothing.
void after_summary_test_hook() {
  const char* fifo = std::getenv("QUADSIM_TEST_AFTER_SUMMARY_FIFO");
  if (fifo == nullptr) return;
  const auto open_fifo = [&](int flags) {
    int fd = -1;
    while ((fd = ::open(fifo, flags | O_CLOEXEC)) < 0 && errno == EINTR) {
    }
    if (fd < 0)
      throw std::runtime_error(std::string("QUADSIM_TEST_AFTER_SUMMARY_FIFO: cannot open ") + fifo + ": " +
                               std::strerror(errno));
    return fd;
  };
  static constexpr char kWritten[] = "summary.json written\n";
  int fd = open_fifo(O_WRONLY);
  while (::write(fd, kWritten, sizeof kWritten - 1) < 0 && errno == EINTR) {
  }
  ::close(fd);
  fd = open_fifo(O_RDONLY);
  char buf[64];
  for (ssize_t n = 1; n != 0;) {
    n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno != EINTR) break;
  }
  ::close(fd);
}
}  // namespace

void install_stop_signals() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  // Restarted system calls: third-party code never sees EINTR; our waits poll the flag.
  action.sa_flags = SA_RESTART;
  for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaction(s, &action, nullptr);
}

int stop_signal() { return g_stop_signal; }

std::string signal_name(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "signal " + std::to_string(signal);
  }
}

int start_child(const std::vector<std::string>& args, std::string& error, const ChildOutput& output) {
  std::vector<std::string> args_copy = args;
  std::vector<char*> argv;
  for (auto& a : args_copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  // Never through a link (O_NOFOLLOW), like every other output quadsim writes.
  constexpr int kFlags = O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC;
  if (!output.stdout_file.empty())
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, output.stdout_file.c_str(), kFlags & ~O_CLOEXEC, 0644);
  if (!output.stderr_file.empty())
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, output.stderr_file.c_str(), kFlags & ~O_CLOEXEC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    error = std::string("cannot start ") + args[0] + ": " + std::strerror(rc);
    return -1;
  }
  return pid;
}

ChildResult run_child(const std::vector<std::string>& args, double deadline_s, const ChildOutput& output) {
  ChildResult result;
  const pid_t pid = start_child(args, result.error, output);
  if (pid < 0) return result;
  result.started = true;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(deadline_s);
  for (;;) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) {
      result.status = status;
      return result;
    }
    if (r < 0 && errno != EINTR) {
      result.error = "lost " + args[0] + " (" + std::strerror(errno) + ")";
      return result;
    }
    result.timed_out = std::chrono::steady_clock::now() >= deadline;
    result.interrupted = stop_signal() != 0;
    if (result.timed_out || result.interrupted) {
      ::kill(-pid, SIGKILL);  // the whole group: a script's own children too
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      result.status = status;
      return result;
    }
    std::this_thread::sleep_for(kChildPoll);
  }
}

std::string run_plot_script(const std::string& script, const std::filesystem::path& out_dir, const std::string& title,
                            const std::vector<std::string>& extra_args) {
  std::string path;
  try {
    path = (data_dir() / "scripts" / script).string();
  } catch (const DataDirError& e) {
    return e.what();  // the plots' problem, in the summary; the run itself stands
  }
  if (stop_signal() != 0) return "not run: the run was interrupted by " + signal_name(stop_signal());
  if (access(kPython, X_OK) != 0) return std::string(kPython) + " not found; install python3-matplotlib";
  std::vector<std::string> args = {kPython, path, out_dir.string(), "--title", title};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  const ChildResult child = run_child(args, kPlotDeadline_s);
  if (!child.started) return child.error;
  if (child.interrupted) return path + " killed: the run was interrupted by " + signal_name(stop_signal());
  if (child.timed_out)
    return path + " killed: still running after " + std::to_string(static_cast<int>(kPlotDeadline_s)) + " s";
  if (!child.error.empty()) return child.error;
  const int status = child.status;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  if (WIFEXITED(status) && WEXITSTATUS(status) == kPlotNoMatplotlib)
    return std::string(kPython) + " has no matplotlib; install python3-matplotlib";
  return path + " failed (status " + std::to_string(status) + ")";
}

void write_atomically(const std::filesystem::path& file, const std::string& text) { write_file_atomically(file, text); }

OutDirLock prepare_out_dir(const RunConfig& config, const RunOptions& options) {
  check_inside(config.video.file, options, "video.file");
  check_inside(config.video.frames_dir, options, "video.frames_dir");
  OutDirLock lock(options.out_dir);
  RunConfig resolved = config;
  resolved.video.file = relative_output(config.video.file, options.out_dir);
  resolved.video.frames_dir = relative_output(config.video.frames_dir, options.out_dir);
  write_atomically(options.out_dir / "config.resolved.yaml",
                   "# Resolved configuration of " + options.config_path.string() + " (quadsim " + git_revision() +
                       "): every value, defaults included; output paths relative to the out directory.\n" +
                       config::to_yaml(resolved));
  return lock;
}

void add_provenance(Summary& s, const RunConfig& config, const std::filesystem::path& config_path,
                    const std::string& interrupted_by) {
  s["scenario"] = kScenarioNames(config.scenario);
  s["seed"] = config.seed;
  s["config_path"] = std::filesystem::absolute(config_path).lexically_normal().string();
  s["git_revision"] = git_revision();
  // Under Slurm (a sweep's array task), which job and task ran this.
  const char* job = std::getenv("SLURM_JOB_ID");
  const char* array_job = std::getenv("SLURM_ARRAY_JOB_ID");
  const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
  s["slurm"] = job == nullptr ? nlohmann::json(nullptr)
                              : nlohmann::json{{"job_id", job},
                                               {"array_job_id", array_job ? nlohmann::json(array_job) : nlohmann::json(nullptr)},
                                               {"array_task_id", task ? nlohmann::json(task) : nlohmann::json(nullptr)}};
  const int signal = stop_signal();
  const bool interrupted = signal != 0 || !interrupted_by.empty();
  s["interrupted"] = interrupted;
  s["signal"] = signal != 0 ? nlohmann::json(signal_name(signal)) : nlohmann::json(nullptr);
  s["interrupted_at_s"] = interrupted && s.contains("sim_time_s") ? s["sim_time_s"] : nlohmann::json(nullptr);
}

void finish_summary(nlohmann::json& s, const RunConfig& config, const RunOptions& options, const std::string& interrupted_by) {
  add_provenance(s, config, options.config_path, interrupted_by);
  // A sweep's point leaves its page to `quadsim report DIR` (issue 25: 30-100 ms a point); 0 s then.
  s["report_wall_s"] = 0.0;
  if (options.report) {
    if (options.progress) std::fprintf(stderr, "  writing report.html ...\n");
    const auto report_start = std::chrono::steady_clock::now();
    write_report(options.out_dir, config, s);
    s["report_wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - report_start).count();
  }
  write_atomically(options.out_dir / "summary.json", s.dump(2) + "\n");
  after_summary_test_hook();
}

void record_outcome(const RunOutcome& o, RunResult& result) {
  result.fell = o.fell_at_s >= 0.0;
  result.diverged = o.diverged_at_s >= 0.0;
  nlohmann::json& s = result.summary;
  s["sim_time_s"] = o.sim_time_s;
  s["wall_time_s"] = o.wall_time_s;
  s["cpu_time_s"] = o.cpu_time_s;
  s["real_time_factor"] = o.wall_time_s > 0.0 ? o.sim_time_s / o.wall_time_s : 0.0;
  s["steps"] = o.steps;
  s["fell"] = result.fell;
  s["fell_at_s"] = result.fell ? nlohmann::json(o.fell_at_s) : nlohmann::json(nullptr);
  s["diverged"] = result.diverged;
  s["diverged_at_s"] = result.diverged ? nlohmann::json(o.diverged_at_s) : nlohmann::json(nullptr);
  s["diverged_where"] = o.diverged_where;
}

RunOutcome outcome(const LoopResult& loop, double wall_s, double cpu_s, double fell_at_s) {
  RunOutcome o;
  o.sim_time_s = loop.sim_time_s;
  o.wall_time_s = wall_s;
  o.cpu_time_s = cpu_s;
  o.steps = loop.steps;
  o.fell_at_s = fell_at_s;
  if (loop.stop && loop.stop->kind == Stop::Kind::kDiverged) {
    o.diverged_at_s = loop.sim_time_s;
    o.diverged_where = loop.stop->where;
  }
  return o;
}

double process_cpu_s() {
  timespec t{};
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t) != 0) return 0.0;  // cannot fail on Linux for this clock
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void Stats::add(double x) {
  ++n;
  const double d = x - mean;
  mean += d / static_cast<double>(n);
  m2 += d * (x - mean);
}

Summary mean_or_null(const Stats& stats) { return stats.n > 0 ? Summary(stats.mean) : Summary(nullptr); }
Summary stddev_or_null(const Stats& stats) { return stats.n > 0 ? Summary(stats.stddev()) : Summary(nullptr); }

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

}  // namespace quadsim::app
