// quadsim: the command line.
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>

#include "app/bench.h"
#include "app/run.h"
#include "app/run_config.h"
#include "app/scenarios.h"
#include "sim/input_error.h"

namespace {

// Exit codes, also listed in --help.
constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitDiverged = 3;
constexpr int kExitFell = 4;
constexpr int kExitInternal = 70;

constexpr const char* kFooter = R"(
Examples:
  quadsim run configs/stand.yaml                 stand for 10 s, outputs in out/stand/
  quadsim run configs/stand.yaml --out /tmp/s --duration 3 --set stand.kp_Nm_per_rad=[200,200,200]
  quadsim validate configs/stand.yaml            check a config without running it
  quadsim run configs/swing_leg.yaml             thesis Sect. 3.2: one leg's foot on a 2.5 cm circle
                                                 (Bullet plant; _analytic, _jt, _fast, _faster, _large vary it);
                                                 log, summary with foot_error_max_m, PNG plots in out/swing_leg/
  quadsim bench physics                          physics speed, as JSON

Outputs of a run (in --out, default out/<config name>/):
  config.resolved.yaml  every value used, defaults included (a valid config itself)
  log.csv               time series; the header names each channel with its unit suffix
  summary.json          written last: sim/wall time, real-time factor, fell, diverged,
                        base height statistics, tilt, git revision and config path

Exit codes: 0 ok, 2 bad input (message names file, key, value, expectation),
            3 simulation diverged (summary says when and where), 4 robot fell.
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

  CLI::App* validate = cli.add_subcommand("validate", "Check a scenario (and its robot and URDF) without running it.");
  validate->add_option("config", config_file, "Scenario YAML")->required();
  validate->add_option("--set", overrides, "Override a config value: key.path=value (YAML), repeatable");

  std::string bench_what;
  int bench_steps = 5000;
  CLI::App* bench = cli.add_subcommand("bench", "Benchmarks; print a JSON object of figures.");
  bench->add_option("what", bench_what, "What to measure")->required()->check(CLI::IsMember({"physics"}));
  bench->add_option("--steps", bench_steps, "Timed physics steps per case")->check(CLI::Range(100, 10000000));

  CLI11_PARSE(cli, argc, argv);

  try {
    if (*run || *validate) {
      if (*run && duration_s > 0.0) overrides.push_back("duration_s=" + std::to_string(duration_s));
      const app::RunConfig config = app::load_run_config(config_file, overrides);
      if (*validate && config.scenario == "swing_leg") {
        std::printf("%s: ok (%s)\n", config_file.c_str(), app::validate_swing_leg(config, config_file).c_str());
        return kExitOk;
      }
      if (*validate) {
        const sim::RobotConfig robot = app::load_robot(config.robot.path);
        const sim::RobotDescription description = sim::load_urdf(robot.urdf);
        sim::Quadruped check(description, robot, sim::PhysicsOptions{});
        std::printf("%s: ok (robot %s, %zu links, %d movable joints, %.3f kg)\n", config_file.c_str(),
                    robot.source.string().c_str(), description.links.size(), description.num_movable_joints(),
                    description.total_mass_kg());
        return kExitOk;
      }
      app::RunOptions options;
      options.config_path = config_file;
      options.out_dir = out_dir.empty() ? default_out_dir(config_file) : std::filesystem::path(out_dir);
      options.progress = !quiet;
      const app::RunResult result = app::run_scenario(config, options);
      std::printf("%s\n", result.summary.dump(2).c_str());
      if (result.diverged) {
        std::fprintf(stderr, "quadsim: simulation diverged at t = %.4f s: %s\n",
                     result.summary["diverged_at_s"].get<double>(), result.summary["diverged_where"].get<std::string>().c_str());
        return kExitDiverged;
      }
      return result.fell ? kExitFell : kExitOk;
    }
    if (*bench) {
      std::printf("%s\n", app::bench_physics(bench_steps).dump(2).c_str());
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
