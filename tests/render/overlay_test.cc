// The overlays of a real run: a push is drawn as an arrow into the base while
// it acts and not before; the text shows the measured velocity beside the command.
#include <catch2/catch.hpp>

#include <cstdlib>

#include "app/render/image.h"
#include "app/render/renderer.h"
#include "app/run/run.h"
#include "app/config/run_config.h"
#include "app/simulation/simulation_impl.h"
#include "test_paths.h"

using namespace quadsim;

namespace {

constexpr double kRunDuration_s = 0.4;
constexpr double kPushStart_s = 0.25;   // standing still until then (the trot starts at 1 s)
constexpr double kBefore_s = 0.2;       // snapshot times
constexpr double kDuring_s = 0.3;
constexpr int kWidth = 320;
constexpr int kHeight = 240;
// Around the projected middle of the arrow's shaft: the arrow is 0.3 m long (100 N at 0.003 m/N),
// the base moves millimetres while standing, so the shaft crosses this box.
constexpr int kRegionHalf_px = 12;
// The shaft (8 mm radius) at 1.8 m covers a few hundred pixels of the box; well over this.
constexpr long kMinArrowPixels = 40;

// The push's magenta (0.85, 0.1, 0.85) lit or in shade; nothing else in the scene is red and blue without green.
bool magenta(const std::uint8_t* p) { return p[0] > 110 && p[2] > 110 && p[1] + 60 < p[0] && p[1] + 60 < p[2]; }

long magenta_pixels(const render::Image& image, const Eigen::Vector2d& centre_px) {
  long n = 0;
  for (int y = int(centre_px.y()) - kRegionHalf_px; y <= int(centre_px.y()) + kRegionHalf_px; ++y)
    for (int x = int(centre_px.x()) - kRegionHalf_px; x <= int(centre_px.x()) + kRegionHalf_px; ++x)
      if (x >= 0 && y >= 0 && x < image.width && y < image.height) n += magenta(image.pixel(x, y));
  return n;
}

}  // namespace

TEST_CASE("a push is drawn as an arrow into the base while it acts, not before", "[render][overlay][push]") {
  setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
  const auto dir = test::scratch_dir("render_push");
  app::RunOptions o;
  o.config_path = test::source_dir() / "configs/push.yaml";
  o.out_dir = dir;
  o.progress = false;
  const std::vector<std::string> overrides = {
      "duration_s=" + std::to_string(kRunDuration_s), "locomotion.pushes[0].t_s=" + std::to_string(kPushStart_s),
      "locomotion.pushes[0].duration_s=0.3", "video.width=" + std::to_string(kWidth),
      "video.height=" + std::to_string(kHeight), "video.snapshot_times_s=[0.2, 0.3]"};
  const app::RunConfig config = app::load_run_config(o.config_path, overrides);
  const app::RunResult r = app::run_scenario(config, o);
  const auto& pos = r.summary["final_position_m"];
  const Vec3 p_base_W(pos[0].get<double>(), pos[1].get<double>(), pos[2].get<double>());
  const Vec3 force_N = config.locomotion.pushes.at(0).force_N;
  // The arrow ends at the base; its shaft's middle is half its length back along the force.
  const Vec3 p_mid_W = p_base_W - 0.5 * config.video.overlay.push_scale_m_per_N * force_N;
  for (const auto& [t, pushing] : {std::pair{kBefore_s, false}, std::pair{kDuring_s, true}}) {
    char name[48];
    std::snprintf(name, sizeof name, "snapshot_%.3fs.png", t);
    const render::Image image = render::read_png(dir / name);
    const render::Camera camera = render::resolve_camera(config.video.camera, t, p_base_W);
    const auto px = render::project(camera, kWidth, kHeight, p_mid_W);
    REQUIRE(px);
    const long n = magenta_pixels(image, *px);
    INFO("t " << t << " s: " << n << " magenta pixels around " << px->transpose() << " (" << name << ")");
    if (pushing)
      CHECK(n >= kMinArrowPixels);
    else
      CHECK(n == 0);
  }
}
