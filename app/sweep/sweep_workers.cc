#include "app/sweep/sweep_workers.h"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include "app/outputs/output_file.h"
#include "app/run/run.h"
#include "app/run/run_common.h"
#include "app/sweep/sweep_files.h"

namespace quadsim::app {

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

// A worker asked to stop gets this long to record its point before it is killed.
constexpr double kStopGrace_s = 10.0;

std::string last_line(const fs::path& file) {
  const auto text = read_text(file);
  if (!text) return "";
  std::istringstream in(*text);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  constexpr std::size_t kMaxReason = 300;
  if (last.size() > kMaxReason) last = last.substr(0, kMaxReason) + "...";
  return last;
}

std::string env_or_empty(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

// A point in flight: sent to a worker (below), not yet reported back.
struct PointProcess {
  int index = -1;
  int pid = -1;  // the worker's
  std::chrono::steady_clock::time_point started;
  bool timed_out = false;    // its worker was killed past the sweep's timeout_s
  bool interrupted = false;  // stopped because the sweep was
};

fs::path point_dir(const fs::path& out_dir, const Json& plan, int index) {
  return out_dir / kPointsDir / plan["points"][index]["id"].get<std::string>();
}


double cpu_seconds(const struct rusage& usage) {
  constexpr double kMicro = 1e-6;
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         kMicro * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

// Writes the point's point.json from how its child ended (wait4 status and its CPU time, user + system).
PointEnd finish_point(const fs::path& out_dir, const Json& plan, const PointProcess& p, int status, double cpu_s) {
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - p.started).count();
  const Json& point = plan["points"][p.index];
  const fs::path dir = point_dir(out_dir, plan, p.index);
  const double timeout_s = plan.value("timeout_s", 600.0);
  Json record;
  record["index"] = p.index;
  record["id"] = point["id"];
  record["hash"] = point["hash"];
  record["seed"] = point["seed"];
  Json axes = Json::object();
  for (std::size_t a = 0; a < plan["axes"].size(); ++a) axes[plan["axes"][a].get<std::string>()] = point["values"][a];
  record["axes"] = axes;
  record["wall_s"] = wall_s;
  record["cpu_s"] = cpu_s;
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  record["host"] = host;
  record["pid"] = p.pid;  // the worker that ran it: points of one pid ran one after another in one process
  record["quadsim_revision"] = git_revision();
  const std::string job = env_or_empty("SLURM_ARRAY_JOB_ID").empty() ? env_or_empty("SLURM_JOB_ID")
                                                                       : env_or_empty("SLURM_ARRAY_JOB_ID");
  record["slurm_job_id"] = env_or_empty("SLURM_JOB_ID").empty() ? Json(nullptr) : Json(env_or_empty("SLURM_JOB_ID"));
  record["slurm_array_job_id"] = job.empty() ? Json(nullptr) : Json(job);
  record["slurm_array_task_id"] = env_or_empty("SLURM_ARRAY_TASK_ID").empty() ? Json(nullptr)
                                                                              : Json(env_or_empty("SLURM_ARRAY_TASK_ID"));
  const auto summary = read_json(dir / "summary.json");
  std::string state, reason;
  int exit_code = -1;
  bool interrupted = false;
  if (p.timed_out) {
    state = "timeout";
    exit_code = 128 + SIGKILL;
    char buffer[96];
    std::snprintf(buffer, sizeof buffer, "still running after the timeout of %g s; killed", timeout_s);
    reason = buffer;
  } else if (p.interrupted || (WIFEXITED(status) && WEXITSTATUS(status) > 128)) {
    // Stopped by the sweep, or by a signal that was not the sweep's (a Slurm time limit, scancel).
    state = "interrupted";
    interrupted = true;
    exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    reason = p.interrupted ? "the sweep was stopped by " + signal_name(stop_signal()) : "stopped by a signal";
  } else if (WIFSIGNALED(status)) {
    state = "crashed";
    exit_code = 128 + WTERMSIG(status);
    reason = std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
  } else {
    exit_code = WEXITSTATUS(status);
    switch (exit_code) {
      case 0: state = "ok"; break;
      case 2: state = "bad_input"; break;
      case 3: state = "diverged"; break;
      case 4: state = "fell"; break;
      case 5: state = "video_failed"; break;
      case 6: state = "output_failed"; break;
      default: state = "error"; break;
    }
    if (exit_code == 4 && summary && (*summary)["fell_at_s"].is_number()) {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "fell at t = %.3f s", (*summary)["fell_at_s"].get<double>());
      reason = buffer;
    } else if (exit_code == 3 && summary && (*summary)["diverged_at_s"].is_number()) {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "diverged at t = %.4f s: ", (*summary)["diverged_at_s"].get<double>());
      reason = buffer + summary->value("diverged_where", std::string());
    } else if (exit_code == kExitPointSetup) {
      reason = "could not open " + (dir / "run.stderr").string();
    } else if (exit_code != 0) {
      reason = last_line(dir / "run.stderr");
    }
  }
  record["status"] = state;
  record["exit_code"] = exit_code;
  record["interrupted"] = interrupted;
  record["reason"] = reason;
  record["summary"] = summary.has_value();
  write_file_atomically(dir / kPointFile, record.dump(2) + "\n");
  return {p.index, exit_code, wall_s, cpu_s};
}

// What a worker sends back for each point it ran: one SOCK_SEQPACKET message.
struct WorkerReport {
  std::int32_t index = -1;
  std::int32_t exit_code = -1;  // run's exit code
  double cpu_s = 0.0;           // the worker's user + system time over the point, its reaped children's included
};

// User + system time of this process and of its children it has waited for (what wait4 reports for a child).
double own_and_children_cpu_s() {
  struct rusage self {}, children {};
  ::getrusage(RUSAGE_SELF, &self);
  ::getrusage(RUSAGE_CHILDREN, &children);
  return cpu_seconds(self) + cpu_seconds(children);
}

// One point in a worker: stderr to the point's run.stderr, then the run, as `quadsim run` would do it.
int run_point_in_worker(const fs::path& out_dir, const Json& plan, int index, const PointRunner& runner) {
  const Json& point = plan["points"][index];
  const fs::path dir = point_dir(out_dir, plan, index);
  const int err = ::open((dir / "run.stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (err < 0 || ::dup2(err, STDERR_FILENO) < 0) {
    if (err >= 0) ::close(err);
    return kExitPointSetup;
  }
  ::close(err);
  const std::vector<std::string> overrides = point["overrides"];
  const int code = runner(plan["base"].get<std::string>(), dir, overrides, plan.value("report", true));
  std::fflush(stdout);
  std::fflush(stderr);
  return code;
}

// A worker's life: runs each point index it is sent, one after another, and
// answers each with a WorkerReport; ends when its supervisor closes the
// socket or after a stop signal. Never returns.
[[noreturn]] void serve_points(int socket, const fs::path& out_dir, const Json& plan, const PointRunner& runner) {
  for (;;) {
    std::int32_t index = -1;
    const ssize_t got = ::recv(socket, &index, sizeof index, 0);
    if (got == 0) ::_exit(0);  // the supervisor has no more points for this worker
    if (got != static_cast<ssize_t>(sizeof index) || index < 0 ||
        index >= static_cast<std::int32_t>(plan["points"].size()))
      ::_exit(kExitPointSetup);
    const double cpu0 = own_and_children_cpu_s();
    WorkerReport report;
    report.index = index;
    report.exit_code = run_point_in_worker(out_dir, plan, index, runner);
    report.cpu_s = own_and_children_cpu_s() - cpu0;
    if (::send(socket, &report, sizeof report, MSG_NOSIGNAL) != static_cast<ssize_t>(sizeof report)) ::_exit(kExitPointSetup);
    if (stop_signal() != 0) ::_exit(0);
  }
}

// A worker: a forked child of the supervisor (the sweep's process locally,
// `sweep point` under Slurm) that runs the points it is sent one after
// another, each exactly as `quadsim run` would. A fork, not an exec: the
// supervisor has already paid for loading quadsim's libraries. A worker, not
// a fork per point: a fresh process pays again for every page it touches
// (about 25 ms a point on this machine's VM), a worker once. Each point
// still starts from nothing (its config, robot, world and controller are
// built afresh; nothing of quadsim's carries from one point to the next), so
// a point's outputs are the same bits whichever worker ran it after whatever
// (tests/app/sweep_test.cc checks it against plain runs).
struct PointWorker {
  int pid = -1;
  int socket = -1;  // the supervisor's end
  int served = 0;   // points sent to it
  bool busy = false;
  double cpu_reported_s = 0.0;  // what its reports summed, so that a crash's point is charged only its own time
};

// A worker serves at most this many points, then a fresh one takes over: a
// leak in one point's code (memory, a file descriptor) cannot grow without bound.
constexpr int kPointsPerWorker = 64;

}  // namespace

class PointSupervisor::Impl {
 public:
  Impl(const fs::path& out_dir, const Json& plan, const PointRunner& runner)
      : out_dir_(out_dir), plan_(plan), runner_(runner) {
    timeout_ = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(plan.value("timeout_s", 600.0)));
  }
  // Idle workers end when their socket closes; a busy one (a throw mid-sweep) is killed.
  ~Impl() {
    for (PointWorker& w : workers_) {
      if (w.busy) ::kill(-w.pid, SIGKILL);
      retire(w);
    }
  }
  // Starts point `index` on an idle worker, forking one if none is idle.
  void start(int index) {
    const fs::path dir = point_dir(out_dir_, plan_, index);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw OutputError("cannot create " + dir.string() + ": " + ec.message());
    // A stale record or summary from an interrupted attempt must not describe this one.
    fs::remove(dir / kPointFile, ec);
    fs::remove(dir / "summary.json", ec);
    for (int attempt = 0;; ++attempt) {
      PointWorker& w = idle_worker();
      const std::int32_t message = index;
      if (::send(w.socket, &message, sizeof message, MSG_NOSIGNAL) == static_cast<ssize_t>(sizeof message)) {
        w.busy = true;
        ++w.served;
        running_.push_back({index, w.pid, std::chrono::steady_clock::now()});
        return;
      }
      // An idle worker that is gone (killed from outside): reap it and fork another, once.
      const int error = errno;
      retire(w);
      std::erase_if(workers_, [](const PointWorker& x) { return x.pid < 0; });
      if (attempt > 0) throw std::runtime_error(std::string("cannot send a point to a sweep worker: ") + std::strerror(error));
    }
  }
  std::size_t running() const { return running_.size(); }
  // Waits up to `wait` for a point to end; returns those that ended (their point.json written).
  std::vector<PointEnd> poll(std::chrono::milliseconds wait) {
    const auto now = std::chrono::steady_clock::now();
    if (stop_signal() != 0 && !stopping_) {
      stopping_ = true;
      stop_deadline_ = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(kStopGrace_s));
      for (auto& p : running_) {
        p.interrupted = true;
        ::kill(-p.pid, SIGTERM);
      }
    }
    std::vector<pollfd> fds;
    for (PointProcess& p : running_) {
      if (!p.timed_out && !p.interrupted && now - p.started > timeout_) {
        p.timed_out = true;
        ::kill(-p.pid, SIGKILL);
      }
      if (stopping_ && now > stop_deadline_) ::kill(-p.pid, SIGKILL);
      fds.push_back({worker_of(p).socket, POLLIN, 0});
    }
    // A signal ends the wait early (EINTR), which is what a stop wants.
    if (::poll(fds.data(), fds.size(), static_cast<int>(wait.count())) <= 0) return {};
    std::vector<PointEnd> ended;
    for (std::size_t i = 0, f = 0; i < running_.size(); ++f) {
      if (fds[f].revents == 0) {
        ++i;
        continue;
      }
      const PointProcess p = running_[i];
      running_.erase(running_.begin() + static_cast<long>(i));
      PointWorker& w = worker_of(p);
      w.busy = false;
      WorkerReport report;
      const ssize_t got = ::recv(w.socket, &report, sizeof report, 0);
      if (got == static_cast<ssize_t>(sizeof report) && report.index == p.index) {
        w.cpu_reported_s += report.cpu_s;
        ended.push_back(finish_point(out_dir_, plan_, p, W_EXITCODE(report.exit_code, 0), report.cpu_s));
        if (w.served >= kPointsPerWorker || stopping_) retire(w);
      } else {
        // No report: the worker died with the point (a crash, or killed past its timeout or the stop's grace).
        struct rusage usage {};
        const double reported_s = w.cpu_reported_s;
        const int status = retire(w, &usage);
        ended.push_back(finish_point(out_dir_, plan_, p, status, std::max(0.0, cpu_seconds(usage) - reported_s)));
      }
    }
    std::erase_if(workers_, [](const PointWorker& w) { return w.pid < 0; });
    return ended;
  }

 private:
  PointWorker& worker_of(const PointProcess& p) {
    for (PointWorker& w : workers_)
      if (w.pid == p.pid) return w;
    throw std::logic_error("PointSupervisor: a running point without its worker");
  }
  PointWorker& idle_worker() {
    for (PointWorker& w : workers_)
      if (!w.busy) return w;
    workers_.push_back(fork_worker());
    return workers_.back();
  }
  // Forks a worker in its own process group (a terminal's Ctrl-C reaches the
  // supervisor only), stdout to /dev/null, dying with its supervisor.
  PointWorker fork_worker() {
    int pair[2];
    if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, pair) != 0)
      throw std::runtime_error(std::string("socketpair failed: ") + std::strerror(errno));
    std::fflush(stdout);
    std::fflush(stderr);
    const pid_t supervisor = ::getpid();
    const int pid = ::fork();
    if (pid < 0) {
      const int error = errno;
      ::close(pair[0]);
      ::close(pair[1]);
      throw std::runtime_error(std::string("fork failed: ") + std::strerror(error));
    }
    if (pid == 0) {
      ::setpgid(0, 0);
      // Dies with its supervisor (kill -9 of the sweep): an orphan would run on
      // unsupervised, holding the sweep's lock (inherited across the fork).
      if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || ::getppid() != supervisor) ::_exit(kExitPointSetup);
      // The other workers' sockets are theirs: holding one would keep it from ever reading the end.
      for (const PointWorker& w : workers_) ::close(w.socket);
      ::close(pair[0]);
      const int out = ::open("/dev/null", O_WRONLY);
      if (out < 0 || ::dup2(out, STDOUT_FILENO) < 0) ::_exit(kExitPointSetup);
      ::close(out);
      serve_points(pair[1], out_dir_, plan_, runner_);
    }
    ::close(pair[1]);
    PointWorker w;
    w.pid = pid;
    w.socket = pair[0];
    return w;
  }
  // Ends a worker that is idle (its socket closed, it exits) or dead, and
  // reaps it; returns its wait status, and its resource use into `usage`.
  int retire(PointWorker& w, struct rusage* usage = nullptr) {
    int status = 0;
    if (w.pid < 0) return status;
    ::close(w.socket);
    ::wait4(w.pid, &status, 0, usage);
    w.pid = -1;
    w.socket = -1;
    return status;
  }

  fs::path out_dir_;
  const Json& plan_;
  const PointRunner& runner_;
  std::vector<PointWorker> workers_;
  std::vector<PointProcess> running_;
  std::chrono::steady_clock::duration timeout_{};
  bool stopping_ = false;
  std::chrono::steady_clock::time_point stop_deadline_;
};

PointSupervisor::PointSupervisor(const fs::path& out_dir, const Json& plan, const PointRunner& runner)
    : impl_(std::make_unique<Impl>(out_dir, plan, runner)) {}
PointSupervisor::~PointSupervisor() = default;
void PointSupervisor::start(int index) { impl_->start(index); }
std::size_t PointSupervisor::running() const { return impl_->running(); }
std::vector<PointEnd> PointSupervisor::poll(std::chrono::milliseconds wait) { return impl_->poll(wait); }

}  // namespace quadsim::app
