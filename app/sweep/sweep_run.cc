#include "app/sweep/sweep_run.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <signal.h>

#include "app/config/config_io.h"
#include "app/outputs/output_file.h"
#include "app/run/run.h"
#include "app/run/run_common.h"
#include "app/outputs/summary.h"
#include "app/scenarios/summary_schema.h"
#include "app/sweep/sweep_files.h"
#include "app/sweep/sweep_slurm.h"
#include "app/sweep/sweep_workers.h"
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

namespace {

// A JSON value as an error message quotes it, cut to one short line.
std::string quoted(const Json& value) {
  constexpr std::size_t kMaxQuote = 60;
  std::string text = value.dump();
  if (text.size() > kMaxQuote) text = text.substr(0, kMaxQuote) + "...";
  return text;
}

std::string expected(const std::string& key, const Json& value, const std::string& what) {
  return key + ": value " + quoted(value) + ", expected " + what;
}

bool is_hash(const Json& v) {
  return v.is_string() && v.get<std::string>().size() == 8 &&
         v.get<std::string>().find_first_not_of("0123456789abcdef") == std::string::npos;
}

bool is_string_list(const Json& v) {
  return v.is_array() && std::all_of(v.begin(), v.end(), [](const Json& x) { return x.is_string(); });
}

// What is wrong with a plan, "" if nothing: every field the workers and the aggregate read.
std::string plan_problem(const Json& plan) {
  if (!plan.is_object()) return expected("(top)", plan, "an object (a sweep plan)");
  for (const char* key : {"sweep_file", "base", "success", "plot_metric"})
    if (!plan.contains(key) || !plan[key].is_string()) return expected(key, plan.value(key, Json()), "a string");
  for (const char* key : {"axes", "metrics"})
    if (!plan.contains(key) || !is_string_list(plan[key])) return expected(key, plan.value(key, Json()), "a list of strings");
  if (!plan.contains("timeout_s") || !plan["timeout_s"].is_number() || !(plan["timeout_s"].get<double>() > 0.0))
    return expected("timeout_s", plan.value("timeout_s", Json()), "a number of seconds > 0");
  // Optional: a plan written before points could skip their report wrote every one.
  if (plan.contains("report") && !plan["report"].is_boolean()) return expected("report", plan["report"], "true or false");
  if (!plan.contains("points") || !plan["points"].is_array())
    return expected("points", plan.value("points", Json()), "a list of points");
  const std::size_t axes = plan["axes"].size();
  for (std::size_t i = 0; i < plan["points"].size(); ++i) {
    const Json& p = plan["points"][i];
    const std::string where = "points[" + std::to_string(i) + "]";
    if (!p.is_object()) return expected(where, p, "an object");
    if (!p.contains("index") || !p["index"].is_number_integer() || p["index"].get<long long>() != static_cast<long long>(i))
      return expected(where + ".index", p.value("index", Json()), std::to_string(i));
    if (!p.contains("hash") || !is_hash(p["hash"])) return expected(where + ".hash", p.value("hash", Json()), "8 hex digits");
    // The id names the point's folder: exactly index and hash, so it cannot climb out of OUT/points.
    SweepPoint identity;
    identity.index = static_cast<int>(i);
    identity.hash = p["hash"].get<std::string>();
    if (!p.contains("id") || p["id"] != identity.id())
      return expected(where + ".id", p.value("id", Json()), "'" + identity.id() + "' (index-hash)");
    if (!p.contains("seed") || !p["seed"].is_number_unsigned())
      return expected(where + ".seed", p.value("seed", Json()), "a seed (an integer >= 0)");
    if (!p.contains("values") || !p["values"].is_array() || p["values"].size() != axes)
      return expected(where + ".values", p.value("values", Json()), "a list of " + std::to_string(axes) + " values (one per axis)");
    if (!p.contains("overrides") || !is_string_list(p["overrides"]))
      return expected(where + ".overrides", p.value("overrides", Json()), "a list of --set assignments");
  }
  return "";
}

}  // namespace

Json load_plan(const fs::path& out_dir) {
  const fs::path file = out_dir / kPlanFile;
  const auto text = read_text(file);
  if (!text) throw input_error(file.string(), "(file)", "missing or unreadable; expected the out directory of a quadsim sweep");
  Json plan = Json::parse(*text, nullptr, /*allow_exceptions=*/false);
  if (plan.is_discarded()) throw input_error(file.string(), "(file)", "not valid JSON (cut short or overwritten); expected a sweep plan");
  const std::string problem = plan_problem(plan);
  if (!problem.empty()) throw InputError(file.string() + ": " + problem);
  return plan;
}

namespace {

// Statuses that failed for the machine's reasons, not the point's: the next sweep runs them again.
bool failed_for_the_machine(const Json& record) {
  const std::string status = record["status"];
  const int code = record["exit_code"];
  return status == "output_failed" || status == "video_failed" || (status == "crashed" && code == 128 + SIGKILL) ||
         (status == "error" && code == kExitPointSetup);
}

// What is wrong with a whole-JSON point.json, "" if nothing.
std::string record_problem(const Json& r) {
  if (!r.is_object()) return expected("(top)", r, "an object (a point record)");
  if (!r.contains("hash") || !is_hash(r["hash"])) return expected("hash", r.value("hash", Json()), "8 hex digits");
  for (const char* key : {"interrupted", "summary"})
    if (!r.contains(key) || !r[key].is_boolean()) return expected(key, r.value(key, Json()), "true or false");
  static const char* const kStatuses[] = {"ok",           "fell",          "diverged", "timeout", "crashed",
                                          "bad_input",    "video_failed",  "output_failed", "error", "interrupted"};
  if (!r.contains("status") || !r["status"].is_string() ||
      std::none_of(std::begin(kStatuses), std::end(kStatuses), [&](const char* s) { return r["status"] == s; }))
    return expected("status", r.value("status", Json()), "a point status (ok, fell, diverged, timeout, crashed, ...)");
  if (!r.contains("exit_code") || !r["exit_code"].is_number_integer())
    return expected("exit_code", r.value("exit_code", Json()), "an integer");
  if (!r.contains("wall_s") || !r["wall_s"].is_number()) return expected("wall_s", r.value("wall_s", Json()), "a number");
  if (!r.contains("reason") || !r["reason"].is_string()) return expected("reason", r.value("reason", Json()), "a string");
  for (const char* key : {"slurm_array_job_id", "slurm_array_task_id"})
    if (r.contains(key) && !r[key].is_null() && !r[key].is_string()) return expected(key, r[key], "a string or null");
  return "";
}

// What is wrong with a whole-JSON summary.json, "" if nothing: its scenario's keys (app/scenarios/summary_schema.h) typed.
std::string summary_problem(const Json& s) {
  if (!s.is_object()) return expected("(top)", s, "an object (a run's summary)");
  std::optional<ScenarioKind> kind;
  for (const auto& [k, name] : kScenarioNames.names)
    if (s.contains("scenario") && s["scenario"] == name) kind = k;
  if (!kind) return expected("scenario", s.value("scenario", Json()), "stand, locomotion or swing_leg");
  for (const SummaryKey& key : summary_keys(*kind)) {
    const Json* v = &s;
    std::stringstream parts{std::string(key.path)};
    for (std::string part; v && std::getline(parts, part, '.');)
      v = v->is_object() && v->contains(part) ? &(*v)[part] : nullptr;
    if (v && !v->is_null() && !summary_type_matches(key.type, *v))
      return expected(std::string(key.path), *v, std::string("a ") + std::string(summary_type_name(key.type)));
  }
  return "";
}

}  // namespace

PointRead read_point(const fs::path& out_dir, const Json& plan_point) {
  PointRead r;
  const fs::path dir = out_dir / kPointsDir / plan_point["id"].get<std::string>();
  auto damaged = [&](const std::string& why) {
    r.state = PointState::kDamaged;
    r.damage = why;
    return r;
  };
  const fs::path record_file = dir / kPointFile;
  std::error_code ec;
  if (!fs::exists(record_file, ec)) return r;
  const auto text = read_text(record_file);
  if (!text) return damaged("point.json cannot be read");
  Json record = Json::parse(*text, nullptr, /*allow_exceptions=*/false);
  if (record.is_discarded()) return damaged("point.json is not valid JSON (cut short or overwritten)");
  if (const std::string problem = record_problem(record); !problem.empty()) {
    r.bad_input = record_file.string() + ": " + problem;
    return damaged("point.json: " + problem);
  }
  if (record["hash"] != plan_point["hash"])
    return damaged("point.json is of another config (hash " + record["hash"].get<std::string>() + ", the plan's " +
                   plan_point["hash"].get<std::string>() + ")");
  r.record = std::move(record);
  if (r.record["interrupted"].get<bool>()) {
    r.state = PointState::kInterrupted;
    return r;
  }
  if (r.record["summary"].get<bool>()) {
    const fs::path summary_file = dir / "summary.json";
    if (!fs::exists(summary_file, ec)) return damaged("summary.json is missing (the run wrote one)");
    const auto summary_text = read_text(summary_file);
    if (!summary_text) return damaged("summary.json cannot be read");
    Json summary = Json::parse(*summary_text, nullptr, /*allow_exceptions=*/false);
    if (summary.is_discarded()) return damaged("summary.json is not valid JSON (cut short or overwritten)");
    if (const std::string problem = summary_problem(summary); !problem.empty()) {
      r.bad_input = summary_file.string() + ": " + problem;
      return damaged("summary.json: " + problem);
    }
    r.summary = std::move(summary);
  }
  r.state = failed_for_the_machine(r.record) ? PointState::kRetry : PointState::kDone;
  return r;
}

namespace {

// How long the pool waits for a point to end before it looks at timeouts,
// the stop signal and progress again (a point's end wakes it at once).
constexpr auto kPoolPoll = std::chrono::milliseconds(50);
constexpr double kProgressPeriod_s = 1.0;
constexpr double kProgressQuiet_s = 30.0;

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
  j["report"] = plan.spec.report;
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

std::string hms(double s) {
  const long t = std::lround(std::max(0.0, s));
  char buffer[32];
  if (t >= 3600) std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else std::snprintf(buffer, sizeof buffer, "%ld:%02ld", t / 60, t % 60);
  return buffer;
}

// The local pool: at most `jobs` points at a time, each in one of `jobs` workers.
void run_local(const fs::path& out_dir, const std::vector<int>& todo, const SweepOptions& options, SweepOutcome& outcome,
               const Json& plan) {
  const int jobs = options.jobs > 0 ? options.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  PointSupervisor supervisor(out_dir, plan, options.runner);
  std::size_t next = 0;
  const auto start = std::chrono::steady_clock::now();
  auto last_print = start - std::chrono::hours(1);
  double busy_s = 0.0;  // summed wall time of finished points, for the ETA
  int finished = 0;
  int printed_finished = -1;
  auto print_progress = [&](bool force) {
    const auto now = std::chrono::steady_clock::now();
    // On each finished point (at most once a second), else every kProgressQuiet_s.
    const double since = std::chrono::duration<double>(now - last_print).count();
    const bool news = finished != printed_finished && since >= kProgressPeriod_s;
    if (options.quiet || (!force && !news && since < kProgressQuiet_s)) return;
    last_print = now;
    printed_finished = finished;
    const double elapsed = std::chrono::duration<double>(now - start).count();
    const int left = static_cast<int>(todo.size()) - finished;
    std::string eta = "?";
    if (finished > 0) eta = hms(busy_s / finished * left / std::min<double>(jobs, std::max(1, left)));
    std::fprintf(stderr, "sweep: %d/%zu points done (%d failed, %zu running, %d already done), %s elapsed, ETA %s\n",
                 finished, todo.size(), outcome.failed, supervisor.running(), outcome.skipped, hms(elapsed).c_str(),
                 left == 0 ? "0:00" : eta.c_str());
  };
  while (next < todo.size() || supervisor.running() > 0) {
    while (stop_signal() == 0 && next < todo.size() && static_cast<int>(supervisor.running()) < jobs)
      supervisor.start(todo[next++]);
    for (const PointEnd& end : supervisor.poll(kPoolPoll)) {
      ++finished;
      ++outcome.ran;
      busy_s += end.wall_s;
      if (end.exit_code != 0) ++outcome.failed;
    }
    if (stop_signal() != 0 && supervisor.running() == 0) break;
    print_progress(false);
  }
  print_progress(true);
  outcome.interrupted_by = stop_signal();
  outcome.points_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// How two plans differ, "" if they are the same plan (the revision and the sweep file's path aside).
std::string plan_difference(const Json& old, const Json& now) {
  for (const char* key : {"axes", "metrics", "success", "plot_metric", "timeout_s"})
    if (old[key] != now[key]) return std::string(key) + " " + quoted(old[key]) + " there, " + quoted(now[key]) + " here";
  const Json& a = old["points"];
  const Json& b = now["points"];
  if (a.size() != b.size()) return std::to_string(a.size()) + " points there, " + std::to_string(b.size()) + " here";
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i]["id"] != b[i]["id"] || a[i]["overrides"] != b[i]["overrides"])
      return "point " + std::to_string(i) + " is " + a[i]["id"].get<std::string>() + " there, " + b[i]["id"].get<std::string>() +
             " here";
  return "";
}

// The local backend: the pool above.
class LocalPool : public PointBackend {
 public:
  explicit LocalPool(const SweepOptions& options) : options_(options) {}
  const char* name() const override { return "local"; }
  void check(const fs::path&, const SweepPlan&) const override {}
  bool run(const PointsToRun& points, SweepOutcome& outcome) override {
    run_local(points.out_dir, points.todo, options_, outcome, points.plan_json);
    return true;
  }

 private:
  const SweepOptions& options_;
};

}  // namespace

std::unique_ptr<PointBackend> make_point_backend(const SweepOptions& options) {
  switch (options.backend) {
    case SweepBackend::kLocal:
      return std::make_unique<LocalPool>(options);
    case SweepBackend::kSlurm:
      return make_slurm_backend(options);
  }
  throw std::logic_error("make_point_backend: a SweepBackend without a backend");
}

std::string describe_points(const SweepPlan& plan) {
  std::string text;
  for (const auto& p : plan.points) {
    text += p.id();
    for (std::size_t a = 0; a < p.values.size(); ++a) text += "  " + plan.axis_keys[a] + "=" + p.values[a];
    text += "  seed=" + std::to_string(p.seed) + "\n";
  }
  return text;
}

int run_points(const fs::path& out_dir, const std::vector<int>& indices, const PointRunner& runner) {
  const Json plan = load_plan(out_dir);
  const Json& points = plan["points"];
  for (const int index : indices)
    if (index < 0 || index >= static_cast<int>(points.size()))
      throw input_error((out_dir / kPlanFile).string(), "points",
                        "no point " + std::to_string(index) + "; expected 0 to " + std::to_string(points.size() - 1));
  install_stop_signals();
  // One after another (a task has one CPU) in one worker; a stop leaves the rest not run, for the next sweep to submit.
  PointSupervisor supervisor(out_dir, plan, runner);
  for (const int index : indices) {
    if (stop_signal() != 0) break;
    supervisor.start(index);
    std::vector<PointEnd> ended;
    while ((ended = supervisor.poll(kPoolPoll)).empty()) {}
    // One line a point on the task's stdout (its Slurm output file): which point ran, how it ended.
    std::printf("sweep point %s: exit %d, %.3f s\n", points[index]["id"].get<std::string>().c_str(), ended.front().exit_code,
                ended.front().wall_s);
    std::fflush(stdout);
  }
  return 0;
}

SweepOutcome run_sweep(const SweepPlan& plan, const SweepOptions& options) {
  SweepOutcome outcome;
  outcome.points = static_cast<int>(plan.points.size());
  const fs::path out_dir = fs::absolute(options.out_dir).lexically_normal();
  const bool earlier = fs::exists(out_dir / kPlanFile);
  if (options.resume && !earlier)
    throw input_error("command line", "--resume", "'" + out_dir.string() + "' holds no earlier sweep (no plan.json)");
  const Json plan_j = plan_json(plan);
  // Only the same plan resumes: another would replace the table and mix its points with the old ones.
  if (earlier) {
    const std::string afresh = "; to start afresh, remove it (rm -r '" + out_dir.string() + "') or choose another --out";
    Json old;
    try {
      old = load_plan(out_dir);
    } catch (const InputError& e) {
      throw input_error("command line", "--out", "'" + out_dir.string() + "' holds a plan.json that is not a whole sweep plan (" +
                                                     e.what() + ")" + afresh);
    }
    const std::string difference = plan_difference(old, plan_j);
    if (!difference.empty())
      throw input_error("command line", "--out", "'" + out_dir.string() + "' holds another sweep's plan (" + difference +
                                                     "); the same plan resumes there" + afresh);
  }
  const std::unique_ptr<PointBackend> backend = make_point_backend(options);
  backend->check(out_dir, plan);
  // The sweep holds its directory; each point's run holds its own.
  OutDirLock lock(out_dir);
  write_file_atomically(out_dir / kPlanFile, plan_j.dump(1) + "\n");
  std::vector<int> todo;
  int retries = 0;
  double done_wall_s = 0.0;  // of the points done, for the Slurm backend's estimate of a point's wall time
  for (const Json& p : plan_j["points"]) {
    const PointRead read = read_point(out_dir, p);
    if (!needs_run(read)) {
      ++outcome.skipped;
      done_wall_s += read.record["wall_s"].get<double>();
      continue;
    }
    todo.push_back(p["index"].get<int>());
    retries += read.state == PointState::kRetry;
    if (read.state == PointState::kDamaged && !options.quiet)
      std::fprintf(stderr, "sweep: point %s is damaged (%s); running it again\n", p["id"].get<std::string>().c_str(),
                   read.damage.c_str());
  }
  // A point to run drops its old record now: until it runs again it is missing, never its old result.
  for (const int i : todo) {
    std::error_code ec;
    fs::remove(out_dir / kPointsDir / plan.points[i].id() / kPointFile, ec);
  }
  const std::string again = retries > 0 ? ", " + std::to_string(retries) + " of them again: failed for the machine's reasons" : "";
  if (!options.quiet)
    std::fprintf(stderr, "sweep: %d points, %d already done, %zu to run%s (%s) into %s\n", outcome.points, outcome.skipped,
                 todo.size(), again.c_str(), backend->name(), out_dir.c_str());
  if (!todo.empty()) {
    const PointsToRun points{out_dir, plan, plan_j, todo, outcome.skipped > 0 ? done_wall_s / outcome.skipped : 0.0};
    if (!backend->run(points, outcome)) return outcome;
  }
  aggregate_sweep(out_dir, options.quiet);
  // A stop during the aggregate (its plot script killed) is an interrupted sweep too.
  if (outcome.interrupted_by == 0) outcome.interrupted_by = stop_signal();
  return outcome;
}

}  // namespace quadsim::app
