#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <cstdio>

#include "app/render/font.h"
#include "app/render/image.h"
#include "app/scenarios/render_tools.h"
#include "app/outputs/output_file.h"
#include "app/scenarios/scenario.h"
#include "app/simulation/simulation_impl.h"
#include "core/input_error.h"

#include <stdlib.h>

namespace quadsim::app {
namespace {

constexpr int kStripGap_px = 6;
constexpr std::uint8_t kStripBackground[4] = {255, 255, 255, 255};
// Physics steps run past the last time so that its snapshot falls inside the run.
constexpr double kTailSteps = 2.0;

// Figure axes (with_xz_axes_cm): margins around the view, tick lengths, text sizes.
constexpr int kAxisLeft_px = 74, kAxisRight_px = 24, kAxisTop_px = 40, kAxisBottom_px = 58;
constexpr int kMajorTick_px = 7, kMinorTick_px = 4;
constexpr int kTickFont_px = 13, kTitleFont_px = 15;
constexpr double kMinorTick_m = 0.05;  // a labelled tick every other one (10 cm)
constexpr double kGridAlpha = 0.25;
constexpr std::uint8_t kInk[4] = {40, 44, 52, 255};
constexpr std::uint8_t kWhite[4] = {255, 255, 255, 255};
// The camera looks along +y when its view direction is within this of it.
constexpr double kAxisAlignment = 1e-9;

void blend_pixel(render::Image& image, int x, int y, const std::uint8_t rgba[4], double alpha) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height) return;
  std::uint8_t* p = image.pixel(x, y);
  for (int c = 0; c < 3; ++c) p[c] = static_cast<std::uint8_t>(std::lround((1.0 - alpha) * p[c] + alpha * rgba[c]));
  p[3] = 255;
}

void fill_rect(render::Image& image, int x, int y, int w, int h, const std::uint8_t rgba[4], double alpha = 1.0) {
  for (int j = y; j < y + h; ++j)
    for (int i = x; i < x + w; ++i) blend_pixel(image, i, j, rgba, alpha);
}

std::string cm_label(double metres) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.0f", 100.0 * metres + 0.0);  // + 0.0: no "-0"
  return std::string(buf) == "-0" ? "0" : buf;
}

}  // namespace

render::Image with_xz_axes_cm(const render::Image& view, const render::Camera& camera, double y_plane_m,
                              const std::string& title) {
  const Vec3 forward = (camera.target_W - camera.eye_W).normalized();
  if ((forward - Vec3::UnitY()).norm() > kAxisAlignment)
    throw std::invalid_argument("with_xz_axes_cm: the camera must look along +y");
  const int w = view.width, h = view.height;
  // The view's pixels of points on the plane: linear in x and z there (the plane faces the camera).
  const Vec3 c(camera.target_W.x(), y_plane_m, camera.target_W.z());
  const auto px = [&](double x_m, double z_m) { return *render::project(camera, w, h, Vec3(x_m, y_plane_m, z_m)); };
  const Eigen::Vector2d o = px(c.x(), c.z());
  const double px_per_m = px(c.x() + 1.0, c.z()).x() - o.x();
  const double x_lo = c.x() - o.x() / px_per_m, x_hi = c.x() + (w - o.x()) / px_per_m;
  const double z_hi = c.z() + o.y() / px_per_m, z_lo = c.z() - (h - o.y()) / px_per_m;

  render::Image fig(kAxisLeft_px + w + kAxisRight_px, kAxisTop_px + h + kAxisBottom_px);
  fill_rect(fig, 0, 0, fig.width, fig.height, kWhite);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) std::copy_n(view.pixel(i, j), 4, fig.pixel(kAxisLeft_px + i, kAxisTop_px + j));

  const render::Font tick_font(render::find_font_file(), kTickFont_px);
  const render::Font title_font(render::find_font_file(), kTitleFont_px);
  const int x0 = kAxisLeft_px, y0 = kAxisTop_px, x1 = kAxisLeft_px + w, y1 = kAxisTop_px + h;
  // x ticks under the view, z ticks left of it; every other one labelled, with a grid line.
  for (long k = std::lround(std::ceil(x_lo / kMinorTick_m)); k * kMinorTick_m <= x_hi; ++k) {
    const int u = x0 + static_cast<int>(std::lround(px(k * kMinorTick_m, c.z()).x()));
    const bool major = k % 2 == 0;
    fill_rect(fig, u, y1, 1, major ? kMajorTick_px : kMinorTick_px, kInk);
    if (!major) continue;
    fill_rect(fig, u, y0, 1, h, kInk, kGridAlpha);
    const std::string label = cm_label(k * kMinorTick_m);
    tick_font.draw(fig, u - tick_font.width_px(label) / 2, y1 + kMajorTick_px + 2, label, kInk);
  }
  for (long k = std::lround(std::ceil(z_lo / kMinorTick_m)); k * kMinorTick_m <= z_hi; ++k) {
    const int v = y0 + static_cast<int>(std::lround(px(c.x(), k * kMinorTick_m).y()));
    const bool major = k % 2 == 0;
    const int len = major ? kMajorTick_px : kMinorTick_px;
    fill_rect(fig, x0 - len, v, len, 1, kInk);
    if (!major) continue;
    fill_rect(fig, x0, v, w, 1, kInk, kGridAlpha);
    const std::string label = cm_label(k * kMinorTick_m);
    tick_font.draw(fig, x0 - kMajorTick_px - 4 - tick_font.width_px(label), v - tick_font.line_height_px() / 2, label, kInk);
  }
  // The frame, then the axis titles and the title.
  fill_rect(fig, x0 - 1, y0 - 1, w + 2, 1, kInk);
  fill_rect(fig, x0 - 1, y1, w + 2, 1, kInk);
  fill_rect(fig, x0 - 1, y0 - 1, 1, h + 2, kInk);
  fill_rect(fig, x1, y0 - 1, 1, h + 2, kInk);
  const std::string x_title = "x, cm";
  tick_font.draw(fig, x0 + (w - tick_font.width_px(x_title)) / 2, y1 + kMajorTick_px + 4 + tick_font.line_height_px(), x_title, kInk);
  tick_font.draw(fig, 4, y0 - tick_font.line_height_px() - 2, "z, cm", kInk);
  title_font.draw(fig, x0 + (w - title_font.width_px(title)) / 2, 6, title, kInk);
  return fig;
}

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
