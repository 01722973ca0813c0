// quadsim: the command line (app/cli/cli.h); app/main.cc and the Python module's
// `python3 -m quadsim` both run it.
#include "app/cli/cli.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "app/bench/bench.h"
#include "app/config/config_io.h"
#include "app/scenarios/render_tools.h"
#include "app/outputs/output_file.h"
#include "app/report/report.h"
#include "app/run/run.h"
#include "app/simulation/simulation_impl.h"
#include "app/run/run_common.h"
#include "app/config/run_config.h"
#include "app/scenarios/scenario.h"
#include "app/cli/exit_codes.h"
#include "app/cli/schema_doc.h"
#include "app/sweep/sweep.h"
#include "app/sweep/sweep_run.h"
#include "app/sweep/sweep_slurm.h"
#include "core/input_error.h"

namespace {

// Exit codes: app/cli/exit_codes.h's table (what `quadsim schema cli` lists), also in --help and
// in docs/guides/running.md's table (tests/app/cli_parity_test.cc produces each from a real case).
constexpr int kExitOk = quadsim::app::exit_code("ok");
constexpr int kExitBadInput = quadsim::app::exit_code("bad_input");
constexpr int kExitDiverged = quadsim::app::exit_code("diverged");
constexpr int kExitFell = quadsim::app::exit_code("fell");
constexpr int kExitVideoFailed = quadsim::app::exit_code("video_failed");
constexpr int kExitOutputFailed = quadsim::app::exit_code("output_failed");
constexpr int kExitSlurmFailed = quadsim::app::exit_code("slurm_failed");
constexpr int kExitSignalBase = quadsim::app::kSignalExitBase;
constexpr int kExitInternal = quadsim::app::exit_code("internal");
static_assert(kExitOk == 0 && kExitBadInput > 0 && kExitDiverged > 0 && kExitFell > 0 && kExitVideoFailed > 0 &&
                  kExitOutputFailed > 0 && kExitSlurmFailed > 0 && kExitInternal > 0,
              "every exit code the CLI returns is a name of app::kExitCodes");

// --help: the top level lists the commands; each command's own help has its
// examples, outputs and exit codes (tests/app/cli_parity_test.cc checks the codes against the code).
constexpr const char* kFooter = R"(
Examples:
  quadsim run configs/trot.yaml                  stand 1 s, then trot at 0.5 m/s: log, plots, report in out/trot/
  quadsim validate configs/trot.yaml             check a config without running it
  quadsim sweep configs/sweeps/speed_gaits.yaml --jobs 2      a study of many runs
  quadsim report out/trot                        rebuild a run's report.html
  quadsim bench mpc                              MPC solve times, as JSON
  quadsim render-figures configs/stand.yaml --times 0 0.5 1  a strip of frames (PNG)

quadsim COMMAND --help says each command's options, outputs and exit codes; docs/README.md maps the rest.

Exit codes: 0 ok, 2 bad input or command line (one line naming file, key, value, expectation; nothing
            written), also an out directory a run cannot use (not writable, another run's, holding a
            symbolic link), 3 simulation diverged, 4 robot fell, 5 the video failed,
            6 an output could not be written once the run started (disk full, I/O error, a symbolic link
            where a file outside --out goes, such as --strip), 7 sweep --backend slurm: sbatch or squeue
            failed, 128 + signal: stopped by SIGHUP (129), SIGINT (130) or SIGTERM (143), outputs written,
            70 internal error (a bug in quadsim; please report it).
)";

constexpr const char* kRunFooter = R"(
Examples:
  quadsim run configs/trot.yaml                  stand 1 s, then trot at 0.5 m/s, outputs in out/trot/
  quadsim run configs/trot.yaml --video trot.mp4 the same with a video (also pace, pronk, gallop, walk,
                                                 bound, turn, push, rough, step, thesis_schedule)
  quadsim run configs/trot.yaml --set locomotion.mpc.rate_hz=100 --set locomotion.mpc.async=true
  quadsim run configs/stand.yaml --out /tmp/s --duration 3 --set stand.kp_Nm_per_rad=[200,200,200]
  quadsim run configs/swing_leg.yaml             thesis Sect. 3.2: one leg's foot on a 2.5 cm circle
  quadsim run configs/stand.yaml --video stand.mp4 --frames frames/   video and PNG frames
  quadsim run configs/trot.yaml --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["vx_mean_mps"])'

Outputs (in --out, default out/<config name>/):
  config.resolved.yaml  every value used, defaults included (a valid config itself)
  log.csv               time series; the header names each channel with its unit suffix
  report.html           the run on one page, offline: verdict, key figures, plots, video, events, 3D replay
  summary.json          written last: every figure of the run (docs/reference/summary.md)
On stdout, one line: how the run ended, where report.html is, and the exit code
(with --json: summary.json's text instead, and that line on stderr unless --quiet).

Exit codes: 0 ok, 2 bad input or command line (one line on stderr; nothing written), also an --out
            a run cannot use (not writable, another run's, holding a symbolic link), 3 simulation
            diverged (summary says when and where), 4 robot fell, 5 the video failed (ffmpeg missing
            or failing; the other outputs are written), 6 an output could not be written once the run
            started (disk full, I/O error), 128 + signal: stopped by SIGHUP (129), SIGINT (130) or
            SIGTERM (143) at the next step, outputs written and summary.json saying "interrupted": true,
            70 internal error (a bug in quadsim; please report it).
)";

constexpr const char* kValidateFooter = R"(
Examples:
  quadsim validate configs/stand.yaml            every check a run makes; prints the scenario, writes nothing
  quadsim validate configs/trot.yaml --set locomotion.commands[1].vx_mps=1.0

Exit codes: 0 the run would start, 2 bad input or command line (the one line a run would print),
            70 internal error (a bug in quadsim; please report it).
)";

constexpr const char* kRenderFiguresFooter = R"(
Examples:
  quadsim render-figures configs/stand.yaml --times 0 0.2 0.4 1       a strip of frames (PNG)

Exit codes: 0 ok (the strip's path on stdout), 2 bad input or command line, 6 the strip could not be
            written (disk full, I/O error, a symbolic link at --strip), 70 internal error.
)";

constexpr const char* kBenchFooter = R"(
Examples:
  quadsim bench physics                          physics speed
  quadsim bench mpc [--robot robots/a1/a1.yaml]  MPC solve times (CPU and wall) on the loop's 300 problems of a trot, vs MUMPS
  quadsim bench trot                             real-time factor of a 20 s trot and where the time goes
  quadsim bench render                           frame cost and real-time factor with video
  quadsim bench soak [--duration 3600]           memory (RSS) over a long trot, and with video: growth per hour
  quadsim bench sweep                            sweep throughput with 1 and 2 workers, per-point overhead,
                                                 Slurm submit-to-start latency when a controller answers
Each prints a JSON object of figures on stdout.

Exit codes: 0 ok, 2 bad command line, 70 internal error (a bug in quadsim; please report it).
)";

constexpr const char* kSweepFooter = R"(
Examples:
  quadsim sweep configs/sweeps/speed_gaits.yaml --jobs 2      every point its own run, then
                                                 sweep.csv, sweep.json and plots in out/sweeps/speed_gaits/
  quadsim sweep configs/sweeps/terrain.yaml --dry-run         list the points without running them
  quadsim sweep configs/sweeps/push_recovery.yaml --backend slurm --partition short --wait
  quadsim sweep aggregate out/sweeps/speed_gaits             rebuild the table and plots from the points

Exit codes: 0 the sweep ran, whatever its points did (a point that fell, diverged, crashed or timed out
            is a result: its status and reason are in sweep.csv), 2 bad input or command line (also an
            --out a sweep cannot use), 6 an output could not be written, 7 --backend slurm: sbatch or
            squeue failed (not installed, no controller, bad partition), 128 + signal: interrupted,
            finished points kept (re-run to resume), 70 internal error.
)";

constexpr const char* kReportFooter = R"(
Examples:
  quadsim report out/trot                        rebuild a run's report.html (its path on stdout)

Exit codes: 0 ok, 2 not a finished run's out directory, or a file of it that is bad input (one line),
            6 the page could not be written, 70 internal error.
)";

constexpr const char* kSchemaFooter = R"(
Examples:
  quadsim schema config                          every configuration key: type, unit, default, range, meaning
  quadsim schema cli > docs/reference/cli.md     what scripts/regenerate_reference.sh writes, one page each

Exit codes: 0 ok, 2 an unknown or missing topic (one line), 6 the page could not be written to stdout,
            70 internal error (a bug in quadsim; please report it).
)";

// A positional quadsim checks itself (after CLI11, so an unknown option is named first) is marked
// with this text; the usage line then shows it as required (CLI11 brackets every optional one).
constexpr const char* kRequiredText = "TEXT REQUIRED";
class Formatter : public CLI::Formatter {
 public:
  std::string make_option_usage(const CLI::Option* opt) const override {
    const std::string usage = CLI::Formatter::make_option_usage(opt);
    const bool ours = opt->get_option_text() == kRequiredText;
    return ours && usage.size() > 2 && usage.front() == '[' ? usage.substr(1, usage.size() - 2) : usage;
  }
};

// Set by app/CMakeLists.txt from project(VERSION).
#ifndef QUADSIM_VERSION
#define QUADSIM_VERSION "unknown"
#endif

constexpr const char* kCommandLine = "command line";

std::filesystem::path default_out_dir(const std::filesystem::path& config) {
  return std::filesystem::path("out") / config.stem();
}

// CLI11's messages may span lines; ours are one.
std::string one_line(std::string text) {
  while (!text.empty() && text.back() == '\n') text.pop_back();
  for (char& c : text)
    if (c == '\n') c = ' ';
  return text;
}

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

// --duration: a number, finite and > 0 here; its step count is checked against
// the config's physics.dt_s once that is loaded (app::step_count).
double duration_value(const std::string& text) {
  double value = 0.0;
  const char* begin = text.data() + (text.starts_with('+') ? 1 : 0);  // from_chars takes no '+'
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value) || value <= 0.0)
    throw quadsim::input_error(kCommandLine, "--duration", "value '" + text + "', expected a finite number of seconds > 0");
  return value;
}

// Every path on the command line must be valid UTF-8 (app::check_utf8_path says why).
void check_utf8_paths(const std::vector<std::pair<const char*, std::string>>& paths) {
  for (const auto& [option, path] : paths)
    if (!path.empty()) quadsim::app::check_utf8_path(kCommandLine, option, path);
}

// A directory named on the command line (--out, --frames, --video's) must be
// one a run can create or fill: checked before anything is written, by
// validate too (a path under a file, or a read-only parent, would otherwise
// fail mid-run as an internal error).
void check_writable_dir(const std::string& option, const std::string& value, const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path existing = fs::absolute(dir, ec);
  while (!fs::exists(existing, ec) && existing.has_parent_path() && existing != existing.parent_path())
    existing = existing.parent_path();
  if (!fs::is_directory(existing, ec))
    throw quadsim::input_error(kCommandLine, option, "'" + value + "': '" + existing.string() + "' is not a directory");
  if (::access(existing.c_str(), W_OK | X_OK) != 0)
    throw quadsim::input_error(kCommandLine, option, "'" + value + "': cannot write into '" + existing.string() + "' (" +
                                                         std::strerror(errno) + ")");
}

// What the command line said, for the command functions below.
struct CommandLine {
  std::string config_file;
  std::string out_dir;
  std::string duration_text;
  std::vector<std::string> overrides;
  bool quiet = false;
  bool json = false;    // run: summary.json's text on stdout instead of the closing line
  bool report = true;  // a sweep's point: its sweep file's report
  std::string video_file;
  std::string frames_dir;
  std::vector<double> figure_times;
  std::string strip_file;
  std::string bench_what;
  std::string bench_robot;  // bench mpc: the robot YAML whose trot the problems come from (empty: the Laikago)
  // sweep
  std::string sweep_dir;
  std::vector<int> sweep_indices;
  int jobs = 0;
  std::string backend = "local";
  bool resume = false;
  bool dry_run = false;
  bool wait = false;
  std::string partition;
  double time_min = 0.0;
  int mem_mb = 0;
  int throttle = -1;
  int max_points = 0;  // 0: the sweep file's max_points
  int bench_steps = 5000;
  double soak_duration_s = 3600.0;        // issue 13: a 1 h trot
  double soak_video_duration_s = 600.0;   // the video case: 10 min (frames cost 3x the physics)
};

// A summary number as the closing line shows it: %.*f, or "?" when it is null (a statistic of no samples).
std::string fixed(const nlohmann::json& value, int digits) {
  if (!value.is_number()) return "?";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, value.get<double>());
  return buf;
}

// A run's last word on stdout: how it ended, where to look first, and the exit code it returns,
// e.g. "quadsim: walked 10.0 s at 0.49 m/s (command 0.50), report out/trot/report.html (exit 0)".
std::string closing_line(quadsim::app::ScenarioKind kind, const quadsim::app::Summary& s, const std::filesystem::path& out,
                         bool report, int code) {
  using quadsim::app::ScenarioKind;
  constexpr int kTimeDigits = 1, kEventDigits = 3, kSpeedDigits = 2;
  const std::string ran_s = fixed(s.value("sim_time_s", nlohmann::json()), kTimeDigits) + " s";
  std::string what;
  if (s.value("interrupted", false)) {
    const nlohmann::json signal = s.value("signal", nlohmann::json());
    what = "stopped by " + (signal.is_string() ? signal.get<std::string>() : std::string("interrupt()")) + " at t = " +
           fixed(s.value("sim_time_s", nlohmann::json()), kEventDigits) + " s";
  } else if (s.value("diverged", false)) {
    what = "diverged at t = " + fixed(s.value("diverged_at_s", nlohmann::json()), kEventDigits) + " s (" + s.value("diverged_where", std::string()) + ")";
  } else if (s.value("fell", false)) {
    what = "fell at t = " + fixed(s.value("fell_at_s", nlohmann::json()), kEventDigits) + " s";
  } else if (kind == ScenarioKind::kLocomotion) {
    what = "walked " + ran_s + " at " + fixed(s.value("vx_mean_mps", nlohmann::json()), kSpeedDigits) + " m/s (command " +
           fixed(s.value("vx_cmd_mps", nlohmann::json()), kSpeedDigits) + ")";
  } else if (kind == ScenarioKind::kStand) {
    what = "stood " + ran_s;
  } else {
    constexpr double kMmPerM = 1e3;
    const nlohmann::json error_m = s.value("foot_error_max_m", nlohmann::json());
    what = "traced the foot's circle for " + ran_s + ", foot error at most " +
           fixed(error_m.is_number() ? nlohmann::json(kMmPerM * error_m.get<double>()) : error_m, kSpeedDigits) + " mm";
  }
  if (code == kExitVideoFailed) what += ", but the video failed (summary.json: video.error)";
  const std::string where = report ? "report " + (out / quadsim::app::kReportFileName).string() : "outputs in " + out.string();
  return "quadsim: " + what + ", " + where + " (exit " + std::to_string(code) + ")";
}

// run and validate: the same setup; validate stops before the loop.
int run_command(CommandLine c, bool validate_only) {
  using namespace quadsim;
  check_utf8_paths({{"config", c.config_file}, {"--out", c.out_dir}, {"--video", c.video_file}, {"--frames", c.frames_dir}});
  const std::optional<double> duration_s = c.duration_text.empty() ? std::nullopt : std::optional(duration_value(c.duration_text));
  app::RunConfig config = app::load_run_config(c.config_file, c.overrides);
  if (duration_s) {
    app::step_count(*duration_s, config.physics.dt_s, kCommandLine, "--duration");
    config.duration_s = *duration_s;
  }
  // An option the scenario cannot honour is an error, never silently dropped.
  if (!app::records_video(config.scenario) && (!c.video_file.empty() || !c.frames_dir.empty()))
    throw quadsim::input_error(kCommandLine, c.video_file.empty() ? "--frames" : "--video",
                               "scenario " + std::string(app::kScenarioNames(config.scenario)) +
                                   " records no video (it has no world to film)");
  // Paths from the command line are the user's, relative to the working directory.
  if (!c.video_file.empty()) {
    config.video.enabled = true;
    config.video.file = std::filesystem::absolute(c.video_file).string();
  }
  if (!c.frames_dir.empty()) config.video.frames_dir = std::filesystem::absolute(c.frames_dir).string();
  // validate is the run's setup without the loop: the same checks, nothing written.
  std::unique_ptr<app::Scenario> scenario = app::prepare(config, c.config_file);
  // The command line's output paths last, so a bad config is reported the same by run and validate.
  const std::filesystem::path out = c.out_dir.empty() ? default_out_dir(c.config_file) : std::filesystem::path(c.out_dir);
  check_writable_dir("--out", out.string(), out);
  if (!c.video_file.empty())
    check_writable_dir("--video", c.video_file, std::filesystem::absolute(c.video_file).parent_path());
  if (!c.frames_dir.empty()) check_writable_dir("--frames", c.frames_dir, c.frames_dir);
  if (validate_only) {
    std::printf("%s: ok (%s)\n", c.config_file.c_str(), scenario->describe().c_str());
    for (const std::string& line : scenario->details()) std::printf("%s\n", line.c_str());
    return kExitOk;
  }
  app::install_stop_signals();
  quadsim::SimulationOptions options;
  options.out = out;
  options.progress = !c.quiet;
  options.report = c.report;
  quadsim::Simulation simulation = app::make_simulation(config, c.config_file, options, std::move(scenario));
  simulation.run_until(config.duration_s);
  const app::RunResult result = app::finish_run(simulation);
  const app::Summary& summary = result.summary;
  // The summary decides: a signal after summary.json was composed is not the run's outcome (docs/design/reliability.md).
  const bool interrupted = summary.value("interrupted", false);
  const int code = interrupted         ? kExitSignalBase + app::stop_signal()
                   : result.diverged   ? kExitDiverged
                   : result.fell       ? kExitFell
                   : result.video_failed ? kExitVideoFailed
                                         : kExitOk;
  if (interrupted)
    std::fprintf(stderr, "quadsim: interrupted by %s at t = %.4g s; outputs written\n",
                 app::signal_name(app::stop_signal()).c_str(), summary["sim_time_s"].get<double>());
  if (result.diverged)
    std::fprintf(stderr, "quadsim: simulation diverged at t = %.4f s: %s\n", summary["diverged_at_s"].get<double>(),
                 summary["diverged_where"].get<std::string>().c_str());
  const std::string closing = closing_line(config.scenario, summary, out, c.report, code);
  std::printf("%s\n", c.json ? summary.dump(2).c_str() : closing.c_str());
  // stdout is an output too (a pipe, a file on a full disk): checked.
  if (std::fflush(stdout) != 0) {
    std::fprintf(stderr, "quadsim: error: cannot write the %s to stdout: %s\n", c.json ? "summary" : "closing line",
                 std::strerror(errno));
    return kExitOutputFailed;
  }
  if (c.json && !c.quiet) std::fprintf(stderr, "%s\n", closing.c_str());
  return code;
}

int render_figures_command(const CommandLine& c) {
  using namespace quadsim;
  check_utf8_paths({{"config", c.config_file}, {"--out", c.out_dir}, {"--strip", c.strip_file}});
  const app::RunConfig config = app::load_run_config(c.config_file, c.overrides);
  app::RunOptions options;
  options.config_path = c.config_file;
  options.out_dir = c.out_dir.empty() ? std::filesystem::path("out/figures") / std::filesystem::path(c.config_file).stem()
                                    : std::filesystem::path(c.out_dir);
  options.progress = false;
  const std::filesystem::path strip = c.strip_file.empty() ? options.out_dir / "strip.png" : std::filesystem::path(c.strip_file);
  app::render_strip(config, options, c.figure_times, strip);
  std::printf("%s\n", strip.string().c_str());
  return kExitOk;
}

int run_point_in_process(const std::string& base, const std::filesystem::path& out_dir,
                         const std::vector<std::string>& overrides, bool report);

int bench_command(const CommandLine& c) {
  using namespace quadsim;
  constexpr int kMpcProblems = 300;      // issue 5: at least 300 trot problems
  constexpr double kTrotDuration_s = 20.0;  // issue 6: a 20 s trot
  nlohmann::json figures_json = c.bench_what == "render" ? app::bench_render()
                                      : c.bench_what == "mpc"  ? app::bench_mpc(kMpcProblems, c.bench_robot)
                                      : c.bench_what == "trot" ? app::bench_trot(kTrotDuration_s)
                                      : c.bench_what == "sweep" ? app::bench_sweep(run_point_in_process)
                                      : c.bench_what == "soak"  ? app::bench_soak(c.soak_duration_s, c.soak_video_duration_s)
                                                             : app::bench_physics(c.bench_steps);
  figures_json["malloc_library"] = app::malloc_library();  // the figures depend on it (app/CMakeLists.txt)
  std::printf("%s\n", figures_json.dump(2).c_str());
  return kExitOk;
}

// The executable itself, for the sweep's workers and array tasks.
std::filesystem::path self_executable() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find quadsim's own executable: " + ec.message());
  return self;
}

// A command's exceptions as exit codes, each with one line on stderr.
int guarded(const std::function<int()>& command) {
  using namespace quadsim;
  try {
    return command();
  } catch (const InputError& e) {
    std::fprintf(stderr, "quadsim: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const app::SlurmError& e) {
    std::fprintf(stderr, "quadsim: error: %s\n", e.what());
    return kExitSlurmFailed;
  } catch (const app::OutputError& e) {
    std::fprintf(stderr, "quadsim: error: %s; the run stopped\n", e.what());
    return kExitOutputFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadsim: internal error: %s\n", e.what());
    return kExitInternal;
  }
}

// A sweep's point, exactly as `quadsim run BASE --out DIR --quiet --set ...` runs it.
int run_point_in_process(const std::string& base, const std::filesystem::path& out_dir,
                         const std::vector<std::string>& overrides, bool report) {
  CommandLine c;
  c.config_file = base;
  c.out_dir = out_dir.string();
  c.overrides = overrides;
  c.quiet = true;
  c.report = report;
  return guarded([&] { return run_command(c, false); });
}

int sweep_command(const CommandLine& c, bool aggregate, bool point) {
  using namespace quadsim;
  if (point) return app::run_points(c.sweep_dir, c.sweep_indices, run_point_in_process);
  if (aggregate) {
    // Interrupted like every command: the plot script is stopped and the exit says so.
    app::install_stop_signals();
    app::aggregate_sweep(c.sweep_dir, c.quiet);
    if (app::stop_signal() != 0) {
      std::fprintf(stderr, "quadsim: sweep aggregate interrupted by %s\n", app::signal_name(app::stop_signal()).c_str());
      return kExitSignalBase + app::stop_signal();
    }
    return kExitOk;
  }
  const app::SweepPlan plan =
      app::load_sweep(c.config_file, c.max_points > 0 ? std::optional<int>(c.max_points) : std::nullopt);
  if (c.dry_run) {
    std::printf("%s", app::describe_points(plan).c_str());
    std::printf("%zu points\n", plan.points.size());
    return kExitOk;
  }
  app::SweepOptions options;
  options.out_dir = c.out_dir.empty() ? std::filesystem::path("out/sweeps") / std::filesystem::path(c.config_file).stem()
                                      : std::filesystem::path(c.out_dir);
  check_writable_dir("--out", options.out_dir.string(), options.out_dir);
  for (const auto& [backend, name] : app::kSweepBackendNames)
    if (c.backend == name) options.backend = backend;
  options.jobs = c.jobs;
  options.resume = c.resume;
  options.wait = c.wait;
  options.quiet = c.quiet;
  options.slurm = plan.spec.slurm;
  if (!c.partition.empty()) options.slurm.partition = c.partition;
  if (c.time_min > 0.0) options.slurm.time_min = c.time_min;
  if (c.mem_mb > 0) options.slurm.mem_mb = c.mem_mb;
  if (c.throttle >= 0) options.slurm.throttle = c.throttle;
  options.quadsim = self_executable();
  options.runner = run_point_in_process;
  app::install_stop_signals();
  const app::SweepOutcome outcome = app::run_sweep(plan, options);
  if (options.backend == app::SweepBackend::kSlurm && !c.wait && !outcome.slurm_job_id.empty()) {
    std::printf("%s\n", outcome.slurm_job_id.c_str());
    std::fprintf(stderr, "sweep: when job %s has ended: quadsim sweep aggregate %s\n", outcome.slurm_job_id.c_str(),
                 std::filesystem::absolute(options.out_dir).lexically_normal().c_str());
  }
  if (outcome.interrupted_by != 0) {
    std::fprintf(stderr, "quadsim: sweep interrupted by %s; finished points kept, re-run to resume\n",
                 app::signal_name(outcome.interrupted_by).c_str());
    return kExitSignalBase + outcome.interrupted_by;
  }
  return kExitOk;
}

}  // namespace

namespace quadsim::app {

int cli_main(int argc, char** argv) {
  using namespace quadsim;
  CLI::App cli{"quadsim: model-based quadruped locomotion in a headless Bullet world (1 kHz).\n"
               "Reproduces \"Control of a quadruped leg using an analytical approach\" (2021).",
               "quadsim"};
  cli.formatter(std::make_shared<Formatter>());
  cli.set_version_flag("--version", std::string("quadsim ") + QUADSIM_VERSION + " (git " + app::git_revision() + ")");

  CommandLine c;
  std::string& config_file = c.config_file;
  std::string& out_dir = c.out_dir;
  std::vector<std::string>& overrides = c.overrides;
  // validate is the run's setup, so it takes the run's command line and checks all of it.
  auto add_run_options = [&](CLI::App* sub) {
    sub->add_option("config", config_file, "Scenario YAML (e.g. configs/stand.yaml)")->option_text(kRequiredText);
    sub->add_option("--out", out_dir, "Output directory (default out/<config name>)");
    sub->add_option("--duration", c.duration_text, "Simulated seconds; overrides duration_s");
    // One value per --set: `--set a=1 cfg.yaml` leaves cfg.yaml the config, not a second override.
    sub->add_option("--set", overrides, "Override a config value: key.path=value (YAML), repeatable")->allow_extra_args(false);
    sub->add_flag("--quiet", c.quiet, "No progress on stderr");
    sub->add_option("--video", c.video_file, "Write an MP4 (H.264) of the run to this file; sets video.enabled");
    sub->add_option("--frames", c.frames_dir, "Write every video frame as PNG into this directory (video.frames_dir)");
  };
  CLI::App* run = cli.add_subcommand("run", "Run a scenario and write its log, plots, report and summary.");
  add_run_options(run);
  run->add_flag("--json", c.json, "Print summary.json's text on stdout instead of the one closing line");
  run->footer(kRunFooter);

  std::vector<double>& figure_times = c.figure_times;
  std::string& strip_file = c.strip_file;
  CLI::App* figures = cli.add_subcommand("render-figures", "Render a strip of frames of a scenario at given times (PNG).");
  figures->add_option("config", config_file, "Scenario YAML")->option_text(kRequiredText);
  figures->footer(kRenderFiguresFooter);
  figures->add_option("--times", figure_times, "Simulated times of the frames, s")->required()->expected(1, -1);
  figures->add_option("--out", out_dir, "Output directory (default out/figures/<config name>)");
  figures->add_option("--strip", strip_file, "Strip PNG (default <out>/strip.png)");
  figures->add_option("--set", overrides, "Override a config value: key.path=value (YAML), repeatable")->allow_extra_args(false);

  CLI::App* validate = cli.add_subcommand(
      "validate", "Check a scenario (and its robot and URDF) and run's options without running it; writes nothing.");
  add_run_options(validate);
  validate->footer(kValidateFooter);

  std::string& bench_what = c.bench_what;
  int& bench_steps = c.bench_steps;
  CLI::App* bench = cli.add_subcommand("bench", "Benchmarks; print a JSON object of figures.");
  bench->footer(kBenchFooter);
  bench->add_option("what", bench_what, "What to measure")->required()->check(CLI::IsMember({"physics", "mpc", "trot", "render", "sweep", "soak"}));
  bench->add_option("--robot", c.bench_robot, "mpc: robot YAML whose trot the problems are recorded from (default: the Laikago), e.g. robots/a1/a1.yaml");
  bench->add_option("--steps", bench_steps, "Timed physics steps per case")->check(CLI::Range(100, 10000000));
  bench->add_option("--duration", c.soak_duration_s, "soak: simulated seconds of the trot without video (default 3600)")
      ->check(CLI::Range(10.0, 1e6));
  bench->add_option("--video-duration", c.soak_video_duration_s,
                    "soak: simulated seconds of the trot with a 160x120 video, 0 for none (default 600)")
      ->check(CLI::Range(0.0, 1e6));

  CLI::App* sweep = cli.add_subcommand("sweep", "Run a study: a base scenario over a grid or sample of parameters and seeds,\n"
                                                "every point its own process, locally or as a Slurm job array.");
  sweep->footer(kSweepFooter);
  sweep->add_option("sweep_file", config_file, "Sweep YAML (e.g. configs/sweeps/speed_gaits.yaml; docs/guides/sweeps.md)");
  sweep->add_option("--out", out_dir, "Output directory (default out/sweeps/<sweep name>); re-running into it resumes");
  sweep->add_option("--jobs,-j", c.jobs, "Local worker processes (default: the number of cores)")->check(CLI::Range(1, 1024));
  std::vector<std::string> backends;
  for (const auto& [backend, name] : app::kSweepBackendNames) backends.push_back(name);
  sweep->add_option("--backend", c.backend, "Where the points run: local or slurm")->check(CLI::IsMember(backends));
  sweep->add_flag("--resume", c.resume, "Run only the points not done yet (the default into an existing out dir; "
                                        "with this flag, an out dir with no earlier sweep is an error)");
  sweep->add_flag("--dry-run", c.dry_run, "Check the sweep file and print its points; run and write nothing");
  sweep->add_option("--max-points", c.max_points,
                    "Refuse a plan of more points than this (default: the sweep file's max_points, 100000)")
      ->check(CLI::Range(1, app::kMaxMaxPoints));
  sweep->add_flag("--wait", c.wait, "slurm: wait for the job array to end, then aggregate");
  sweep->add_flag("--quiet", c.quiet, "No progress on stderr");
  sweep->add_option("--partition", c.partition, "slurm: partition (overrides slurm.partition)");
  sweep->add_option("--time-min", c.time_min, "slurm: time limit per task, minutes (overrides slurm.time_min)")
      ->check(CLI::Range(1.0, 10080.0));
  sweep->add_option("--mem-mb", c.mem_mb, "slurm: memory per task, MB (overrides slurm.mem_mb)")->check(CLI::Range(64, 1048576));
  sweep->add_option("--throttle", c.throttle, "slurm: at most this many tasks at once (%N; 0 = no limit)")
      ->check(CLI::Range(0, 100000));
  CLI::App* sweep_aggregate = sweep->add_subcommand("aggregate", "Rebuild sweep.csv, sweep.json and the plots from a sweep's out directory.");
  sweep_aggregate->add_option("dir", c.sweep_dir, "The sweep's out directory")->required();
  sweep_aggregate->add_flag("--quiet", c.quiet, "No summary line on stderr");
  CLI::App* sweep_point = sweep->add_subcommand("point", "Run points of a sweep, one after another (what a Slurm array task runs).");
  sweep_point->add_option("dir", c.sweep_dir, "The sweep's out directory")->required();
  sweep_point->add_option("index", c.sweep_indices, "The points' indices")->required()->check(CLI::NonNegativeNumber);
  std::string report_dir;
  CLI::App* report = cli.add_subcommand("report", "Rebuild a finished run's report.html from its out directory.");
  report->add_option("out_dir", report_dir, "A run's out directory")->required();
  report->footer(kReportFooter);

  // quadsim schema TOPIC: a generated reference page, docs/reference/<topic>.md (app/cli/schema_doc.h).
  std::string schema_topic;
  CLI::App* schema = cli.add_subcommand("schema", "Print a reference page as Markdown (the committed docs/reference/<topic>.md).");
  schema->add_option("topic", schema_topic, "config (every key), summary (summary.json), log (log.csv) or cli (commands, exit codes)")
      ->required()
      ->check(CLI::IsMember(std::vector<std::string>(std::begin(app::kSchemaTopics), std::end(app::kSchemaTopics))));
  schema->footer(kSchemaFooter);
  // Last: a subcommand copies its parent's footer when it is made, and each has its own.
  cli.footer(kFooter);
  const auto schema_command = [&]() -> int {
    const std::string page = schema_topic == "config"    ? app::config_reference()
                             : schema_topic == "summary" ? app::summary_reference()
                             : schema_topic == "log"     ? app::log_reference()
                                                         : app::cli_reference(cli);
    if (std::fputs(page.c_str(), stdout) < 0 || std::fflush(stdout) != 0) {
      std::fprintf(stderr, "quadsim: error: cannot write the page to stdout: %s\n", std::strerror(errno));
      return kExitOutputFailed;
    }
    return kExitOk;
  };

  // Command-line syntax is bad input too: exit 2 with one line (CLI11 has its own codes).
  try {
    // A first word that is no command: named, with the nearest command (CLI11 says only "not expected").
    std::vector<std::string> commands;
    for (const CLI::App* sub : {run, validate, figures, bench, sweep, report, schema}) commands.push_back(sub->get_name());
    if (argc > 1 && argv[1][0] != '-' && std::find(commands.begin(), commands.end(), argv[1]) == commands.end())
      throw CLI::ParseError("unknown command '" + std::string(argv[1]) + "'" + config::did_you_mean(argv[1], commands) +
                                "; expected one of: " + joined(commands), 0);
    // `sweep agregate DIR` would read "agregate" as the sweep file: a near miss of a sweep command is named.
    if (argc > 2 && std::string(argv[1]) == sweep->get_name() && argv[2][0] != '-' && !std::filesystem::exists(argv[2]))
      if (const std::string near = config::did_you_mean(argv[2], {"aggregate", "point"}); !near.empty())
        throw CLI::ParseError("sweep: unknown command '" + std::string(argv[2]) + "'" + near +
                                  "; expected a sweep file, or one of: aggregate, point", 0);
    cli.parse(argc, argv);
    // Checked here rather than by CLI11, which reports a missing argument before an unknown one.
    if (cli.get_subcommands().empty()) throw CLI::ParseError("expected a command: run, validate, render-figures, bench, sweep, report or schema", 0);
    for (const CLI::App* sub : {run, validate, figures})
      if (*sub && config_file.empty()) throw CLI::ParseError(sub->get_name() + ": expected a config file (scenario YAML)", 0);
    if (*sweep && !*sweep_aggregate && !*sweep_point && config_file.empty())
      throw CLI::ParseError("sweep: expected a sweep file (or: sweep aggregate DIR)", 0);

  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "quadsim: error: %s: %s\n", kCommandLine, one_line(e.what()).c_str());
    return kExitBadInput;
  }

  return guarded([&]() -> int {
    if (*run || *validate) return run_command(c, static_cast<bool>(*validate));
    if (*figures) return render_figures_command(c);
    if (*bench) return bench_command(c);
    if (*sweep) return sweep_command(c, static_cast<bool>(*sweep_aggregate), static_cast<bool>(*sweep_point));
    if (*schema) return schema_command();
    if (*report) {
      app::write_report_from_dir(report_dir);
      std::printf("%s\n", (std::filesystem::path(report_dir) / app::kReportFileName).string().c_str());
    }
    return kExitOk;
  });
}

}  // namespace quadsim::app
