#include "app/sweep_run.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "app/config_io.h"
#include "app/output_file.h"
#include "app/run.h"
#include "app/run_common.h"
#include "app/summary.h"
#include "app/sweep_files.h"
#include "app/sweep_slurm.h"
#include "core/input_error.h"

namespace quadsim::app {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// The file's text, or nullopt when it cannot be read.
std::optional<std::string> read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return ss.str();
}

// A JSON file, or nullopt when it is missing or not whole JSON (a point killed mid-write has none).
std::optional<Json> read_json(const fs::path& file) {
  const auto text = read_text(file);
  if (!text) return std::nullopt;
  Json j = Json::parse(*text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return std::nullopt;
  return j;
}

Json load_plan(const fs::path& out_dir) {
  const fs::path file = out_dir / kPlanFile;
  auto plan = read_json(file);
  if (!plan || !plan->contains("points") || !(*plan)["points"].is_array())
    throw input_error(file.string(), "(file)", "missing or not a sweep plan; expected the out directory of a quadsim sweep");
  return *plan;
}


namespace {

// How often the pool looks at its workers and prints progress.
constexpr auto kPoolPoll = std::chrono::milliseconds(20);
constexpr double kProgressPeriod_s = 1.0;
// A worker asked to stop gets this long to record its point before it is killed.
constexpr double kStopGrace_s = 10.0;

// A YAML value's text as JSON: numbers, bools and strings as such, lists as arrays.
Json yaml_to_json(const YAML::Node& n) {
  if (n.IsSequence()) {
    Json a = Json::array();
    for (const auto& item : n) a.push_back(yaml_to_json(item));
    return a;
  }
  if (n.IsMap()) {
    Json o = Json::object();
    for (const auto& kv : n) o[kv.first.Scalar()] = yaml_to_json(kv.second);
    return o;
  }
  if (!n.IsScalar()) return nullptr;
  const std::string& s = n.Scalar();
  if (n.Tag() != "!") {  // unquoted: YAML's own types
    if (s == "true" || s == "True") return true;
    if (s == "false" || s == "False") return false;
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(s.c_str(), &end);
    if (!s.empty() && end == s.c_str() + s.size() && errno == 0) return x;
  }
  return s;
}

Json value_json(const std::string& yaml_text) {
  try {
    return yaml_to_json(YAML::Load(yaml_text));
  } catch (const YAML::Exception&) {
    return yaml_text;
  }
}

Json plan_json(const SweepPlan& plan) {
  Json j;
  j["sweep_file"] = plan.file.string();
  j["base"] = plan.spec.base.path.string();
  j["quadsim_revision"] = git_revision();
  j["axes"] = plan.axis_keys;
  j["metrics"] = plan.spec.metrics;
  j["success"] = plan.spec.success;
  j["timeout_s"] = plan.spec.timeout_s;
  j["plot_metric"] = plan.spec.plots.metric;
  Json points = Json::array();
  for (const auto& p : plan.points) {
    Json values = Json::array();
    for (const auto& v : p.values) values.push_back(value_json(v));
    points.push_back({{"index", p.index}, {"id", p.id()}, {"hash", p.hash}, {"seed", p.seed},
                      {"values", values}, {"overrides", p.overrides}});
  }
  j["points"] = points;
  return j;
}

// Done: point.json whole, from this plan's config, and not cut short by a stop.
bool point_done(const fs::path& out_dir, const std::string& id, const std::string& hash) {
  const auto record = read_json(out_dir / kPointsDir / id / kPointFile);
  return record && record->value("hash", "") == hash && !record->value("interrupted", true);
}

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

std::string hms(double s) {
  const long t = std::lround(std::max(0.0, s));
  char buffer[32];
  if (t >= 3600) std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else std::snprintf(buffer, sizeof buffer, "%ld:%02ld", t / 60, t % 60);
  return buffer;
}

// The local pool: `jobs` point supervisors at a time.
void run_local(const fs::path& out_dir, const std::vector<int>& todo, const SweepOptions& options, SweepOutcome& outcome,
               const Json& plan) {
  struct Worker {
    int pid;
    int index;
    std::chrono::steady_clock::time_point started;
  };
  const int jobs = options.jobs > 0 ? options.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<Worker> running;
  std::size_t next = 0;
  const auto start = std::chrono::steady_clock::now();
  auto last_print = start - std::chrono::hours(1);
  double busy_s = 0.0;  // summed wall time of finished points, for the ETA
  int finished = 0;
  auto print_progress = [&](bool force) {
    const auto now = std::chrono::steady_clock::now();
    if (options.quiet || (!force && now - last_print < std::chrono::duration<double>(kProgressPeriod_s))) return;
    last_print = now;
    const double elapsed = std::chrono::duration<double>(now - start).count();
    const int left = static_cast<int>(todo.size()) - finished;
    std::string eta = "?";
    if (finished > 0) eta = hms(busy_s / finished * left / std::min<double>(jobs, std::max(1, left)));
    std::fprintf(stderr, "sweep: %d/%zu points done (%d failed, %zu running, %d already done), %s elapsed, ETA %s\n",
                 finished, todo.size(), outcome.failed, running.size(), outcome.skipped, hms(elapsed).c_str(),
                 left == 0 ? "0:00" : eta.c_str());
  };
  auto reap = [&](const Worker& w, int status) {
    ++finished;
    ++outcome.ran;
    busy_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - w.started).count();
    const std::string id = plan["points"][w.index]["id"];
    const auto record = read_json(out_dir / kPointsDir / id / kPointFile);
    if (!record) {
      ++outcome.failed;
      std::fprintf(stderr, "sweep: point %d: its supervisor ended (status %d) without recording it\n", w.index, status);
    } else if (record->value("exit_code", -1) != 0) {
      ++outcome.failed;
    }
  };
  bool stopping = false;
  auto stop_deadline = std::chrono::steady_clock::now();
  while (next < todo.size() || !running.empty()) {
    if (!stopping && stop_signal() != 0) {
      // Ask each worker to record its point as interrupted; kill those that do not in time.
      stopping = true;
      for (const auto& w : running) ::kill(-w.pid, SIGTERM);
      stop_deadline = std::chrono::steady_clock::now() +
                      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(kStopGrace_s));
    }
    if (stopping && std::chrono::steady_clock::now() > stop_deadline)
      for (const auto& w : running) ::kill(-w.pid, SIGKILL);
    while (!stopping && next < todo.size() && static_cast<int>(running.size()) < jobs) {
      const int index = todo[next++];
      std::string error;
      const std::vector<std::string> argv = {options.quadsim.string(), "sweep", "point", out_dir.string(),
                                             std::to_string(index)};
      const int pid = start_child(argv, error);
      if (pid < 0) throw std::runtime_error(error);
      running.push_back({pid, index, std::chrono::steady_clock::now()});
    }
    for (std::size_t i = 0; i < running.size();) {
      int status = 0;
      const int r = waitpid(running[i].pid, &status, WNOHANG);
      if (r == running[i].pid || (r < 0 && errno == ECHILD)) {
        reap(running[i], status);
        running.erase(running.begin() + static_cast<long>(i));
      } else {
        ++i;
      }
    }
    print_progress(false);
    std::this_thread::sleep_for(kPoolPoll);
  }
  print_progress(true);
  outcome.interrupted_by = stop_signal();
}

}  // namespace

std::string describe_points(const SweepPlan& plan) {
  std::string text;
  for (const auto& p : plan.points) {
    text += p.id();
    for (std::size_t a = 0; a < p.values.size(); ++a) text += "  " + plan.axis_keys[a] + "=" + p.values[a];
    text += "  seed=" + std::to_string(p.seed) + "\n";
  }
  return text;
}

int run_point(const fs::path& out_dir, int index, const fs::path& quadsim) {
  const Json plan = load_plan(out_dir);
  const Json& points = plan["points"];
  if (index < 0 || index >= static_cast<int>(points.size()))
    throw input_error((out_dir / kPlanFile).string(), "points",
                      "no point " + std::to_string(index) + "; expected 0 to " + std::to_string(points.size() - 1));
  const Json& point = points[index];
  const std::string id = point["id"];
  const fs::path dir = out_dir / kPointsDir / id;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create " + dir.string() + ": " + ec.message());
  // A stale record or summary from an interrupted attempt must not describe this one.
  fs::remove(dir / kPointFile, ec);
  fs::remove(dir / "summary.json", ec);

  std::vector<std::string> argv = {quadsim.string(), "run", plan["base"].get<std::string>(), "--out", dir.string(), "--quiet"};
  for (const auto& o : point["overrides"]) {
    argv.push_back("--set");
    argv.push_back(o.get<std::string>());
  }
  const double timeout_s = plan.value("timeout_s", 600.0);
  install_stop_signals();
  const auto start = std::chrono::steady_clock::now();
  const ChildResult child = run_child(argv, timeout_s, {"/dev/null", dir / "run.stderr"});
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  Json record;
  record["index"] = index;
  record["id"] = id;
  record["hash"] = point["hash"];
  record["seed"] = point["seed"];
  Json axes = Json::object();
  for (std::size_t a = 0; a < plan["axes"].size(); ++a) axes[plan["axes"][a].get<std::string>()] = point["values"][a];
  record["axes"] = axes;
  record["wall_s"] = wall_s;
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  record["host"] = host;
  record["quadsim_revision"] = git_revision();
  const std::string job = env_or_empty("SLURM_ARRAY_JOB_ID").empty() ? env_or_empty("SLURM_JOB_ID")
                                                                       : env_or_empty("SLURM_ARRAY_JOB_ID");
  record["slurm_job_id"] = env_or_empty("SLURM_JOB_ID").empty() ? Json(nullptr) : Json(env_or_empty("SLURM_JOB_ID"));
  record["slurm_array_job_id"] = job.empty() ? Json(nullptr) : Json(job);
  record["slurm_array_task_id"] = env_or_empty("SLURM_ARRAY_TASK_ID").empty() ? Json(nullptr)
                                                                              : Json(env_or_empty("SLURM_ARRAY_TASK_ID"));
  const auto summary = read_json(dir / "summary.json");
  std::string status, reason;
  int exit_code = -1;
  bool interrupted = false;
  if (!child.started) {
    status = "not_started";
    reason = child.error;
  } else if (child.interrupted) {
    status = "interrupted";
    interrupted = true;
    reason = "the sweep was stopped by " + signal_name(stop_signal());
  } else if (child.timed_out) {
    status = "timeout";
    exit_code = 128 + SIGKILL;
    char buffer[96];
    std::snprintf(buffer, sizeof buffer, "still running after the timeout of %g s; killed", timeout_s);
    reason = buffer;
  } else if (WIFSIGNALED(child.status)) {
    status = "crashed";
    exit_code = 128 + WTERMSIG(child.status);
    reason = std::string("killed by signal ") + std::to_string(WTERMSIG(child.status)) + " (" +
             strsignal(WTERMSIG(child.status)) + ")";
  } else {
    exit_code = WEXITSTATUS(child.status);
    switch (exit_code) {
      case 0: status = "ok"; break;
      case 2: status = "bad_input"; break;
      case 3: status = "diverged"; break;
      case 4: status = "fell"; break;
      case 5: status = "video_failed"; break;
      case 6: status = "output_failed"; break;
      default: status = exit_code > 128 ? "interrupted" : "error"; break;
    }
    // A run stopped by a signal that was not the sweep's (a Slurm time limit, scancel) is interrupted too.
    interrupted = exit_code > 128;
    if (exit_code == 4 && summary && (*summary)["fell_at_s"].is_number()) {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "fell at t = %.3f s", (*summary)["fell_at_s"].get<double>());
      reason = buffer;
    } else if (exit_code == 3 && summary && (*summary)["diverged_at_s"].is_number()) {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "diverged at t = %.4f s: ", (*summary)["diverged_at_s"].get<double>());
      reason = buffer + summary->value("diverged_where", std::string());
    } else if (exit_code != 0) {
      reason = last_line(dir / "run.stderr");
    }
  }
  record["status"] = status;
  record["exit_code"] = exit_code;
  record["interrupted"] = interrupted;
  record["reason"] = reason;
  record["summary"] = summary.has_value();
  write_file_atomically(dir / kPointFile, record.dump(2) + "\n");
  return 0;
}

SweepOutcome run_sweep(const SweepPlan& plan, const SweepOptions& options) {
  SweepOutcome outcome;
  outcome.points = static_cast<int>(plan.points.size());
  const fs::path out_dir = fs::absolute(options.out_dir).lexically_normal();
  const bool earlier = fs::exists(out_dir / kPlanFile);
  if (options.resume && !earlier)
    throw input_error("command line", "--resume", "'" + out_dir.string() + "' holds no earlier sweep (no plan.json)");
  if (options.backend == SweepBackend::kSlurm) check_slurm_submission(out_dir, plan, options);
  // The sweep holds its directory; each point's run holds its own.
  OutDirLock lock(out_dir);
  const Json plan_j = plan_json(plan);
  write_file_atomically(out_dir / kPlanFile, plan_j.dump(1) + "\n");
  std::vector<int> todo;
  for (const auto& p : plan.points) {
    if (point_done(out_dir, p.id(), p.hash)) ++outcome.skipped;
    else todo.push_back(p.index);
  }
  if (!options.quiet)
    std::fprintf(stderr, "sweep: %d points, %d already done, %zu to run (%s) into %s\n", outcome.points, outcome.skipped,
                 todo.size(), options.backend == SweepBackend::kLocal ? "local" : "slurm", out_dir.c_str());
  if (options.backend == SweepBackend::kLocal) {
    if (!todo.empty()) run_local(out_dir, todo, options, outcome, plan_j);
  } else {
    if (!todo.empty()) {
      outcome.slurm_job_id = submit_slurm_array(out_dir, plan, todo, options);
      if (!options.wait) return outcome;
      wait_slurm_array(out_dir, outcome.slurm_job_id, todo, options);
      outcome.interrupted_by = stop_signal();
      outcome.ran = static_cast<int>(todo.size());
      for (const int i : todo) {
        const auto record = read_json(out_dir / kPointsDir / plan.points[i].id() / kPointFile);
        if (!record || record->value("exit_code", -1) != 0) ++outcome.failed;
      }
    }
  }
  aggregate_sweep(out_dir, options.quiet);
  return outcome;
}

}  // namespace quadsim::app
