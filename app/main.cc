// quadsim: the command line.
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>

#include "app/bench.h"
#include "app/render_tools.h"
#include "app/run.h"
#include "app/run_config.h"
#include "app/scenario.h"
#include "core/input_error.h"

namespace {

// Exit codes, also listed in --help.
constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitDiverged = 3;
constexpr int kExitFell = 4;
constexpr int kExitVideoFailed = 5;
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

Exit codes: 0 ok, 2 bad input (message names file, key, value, expectation),
            3 simulation diverged (summary says when and where), 4 robot fell,
            5 the video failed (ffmpeg missing or failing; the other outputs are written).
)";

std::filesystem::path default_out_dir(const std::filesystem::path& config) {
  return std::filesystem::path("out") / config.stem();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace quadsim;
  CLI::App cli{"quadsim: model-based quadruped locomotion in a headless Bullet world (1 kHz).\n"
               "Reproduces \"Control of a quadruped leg using an analytical approach\" (2021).",
               "quadsim"};
  cli.footer(kFooter);
  cli.require_subcommand(1);

  std::string config_file;
  std::string out_dir;
  double duration_s = 0.0;
  std::vector<std::string> overrides;
  bool quiet = false;
  CLI::App* run = cli.add_subcommand("run", "Run a scenario and write its log, plots and summary.");
  run->add_option("config", config_file, "Scenario YAML (e.g. configs/stand.yaml)")->required();
  run->add_option("--out", out_dir, "Output directory (default out/<config name>)");
  run->add_option("--duration", duration_s, "Simulated seconds; overrides duration_s")->check(CLI::PositiveNumber);
  run->add_option("--set", overrides, "Override a config value: key.path=value (YAML), repeatable");
  run->add_flag("--quiet", quiet, "No progress on stderr");
  std::string video_file;
  std::string frames_dir;
  run->add_option("--video", video_file, "Write an MP4 (H.264) of the run to this file; sets video.enabled");
  run->add_option("--frames", frames_dir, "Write every video frame as PNG into this directory (video.frames_dir)");

  std::vector<double> figure_times;
  std::string strip_file;
  CLI::App* figures = cli.add_subcommand("render-figures", "Render a strip of frames of a scenario at given times (PNG).");
  figures->add_option("config", config_file, "Scenario YAML")->required();
  figures->add_option("--times", figure_times, "Simulated times of the frames, s")->required()->expected(1, -1);
  figures->add_option("--out", out_dir, "Output directory (default out/figures/<config name>)");
  figures->add_option("--strip", strip_file, "Strip PNG (default <out>/strip.png)");
  figures->add_option("--set", overrides, "Override a config value: key.path=value (YAML), repeatable");

  CLI::App* validate = cli.add_subcommand("validate", "Check a scenario (and its robot and URDF) without running it.");
  validate->add_option("config", config_file, "Scenario YAML")->required();
  validate->add_option("--set", overrides, "Override a config value: key.path=value (YAML), repeatable");

  std::string bench_what;
  int bench_steps = 5000;
  CLI::App* bench = cli.add_subcommand("bench", "Benchmarks; print a JSON object of figures.");
  bench->add_option("what", bench_what, "What to measure")->required()->check(CLI::IsMember({"physics", "mpc", "trot", "render"}));
  bench->add_option("--steps", bench_steps, "Timed physics steps per case")->check(CLI::Range(100, 10000000));

  CLI11_PARSE(cli, argc, argv);

  try {
    if (*run || *validate) {
      if (*run && duration_s > 0.0) overrides.push_back("duration_s=" + std::to_string(duration_s));
      app::RunConfig config = app::load_run_config(config_file, overrides);
      // Paths from the command line are the user's, relative to the working directory.
      if (!video_file.empty()) {
        config.video.enabled = true;
        config.video.file = std::filesystem::absolute(video_file).string();
      }
      if (!frames_dir.empty()) config.video.frames_dir = std::filesystem::absolute(frames_dir).string();
      // validate is the run's setup without the loop: the same checks, nothing written.
      const std::unique_ptr<app::Scenario> scenario = app::prepare(config, config_file);
      if (*validate) {
        std::printf("%s: ok (%s)\n", config_file.c_str(), scenario->describe().c_str());
        return kExitOk;
      }
      app::RunOptions options;
      options.config_path = config_file;
      options.out_dir = out_dir.empty() ? default_out_dir(config_file) : std::filesystem::path(out_dir);
      options.progress = !quiet;
      const app::RunResult result = scenario->run(options);
      std::printf("%s\n", result.summary.dump(2).c_str());
      if (result.diverged) {
        std::fprintf(stderr, "quadsim: simulation diverged at t = %.4f s: %s\n",
                     result.summary["diverged_at_s"].get<double>(), result.summary["diverged_where"].get<std::string>().c_str());
        return kExitDiverged;
      }
      if (result.fell) return kExitFell;
      return result.video_failed ? kExitVideoFailed : kExitOk;
    }
    if (*figures) {
      const app::RunConfig config = app::load_run_config(config_file, overrides);
      app::RunOptions options;
      options.config_path = config_file;
      options.out_dir = out_dir.empty() ? std::filesystem::path("out/figures") / std::filesystem::path(config_file).stem()
                                        : std::filesystem::path(out_dir);
      options.progress = false;
      const std::filesystem::path strip = strip_file.empty() ? options.out_dir / "strip.png" : std::filesystem::path(strip_file);
      app::render_strip(config, options, figure_times, strip);
      std::printf("%s\n", strip.string().c_str());
      return kExitOk;
    }
    if (*bench) {
      constexpr int kMpcProblems = 300;      // issue 5: at least 300 trot problems
      constexpr double kTrotDuration_s = 20.0;  // issue 6: a 20 s trot
      const nlohmann::json figures_json = bench_what == "render" ? app::bench_render()
                                          : bench_what == "mpc"  ? app::bench_mpc(kMpcProblems)
                                          : bench_what == "trot" ? app::bench_trot(kTrotDuration_s)
                                                                 : app::bench_physics(bench_steps);
      std::printf("%s\n", figures_json.dump(2).c_str());
      return kExitOk;
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "quadsim: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadsim: internal error: %s\n", e.what());
    return kExitInternal;
  }
  return kExitOk;
}
