#include <algorithm>
#include <cstdio>

#include "app/render/image.h"
#include "app/render_tools.h"
#include "app/output_file.h"
#include "app/scenario.h"
#include "core/input_error.h"

#include <stdlib.h>

namespace quadsim::app {
namespace {

constexpr int kStripGap_px = 6;
constexpr std::uint8_t kStripBackground[4] = {255, 255, 255, 255};
// Physics steps run past the last time so that its snapshot falls inside the run.
constexpr double kTailSteps = 2.0;

}  // namespace

void render_strip(RunConfig config, const RunOptions& options, const std::vector<double>& times_s,
                  const std::filesystem::path& strip_file) {
  const std::string file = options.config_path.string();
  if (!records_video(config.scenario))
    throw input_error(file, "scenario", std::string(kScenarioNames(config.scenario)) + " records no video: no frames to draw");
  if (times_s.empty()) throw input_error(file, "--times", "empty; expected at least one time in seconds");
  for (double t : times_s)
    if (!(t >= 0.0 && t <= config.duration_s))
      throw input_error(file, "--times", "value " + std::to_string(t) + " is outside [0, duration_s = " +
                                             std::to_string(config.duration_s) + "] s");
  const double last = *std::max_element(times_s.begin(), times_s.end());
  config.duration_s = std::min(config.duration_s, last + kTailSteps * config.physics.dt_s);
  config.video.enabled = false;
  config.video.frames_dir.clear();
  config.video.snapshot_times_s = times_s;
  // The run goes into a temporary directory, removed afterwards: only the strip is asked for.
  char scratch_template[] = "/tmp/quadsim_strip.XXXXXX";
  if (::mkdtemp(scratch_template) == nullptr) throw OutputError("render-figures: cannot create a temporary directory");
  const std::filesystem::path scratch = scratch_template;
  struct Cleanup {
    std::filesystem::path dir;
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } cleanup{scratch};
  RunOptions run_options = options;
  run_options.out_dir = scratch / "run";
  config.locomotion.plots = false;
  config.swing_leg.plots = false;
  const RunResult result = run_scenario(config, run_options);
  std::vector<render::Image> panels;
  for (const auto& path : result.summary["video"]["snapshots"]) panels.push_back(render::read_png(path.get<std::string>()));
  if (panels.size() != times_s.size())
    throw std::runtime_error("render_strip: " + std::to_string(panels.size()) + " snapshots for " +
                             std::to_string(times_s.size()) + " times (did the run stop early?)");
  if (strip_file.has_parent_path()) std::filesystem::create_directories(strip_file.parent_path());
  render::write_png(strip_file, render::hstack(panels, kStripGap_px, kStripBackground));
}

}  // namespace quadsim::app
