// The single-leg figure's axes (app/scenarios/render_tools.h with_xz_axes_cm): ticks where
// the camera puts those coordinates, a frame of the stated margins, a refusal of
// a camera that does not look along +y; and leg_foot_path.png has them.
#include <catch2/catch.hpp>

#include <cmath>

#include "app/config/config_io.h"
#include "app/scenarios/render_tools.h"
#include "app/run/run.h"
#include "app/config/run_config.h"
#include "app/simulation/simulation_impl.h"
#include "test_paths.h"

using namespace quadsim;

namespace {

constexpr int kViewW_px = 640, kViewH_px = 480;
// with_xz_axes_cm's margins (app/simulation/render_figures.cc): left, right, top, bottom.
constexpr int kLeft_px = 74, kRight_px = 24, kTop_px = 40, kBottom_px = 58;
// A pixel of the tick ink (40, 44, 52) is darker than this in every channel; white and the grey view are lighter.
constexpr int kInkMax = 80;

bool ink(const render::Image& im, int x, int y) {
  const std::uint8_t* p = im.pixel(x, y);
  return p[0] < kInkMax && p[1] < kInkMax && p[2] < kInkMax;
}

render::Camera side_camera() {
  render::Camera c;
  c.target_W = Vec3(0.0, 0.0, -0.25);
  c.eye_W = Vec3(0.0, -1.1, -0.25);
  c.fov_deg = 35.0;
  return c;
}

}  // namespace

TEST_CASE("figure axes: ticks at the camera's projection of whole centimetres, in a frame of the stated margins",
          "[figures]") {
  render::Image view(kViewW_px, kViewH_px);
  for (std::size_t i = 0; i < view.rgba.size(); ++i) view.rgba[i] = i % 4 == 3 ? 255 : 160;
  const render::Camera cam = side_camera();
  const render::Image fig = app::with_xz_axes_cm(view, cam, 0.0, "title");
  CHECK(fig.width == kLeft_px + kViewW_px + kRight_px);
  CHECK(fig.height == kTop_px + kViewH_px + kBottom_px);
  const int y_below = kTop_px + kViewH_px + 2;  // inside the tick marks under the frame
  // x = 0 and 10 cm: major ticks where the camera projects them; halfway between two ticks: none.
  for (double x_m : {0.0, 0.1, -0.2}) {
    const int u = kLeft_px + static_cast<int>(std::lround(render::project(cam, kViewW_px, kViewH_px, Vec3(x_m, 0.0, -0.25))->x()));
    INFO("x = " << x_m << " m at column " << u);
    CHECK(ink(fig, u, y_below));
    CHECK_FALSE(ink(fig, u + 12, y_below));
  }
  // z = -40 cm: a tick left of the frame.
  const int v = kTop_px + static_cast<int>(std::lround(render::project(cam, kViewW_px, kViewH_px, Vec3(0.0, 0.0, -0.4))->y()));
  CHECK(ink(fig, kLeft_px - 3, v));
  CHECK_FALSE(ink(fig, kLeft_px - 3, v + 12));
  // Inside the frame the view shows through (grid lines aside).
  CHECK(fig.pixel(kLeft_px + 5, kTop_px + 5)[0] == 160);

  render::Camera oblique = cam;
  oblique.eye_W.x() += 0.25;
  CHECK_THROWS_AS(app::with_xz_axes_cm(view, oblique, 0.0, "title"), std::invalid_argument);
}

TEST_CASE("leg_foot_path.png of the single-leg run has the axes' frame", "[figures]") {
  app::RunOptions o;
  o.config_path = test::source_dir() / "configs/swing_leg.yaml";
  o.out_dir = test::scratch_dir("leg_figure_axes");
  o.progress = false;
  const app::RunResult r = app::run_scenario(app::load_run_config(o.config_path, {"duration_s=1"}), o);
  REQUIRE(r.summary["figure_error"] == "");
  const render::Image fig = render::read_png(o.out_dir / "leg_foot_path.png");
  CHECK(fig.width == kLeft_px + kViewW_px + kRight_px);
  CHECK(fig.height == kTop_px + kViewH_px + kBottom_px);
  // The frame's top edge is ink the whole width of the view.
  int framed = 0;
  for (int x = kLeft_px; x < kLeft_px + kViewW_px; ++x) framed += ink(fig, x, kTop_px - 1);
  CHECK(framed == kViewW_px);
}
