// quadsim: the command line.
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <optional>
#include <utility>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "app/bench.h"
#include "app/render_tools.h"
#include "app/output_file.h"
#include "app/run.h"
#include "app/run_common.h"
#include "app/run_config.h"
#include "app/scenario.h"
#include "core/input_error.h"

namespace {

// Exit codes, also listed in --help and in the README's table (tests/app/cli_parity_test.cc checks each).
constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitDiverged = 3;
constexpr int kExitFell = 4;
constexpr int kExitVideoFailed = 5;
constexpr int kExitOutputFailed = 6;
// A run stopped by a signal exits like a shell reports a signal: 128 + its number.
constexpr int kExitSignalBase = 128;
constexpr int kExitInternal = 70;

constexpr const char* kFooter = R"(
Examples:
  quadsim run configs/trot.yaml                  stand 1 s, then trot at 0.5 m/s: log, plots, summary in out/trot/
  quadsim run configs/trot.yaml --video trot.mp4 the same with a video (also pace, pronk, gallop, walk,
                                                 bound, turn, push, rough, step, thesis_schedule)
  quadsim run configs/trot.yaml --set locomotion.mpc.rate_hz=100 --set locomotion.mpc.async=true
  quadsim run configs/trot.yaml --set locomotion.mpc.linear_solver=mumps   Ipopt with MUMPS instead of our LDL^T
  quadsim run configs/stand.yaml                 stand for 10 s, outputs in out/stand/
  quadsim run configs/stand.yaml --out /tmp/s --duration 3 --set stand.kp_Nm_per_rad=[200,200,200]
  quadsim validate configs/stand.yaml            check a config without running it
  quadsim run configs/swing_leg.yaml             thesis Sect. 3.2: one leg's foot on a 2.5 cm circle
                                                 (Bullet plant; _analytic, _jt, _fast, _faster, _large vary it);
                                                 log, summary with foot_error_max_m, PNG plots in out/swing_leg/
  quadsim bench physics                          physics speed, as JSON
  quadsim bench mpc                              MPC solve times on 300 seeded trot problems, vs MUMPS
  quadsim bench trot                             real-time factor of a 20 s trot and where the time goes
  quadsim run configs/stand.yaml --video stand.mp4 --frames frames/   video and PNG frames
  quadsim render-figures configs/stand.yaml --times 0 0.2 0.4 1       a strip of frames (PNG)
  quadsim bench render                           frame cost and real-time factor with video

Outputs of a run (in --out, default out/<config name>/):
  config.resolved.yaml  every value used, defaults included (a valid config itself)
  log.csv               time series; the header names each channel with its unit suffix
  summary.json          written last: sim/wall time, real-time factor, fell, diverged,
                        base height statistics, tilt, git revision and config path

Exit codes: 0 ok, 2 bad input or command line (one line naming file, key, value, expectation;
            nothing written), 3 simulation diverged (summary says when and where), 4 robot fell,
            5 the video failed (ffmpeg missing or failing; the other outputs are written),
            6 an output could not be written (disk full, I/O error, a symbolic link in --out),
            128 + signal: stopped by SIGINT (130), SIGTERM (143) or SIGHUP (129) at the next step,
            outputs written and summary.json saying "interrupted": true,
            70 internal error (a bug in quadsim; please report it).
)";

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
  std::string video_file;
  std::string frames_dir;
  std::vector<double> figure_times;
  std::string strip_file;
  std::string bench_what;
  int bench_steps = 5000;
};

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
  // Paths from the command line are the user's, relative to the working directory.
  if (!c.video_file.empty()) {
    config.video.enabled = true;
    config.video.file = std::filesystem::absolute(c.video_file).string();
  }
  if (!c.frames_dir.empty()) config.video.frames_dir = std::filesystem::absolute(c.frames_dir).string();
  // validate is the run's setup without the loop: the same checks, nothing written.
  const std::unique_ptr<app::Scenario> scenario = app::prepare(config, c.config_file);
  // The command line's output paths last, so a bad config is reported the same by run and validate.
  const std::filesystem::path out = c.out_dir.empty() ? default_out_dir(c.config_file) : std::filesystem::path(c.out_dir);
  check_writable_dir("--out", out.string(), out);
  if (!c.video_file.empty())
    check_writable_dir("--video", c.video_file, std::filesystem::absolute(c.video_file).parent_path());
  if (!c.frames_dir.empty()) check_writable_dir("--frames", c.frames_dir, c.frames_dir);
  if (validate_only) {
    std::printf("%s: ok (%s)\n", c.config_file.c_str(), scenario->describe().c_str());
    return kExitOk;
  }
  app::RunOptions options;
  options.config_path = c.config_file;
  options.out_dir = out;
  options.progress = !c.quiet;
  app::install_stop_signals();
  const app::RunResult result = scenario->run(options);
  std::printf("%s\n", result.summary.dump(2).c_str());
  // The summary on stdout is an output too (a pipe, a file on a full disk): checked.
  if (std::fflush(stdout) != 0) {
    std::fprintf(stderr, "quadsim: error: cannot write the summary to stdout: %s\n", std::strerror(errno));
    return kExitOutputFailed;
  }
  if (const int signal = app::stop_signal()) {
    std::fprintf(stderr, "quadsim: interrupted by %s at t = %.4g s; outputs written\n",
                 app::signal_name(signal).c_str(), result.summary["sim_time_s"].get<double>());
    return kExitSignalBase + signal;
  }
  if (result.diverged) {
    std::fprintf(stderr, "quadsim: simulation diverged at t = %.4f s: %s\n",
                 result.summary["diverged_at_s"].get<double>(), result.summary["diverged_where"].get<std::string>().c_str());
    return kExitDiverged;
  }
  if (result.fell) return kExitFell;
  return result.video_failed ? kExitVideoFailed : kExitOk;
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

int bench_command(const CommandLine& c) {
  using namespace quadsim;
  constexpr int kMpcProblems = 300;      // issue 5: at least 300 trot problems
  constexpr double kTrotDuration_s = 20.0;  // issue 6: a 20 s trot
  const nlohmann::json figures_json = c.bench_what == "render" ? app::bench_render()
                                      : c.bench_what == "mpc"  ? app::bench_mpc(kMpcProblems)
                                      : c.bench_what == "trot" ? app::bench_trot(kTrotDuration_s)
                                                             : app::bench_physics(c.bench_steps);
  std::printf("%s\n", figures_json.dump(2).c_str());
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace quadsim;
  CLI::App cli{"quadsim: model-based quadruped locomotion in a headless Bullet world (1 kHz).\n"
               "Reproduces \"Control of a quadruped leg using an analytical approach\" (2021).",
               "quadsim"};
  cli.footer(kFooter);
  cli.set_version_flag("--version", std::string("quadsim ") + QUADSIM_VERSION + " (git " + app::git_revision() + ")");

  CommandLine c;
  std::string& config_file = c.config_file;
  std::string& out_dir = c.out_dir;
  std::vector<std::string>& overrides = c.overrides;
  // validate is the run's setup, so it takes the run's command line and checks all of it.
  auto add_run_options = [&](CLI::App* sub) {
    sub->add_option("config", config_file, "Scenario YAML (e.g. configs/stand.yaml)");
    sub->add_option("--out", out_dir, "Output directory (default out/<config name>)");
    sub->add_option("--duration", c.duration_text, "Simulated seconds; overrides duration_s");
    sub->add_option("--set", overrides, "Override a config value: key.path=value (YAML), repeatable");
    sub->add_flag("--quiet", c.quiet, "No progress on stderr");
    sub->add_option("--video", c.video_file, "Write an MP4 (H.264) of the run to this file; sets video.enabled");
    sub->add_option("--frames", c.frames_dir, "Write every video frame as PNG into this directory (video.frames_dir)");
  };
  CLI::App* run = cli.add_subcommand("run", "Run a scenario and write its log, plots and summary.");
  add_run_options(run);

  std::vector<double>& figure_times = c.figure_times;
  std::string& strip_file = c.strip_file;
  CLI::App* figures = cli.add_subcommand("render-figures", "Render a strip of frames of a scenario at given times (PNG).");
  figures->add_option("config", config_file, "Scenario YAML");
  figures->add_option("--times", figure_times, "Simulated times of the frames, s")->required()->expected(1, -1);
  figures->add_option("--out", out_dir, "Output directory (default out/figures/<config name>)");
  figures->add_option("--strip", strip_file, "Strip PNG (default <out>/strip.png)");
  figures->add_option("--set", overrides, "Override a config value: key.path=value (YAML), repeatable");

  CLI::App* validate = cli.add_subcommand(
      "validate", "Check a scenario (and its robot and URDF) and run's options without running it; writes nothing.");
  add_run_options(validate);

  std::string& bench_what = c.bench_what;
  int& bench_steps = c.bench_steps;
  CLI::App* bench = cli.add_subcommand("bench", "Benchmarks; print a JSON object of figures.");
  bench->add_option("what", bench_what, "What to measure")->required()->check(CLI::IsMember({"physics", "mpc", "trot", "render"}));
  bench->add_option("--steps", bench_steps, "Timed physics steps per case")->check(CLI::Range(100, 10000000));

  // Command-line syntax is bad input too: exit 2 with one line (CLI11 has its own codes).
  try {
    cli.parse(argc, argv);
    // Checked here rather than by CLI11, which reports a missing argument before an unknown one.
    if (cli.get_subcommands().empty()) throw CLI::ParseError("expected a command: run, validate, render-figures or bench", 0);
    for (const CLI::App* sub : {run, validate, figures})
      if (*sub && config_file.empty()) throw CLI::ParseError(sub->get_name() + ": expected a config file (scenario YAML)", 0);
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

  try {
    if (*run || *validate) return run_command(c, static_cast<bool>(*validate));
    if (*figures) return render_figures_command(c);
    if (*bench) return bench_command(c);
  } catch (const InputError& e) {
    std::fprintf(stderr, "quadsim: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const app::OutputError& e) {
    std::fprintf(stderr, "quadsim: error: %s; the run stopped\n", e.what());
    return kExitOutputFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadsim: internal error: %s\n", e.what());
    return kExitInternal;
  }
  return kExitOk;
}
