// The renderer: frames of a fixed scene are not empty, are reproducible, need
// no display; the overlay font; terrain relief; the single-leg figure.
#include <catch2/catch.hpp>

#include <array>
#include <cstdlib>
#include <set>

#include "app/render/font.h"
#include "app/render/image.h"
#include "app/render/renderer.h"
#include "app/config/run_config.h"
#include "core/input_error.h"
#include "sim/quadruped.h"
#include "test_paths.h"

using namespace quadsim;

namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 240;
constexpr double kStandHeight_m = 0.45;
// A channel differing by more than this is a different colour, not rounding.
constexpr int kPixelTolerance = 8;
// A shadowed pixel is this much darker (of 255; the shadow's alpha is 0.45),
constexpr int kShadowDarkening = 40;
// and the standing robot's shadow covers at least this many pixels of a 640x480 frame.
constexpr long kMinShadowPixels = 3000;
// Supersampling changes edge pixels only (measured 9.6 % of a frame full of checker edges),
constexpr double kMaxChangedFraction = 0.15;
// keeps the mean colour (measured 0.02 levels of 255),
constexpr double kMeanColourTol = 3.0;
// and adds the in-between shades of the edges (measured 502 -> 889 distinct colours).
constexpr double kMinColourGain = 1.3;
// A step's face has red 22 % over blue (measured 13 % and 24 % lit); tiles at most 3 %, the sky less than none.
constexpr double kMinFaceRedOverBlue = 1.08;

// The project Laikago, standing pose, base at kStandHeight_m, and a camera from its front right.
struct Scene {
  RobotDescription description;
  std::vector<Eigen::Isometry3d> poses;
  render::Camera camera;
  Scene() {
    setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
    const sim::RobotConfig robot = app::load_robot(test::source_dir() / "robots/laikago/laikago.yaml");
    description = sim::load_urdf(robot.urdf.path);
    sim::Quadruped q(description, robot, sim::PhysicsOptions{});
    q.reset(Vec3(0.0, 0.0, kStandHeight_m), robot.standing_pose_rad);
    poses = render::link_poses(q.physics());
    camera.eye_W = Vec3(1.2, -1.4, 0.8);
    camera.target_W = Vec3(0.0, 0.0, 0.3);
  }
};

bool differs(const std::uint8_t* a, const std::uint8_t* b) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(int(a[k]) - int(b[k])) > kPixelTolerance) return true;
  return false;
}

}  // namespace

TEST_CASE("a frame of a fixed scene shows the robot where it projects", "[render]") {
  Scene scene;
  render::SceneRenderer renderer(scene.description, render::SceneOptions{}, kWidth, kHeight);
  const render::Image robot = renderer.render(scene.poses, scene.camera);
  // The same scene without the robot: the background alone.
  RobotDescription empty = scene.description;
  for (auto& link : empty.links) link.visuals.clear();
  render::SceneRenderer background_renderer(empty, render::SceneOptions{}, kWidth, kHeight);
  const render::Image background = background_renderer.render(scene.poses, scene.camera);
  render::write_png(test::scratch_dir("render_frame") / "robot.png", robot);

  long changed = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) changed += differs(robot.pixel(x, y), background.pixel(x, y));
  INFO("pixels that differ: " << changed);
  CHECK(changed > kWidth * kHeight / 50);   // the robot covers a good part of the frame
  CHECK(changed < kWidth * kHeight / 2);    // but not all of it
  // The chassis centre and each foot are robot pixels.
  std::vector<Vec3> points = {scene.poses[0].translation()};
  for (const char* foot : {"FR_toe", "FL_toe", "RR_toe", "RL_toe"})
    points.push_back(scene.poses[scene.description.find_link(foot)].translation());
  for (const Vec3& p_W : points) {
    const auto px = render::project(scene.camera, kWidth, kHeight, p_W);
    REQUIRE(px);
    const int x = static_cast<int>(px->x()), y = static_cast<int>(px->y());
    INFO("point " << p_W.transpose() << " at pixel " << x << ", " << y);
    REQUIRE((x >= 0 && x < kWidth && y >= 0 && y < kHeight));
    CHECK(differs(robot.pixel(x, y), background.pixel(x, y)));
  }
  // Opaque everywhere, so PNGs and video frames look the same.
  for (std::size_t i = 3; i < robot.rgba.size(); i += 4) REQUIRE(robot.rgba[i] == 255);
}

TEST_CASE("the same scene renders to the same image hash", "[render][determinism]") {
  Scene scene;
  render::Overlay overlay;
  overlay.arrows.push_back({scene.poses[0].translation(), scene.poses[0].translation() + Vec3(0, 0, 0.2)});
  overlay.markers.push_back({render::Marker::Kind::kRing, Vec3(0.2, 0.1, 0.0)});
  overlay.text = {"t 1.00 s", "gait trot"};
  render::SceneRenderer a(scene.description, render::SceneOptions{}, kWidth, kHeight);
  render::SceneRenderer b(scene.description, render::SceneOptions{}, kWidth, kHeight);
  const std::uint64_t first = render::image_hash(a.render(scene.poses, scene.camera, overlay));
  CHECK(render::image_hash(a.render(scene.poses, scene.camera, overlay)) == first);
  CHECK(render::image_hash(b.render(scene.poses, scene.camera, overlay)) == first);
}

TEST_CASE("supersampling smooths the edges of the same picture", "[render][antialiasing]") {
  Scene scene;
  render::SceneOptions smooth;
  smooth.supersample = 2;
  render::SceneRenderer plain_renderer(scene.description, render::SceneOptions{}, kWidth, kHeight);
  render::SceneRenderer smooth_renderer(scene.description, smooth, kWidth, kHeight);
  const render::Image plain = plain_renderer.render(scene.poses, scene.camera);
  const render::Image aa = smooth_renderer.render(scene.poses, scene.camera);
  REQUIRE(aa.width == kWidth);
  REQUIRE(aa.height == kHeight);
  const std::filesystem::path out = test::scratch_dir("render_aa");
  render::write_png(out / "supersample_1.png", plain);
  render::write_png(out / "supersample_2.png", aa);
  // The same picture: the mean colour stays, and only edge pixels (the
  // robot's outline, the many checker edges) change.
  long changed = 0;
  Eigen::Vector3d mean_plain = Eigen::Vector3d::Zero(), mean_aa = Eigen::Vector3d::Zero();
  std::set<std::uint32_t> colours_plain, colours_aa;
  const auto key = [](const std::uint8_t* p) { return std::uint32_t(p[0]) << 16 | std::uint32_t(p[1]) << 8 | p[2]; };
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      changed += differs(plain.pixel(x, y), aa.pixel(x, y));
      for (int c = 0; c < 3; ++c) {
        mean_plain[c] += plain.pixel(x, y)[c];
        mean_aa[c] += aa.pixel(x, y)[c];
      }
      colours_plain.insert(key(plain.pixel(x, y)));
      colours_aa.insert(key(aa.pixel(x, y)));
    }
  }
  mean_plain /= kWidth * kHeight;
  mean_aa /= kWidth * kHeight;
  INFO("pixels that differ from the aliased frame: " << changed << "; mean colour " << mean_plain.transpose()
                                                     << " vs " << mean_aa.transpose() << "; distinct colours "
                                                     << colours_plain.size() << " vs " << colours_aa.size());
  CHECK(changed < kMaxChangedFraction * kWidth * kHeight);
  CHECK((mean_aa - mean_plain).cwiseAbs().maxCoeff() < kMeanColourTol);
  // Edges now take the shades between their two sides.
  CHECK(static_cast<double>(colours_aa.size()) > kMinColourGain * static_cast<double>(colours_plain.size()));
  for (std::size_t i = 3; i < aa.rgba.size(); i += 4) REQUIRE(aa.rgba[i] == 255);
  render::SceneOptions bad;
  bad.supersample = 5;
  CHECK_THROWS_AS(render::SceneRenderer(scene.description, bad, kWidth, kHeight), std::invalid_argument);
}

TEST_CASE("rendering needs no display", "[render]") {
  unsetenv("DISPLAY");
  unsetenv("WAYLAND_DISPLAY");
  Scene scene;
  render::SceneRenderer renderer(scene.description, render::SceneOptions{}, kWidth, kHeight);
  const render::Image image = renderer.render(scene.poses, scene.camera);
  const auto px = render::project(scene.camera, kWidth, kHeight, scene.poses[0].translation());
  REQUIRE(px);
  const std::uint8_t* chassis = image.pixel(static_cast<int>(px->x()), static_cast<int>(px->y()));
  const std::uint8_t* corner = image.pixel(0, 0);  // sky
  CHECK(differs(chassis, corner));
}

TEST_CASE("ground, step and height field render, with overlays", "[render]") {
  Scene scene;
  const auto dir = test::scratch_dir("render_terrain");
  sim::Terrain step;
  step.type = sim::Terrain::Type::kStep;
  step.step_x_m = 0.5;
  step.step_height_m = 0.1;
  sim::Terrain field;
  field.type = sim::Terrain::Type::kHeightField;
  field.size_m = 4.0;  // 41 grid points a side
  field.spacing_m = 0.1;
  for (int r = 0; r < field.grid_points(); ++r)
    for (int c = 0; c < field.grid_points(); ++c) field.heights_m.push_back(0.04 * std::sin(0.5 * r) * std::cos(0.4 * c));
  render::Overlay overlay;
  overlay.text = {"overlay: forces, contacts, footholds"};
  for (const char* foot : {"FR_toe", "FL_toe", "RR_toe", "RL_toe"}) {
    const Vec3 p = scene.poses[scene.description.find_link(foot)].translation() - Vec3(0, 0, 0.03);
    overlay.arrows.push_back({p, p + Vec3(5, 0, 62) * 0.0015});
    overlay.markers.push_back({render::Marker::Kind::kRing, p, 0.045});
    overlay.markers.push_back({render::Marker::Kind::kDisc, p + Vec3(0.15, 0, 0), 0.035, render::Rgba(0.98, 0.8, 0.1, 1)});
  }
  for (const auto& [name, terrain] : {std::pair{"flat", sim::Terrain{}}, std::pair{"step", step}, std::pair{"field", field}}) {
    render::SceneOptions options;
    options.terrain = terrain;
    render::SceneRenderer renderer(scene.description, options, 640, 480);
    const render::Image image = renderer.render(scene.poses, scene.camera, overlay);
    render::write_png(dir / (std::string(name) + ".png"), image);
    CHECK(render::image_hash(image) != 0);
    // Every terrain takes the robot's shadow: pixels clearly darker than
    // without shadows, a good patch of them (measured on the field: see INFO).
    options.shadows = false;
    render::SceneRenderer unshadowed(scene.description, options, 640, 480);
    const render::Image bare = unshadowed.render(scene.poses, scene.camera, overlay);
    long darker = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x)
        darker += int(image.pixel(x, y)[1]) + kShadowDarkening < int(bare.pixel(x, y)[1]);
    INFO(name << ": " << darker << " shadowed pixels");
    CHECK(darker > kMinShadowPixels);
  }
}

TEST_CASE("a step's vertical face is drawn, up or down, from terrain_height alone", "[render][terrain]") {
  Scene scene;
  // Eye level halfway up the face, 2 m from it, the robot (at the origin) out of view.
  constexpr double kStepX_m = 1.0;
  constexpr double kStepHeight_m = 0.2;
  for (const double sign : {1.0, -1.0}) {
    sim::Terrain step;
    step.type = sim::Terrain::Type::kStep;
    step.step_x_m = kStepX_m;
    step.step_height_m = sign * kStepHeight_m;
    // From the lower side: x < step_x for a step up, x > step_x for a step down.
    const double eye_x_m = kStepX_m - sign * 2.0;
    const double eye_z_m = (sign > 0 ? 0.0 : -kStepHeight_m) + kStepHeight_m / 2.0;
    render::Camera camera;
    camera.eye_W = Vec3(eye_x_m, 3.0, eye_z_m);
    camera.target_W = Vec3(kStepX_m, 3.0, eye_z_m);
    render::SceneOptions options;
    options.terrain = step;
    render::SceneRenderer renderer(scene.description, options, kWidth, kHeight);
    const render::Image image = renderer.render(scene.poses, camera);
    options.terrain = sim::Terrain{};
    render::SceneRenderer flat(scene.description, options, kWidth, kHeight);
    const render::Image horizon = flat.render(scene.poses, camera);
    // The centre pixel: the face's brown where flat ground shows the sky (without
    // the face: the underside of the upper level's grey tiles).
    const std::uint8_t* face = image.pixel(kWidth / 2, kHeight / 2);
    const std::uint8_t* sky = horizon.pixel(kWidth / 2, kHeight / 2);
    INFO("step " << step.step_height_m << " m: face rgb " << int(face[0]) << " " << int(face[1]) << " " << int(face[2])
                 << ", sky rgb " << int(sky[0]) << " " << int(sky[1]) << " " << int(sky[2]));
    CHECK(face[0] > kMinFaceRedOverBlue * face[2]);
    CHECK(differs(face, sky));
  }
}

namespace {

// The ground alone (no robot, no shadows) from above at 40 deg, as colours in the lower half of the frame.
std::set<std::uint32_t> ground_colours(const Scene& scene, const sim::Terrain& terrain, const std::filesystem::path& png) {
  RobotDescription empty = scene.description;
  for (auto& link : empty.links) link.visuals.clear();
  render::SceneOptions options;
  options.terrain = terrain;
  options.shadows = false;
  render::SceneRenderer renderer(empty, options, kWidth, kHeight);
  render::Camera camera;
  camera.eye_W = Vec3(-1.5, -1.5, 1.8);
  camera.target_W = Vec3(0.3, 0.3, 0.0);
  const render::Image image = renderer.render(scene.poses, camera);
  render::write_png(png, image);
  std::set<std::uint32_t> colours;
  for (int y = kHeight / 2; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      colours.insert(std::uint32_t(p[0]) << 16 | std::uint32_t(p[1]) << 8 | p[2]);
    }
  return colours;
}

sim::Terrain bumpy_field(double amplitude_m) {
  sim::Terrain field;
  field.type = sim::Terrain::Type::kHeightField;
  field.size_m = 6.0;  // 61 grid points a side
  field.spacing_m = 0.1;
  for (int r = 0; r < field.grid_points(); ++r)
    for (int c = 0; c < field.grid_points(); ++c) field.heights_m.push_back(amplitude_m * std::sin(0.5 * r) * std::cos(0.4 * c));
  return field;
}

// Bumps of +-4 cm: the terrain tests' field, a typical rough-terrain amplitude.
constexpr double kBumpAmplitude_m = 0.04;
// The field's ground takes at least this many distinct colours: measured 6431 with the relief
// tint, 349 with the lighting alone (flat ground: 2), so this fails without the tint.
constexpr std::size_t kMinReliefColours = 1500;

}  // namespace

TEST_CASE("terrain relief shows as more shades on a height field than on flat ground", "[render][terrain]") {
  Scene scene;
  const auto dir = test::scratch_dir("render_relief");
  const auto flat = ground_colours(scene, sim::Terrain{}, dir / "flat.png");
  const auto field = ground_colours(scene, bumpy_field(kBumpAmplitude_m), dir / "field.png");
  INFO("distinct ground colours: flat " << flat.size() << ", height field " << field.size());
  CHECK(field.size() > flat.size());
  CHECK(field.size() >= kMinReliefColours);
}

TEST_CASE("level ground above or below zero is tinted apart from ground at zero", "[render][terrain]") {
  // Equal normals light a raised plateau exactly as the ground at z = 0: only the relief tint tells them apart.
  Scene scene;
  const auto dir = test::scratch_dir("render_relief_level");
  RobotDescription empty = scene.description;
  for (auto& link : empty.links) link.visuals.clear();
  render::Camera camera;
  camera.eye_W = Vec3(0.0, -0.01, 3.0);  // straight down (a hair off the view-up axis)
  camera.target_W = Vec3(0.25, 0.25, 0.0);
  auto centre = [&](double level_m, const char* name) {
    sim::Terrain terrain;
    if (level_m != 0.0) {
      terrain.type = sim::Terrain::Type::kHeightField;
      terrain.size_m = 20.0;  // 201 grid points a side
      terrain.spacing_m = 0.1;
      terrain.heights_m.assign(static_cast<std::size_t>(terrain.grid_points()) * terrain.grid_points(), level_m);
    }
    render::SceneOptions options;
    options.terrain = terrain;
    options.shadows = false;
    render::SceneRenderer renderer(empty, options, kWidth, kHeight);
    const render::Image image = renderer.render(scene.poses, camera);
    render::write_png(dir / (std::string(name) + ".png"), image);
    const std::uint8_t* p = image.pixel(kWidth / 2, kHeight / 2);
    return std::array<std::uint8_t, 3>{p[0], p[1], p[2]};
  };
  const auto zero = centre(0.0, "level_0cm");
  const auto high = centre(0.06, "level_+6cm");
  const auto low = centre(-0.06, "level_-6cm");
  INFO("centre rgb: z 0 " << int(zero[0]) << " " << int(zero[1]) << " " << int(zero[2]) << "; +6 cm " << int(high[0])
                          << " " << int(high[1]) << " " << int(high[2]) << "; -6 cm " << int(low[0]) << " "
                          << int(low[1]) << " " << int(low[2]));
  CHECK(differs(high.data(), zero.data()));
  CHECK(differs(low.data(), zero.data()));
  CHECK(int(high[0]) > int(high[2]));  // warm above
  CHECK(int(low[2]) > int(low[0]));    // cool below
}

namespace {

// Em size of the font tests: 20 px gives DejaVu Sans Mono a 4-5 px descender.
constexpr int kFontTestSize_px = 20;
// 'g', 'j', 'p', 'q', 'y' have at least this many ink rows below the baseline (measured 4 at 20 px)...
constexpr int kMinDescender_px = 3;
// ...and 'a', 'c', 'e', 'n', 'o', 'x' at most this many: the overshoot of round letters (measured 0).
constexpr int kMaxBaselineOvershoot_px = 1;
constexpr int kInkLevel = 64;  // a pixel of 255 with more than a quarter coverage is ink

// Rows with ink below the baseline (the first row under the pen position is
// baseline_row) in a black image; -baseline_row - 1 when there is no ink at all.
int rows_below_baseline(const render::Image& image, int baseline_row) {
  for (int y = image.height - 1; y >= 0; --y)
    for (int x = 0; x < image.width; ++x)
      if (image.pixel(x, y)[0] > kInkLevel) return y - baseline_row + 1;
  return -baseline_row - 1;
}

long ink_pixels(const render::Image& image) {
  long n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) n += image.pixel(x, y)[0] > kInkLevel;
  return n;
}

}  // namespace

TEST_CASE("the overlay font has descenders below the baseline", "[render][font]") {
  const render::Font font(render::find_font_file(), kFontTestSize_px);
  const std::uint8_t white[4] = {255, 255, 255, 255};
  const int baseline = font.ascent_px();  // text drawn at y = 0
  auto below = [&](char c) {
    render::Image image(2 * kFontTestSize_px, font.line_height_px());
    font.draw(image, 0, 0, std::string(1, c), white);
    return rows_below_baseline(image, baseline);
  };
  for (const char c : std::string("gjpqy")) {
    INFO("'" << c << "': " << below(c) << " ink rows below the baseline");
    CHECK(below(c) >= kMinDescender_px);
  }
  for (const char c : std::string("acenox")) {
    INFO("'" << c << "': " << below(c) << " ink rows below the baseline");
    CHECK(below(c) >= 0);  // ink above the baseline at all
    CHECK(below(c) <= kMaxBaselineOvershoot_px);
  }
  CHECK(font.descent_px() >= kMinDescender_px);
}

TEST_CASE("the overlay font draws every printable character, the same each time", "[render][font][determinism]") {
  const render::Font font(render::find_font_file(), kFontTestSize_px);
  const std::uint8_t white[4] = {255, 255, 255, 255};
  for (char c = '!'; c <= '~'; ++c) {
    render::Image image(2 * kFontTestSize_px, font.line_height_px());
    font.draw(image, 0, 0, std::string(1, c), white);
    INFO("'" << c << "'");
    CHECK(ink_pixels(image) > 0);
  }
  // Mono: every character advances the same, so columns of numbers line up.
  CHECK(font.width_px("vx +0.50") == font.width_px("vy -1.25"));
  std::string all;
  for (char c = ' '; c <= '~'; ++c) all += c;
  auto sheet = [&](const render::Font& f) {
    render::Image image(f.width_px(all.substr(0, 48)) + 8, 2 * f.line_height_px() + 8);
    for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;  // opaque black, for the PNG
    f.draw(image, 4, 4, all.substr(0, 48), white);
    f.draw(image, 4, 4 + f.line_height_px(), all.substr(48) + " °", white);
    return image;
  };
  const render::Image first = sheet(font);
  render::write_png(test::scratch_dir("render_font") / "font.png", first);
  // The same pixels from the same font object (its glyph cache warm) and from a fresh one.
  CHECK(render::image_hash(sheet(font)) == render::image_hash(first));
  const render::Font again(render::find_font_file(), kFontTestSize_px);
  CHECK(render::image_hash(sheet(again)) == render::image_hash(first));
  // A missing font file is an input error naming it.
  setenv("QUADSIM_FONT", "/nonexistent/font.ttf", 1);
  CHECK_THROWS_WITH(render::find_font_file(), Catch::Contains("/nonexistent/font.ttf"));
  unsetenv("QUADSIM_FONT");
  CHECK_THROWS_AS(render::Font(test::source_dir() / "CMakeLists.txt", kFontTestSize_px), InputError);
}

TEST_CASE("the single leg and its foot path render (Figs. 3.15, 3.27)", "[render][leg]") {
  setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
  const RobotDescription leg = sim::load_urdf(test::source_dir() / "robots/thesis_leg/thesis_leg_rod.urdf");
  sim::PhysicsOptions options;
  options.fixed_base = true;
  options.ground = false;
  sim::PhysicsWorld world(leg, options);
  Eigen::VectorXd q(world.num_joints());
  q << 0.1, 0.6, -1.1;
  Eigen::Isometry3d T_WB = Eigen::Isometry3d::Identity();
  T_WB.translation() = Vec3(0, 0, 0.5);
  world.reset(T_WB, q);
  std::vector<Vec3> path;
  const Vec3 foot = world.link_pose(leg.find_link("foot")).translation();
  for (int i = 0; i <= 64; ++i) {
    const double a = 2.0 * 3.14159265358979 * i / 64;
    path.push_back(foot + 0.05 * Vec3(std::cos(a), 0.0, std::sin(a)) - Vec3(0.05, 0, 0));
  }
  render::Camera camera;
  camera.eye_W = Vec3(0.2, -1.0, 0.4);
  camera.target_W = Vec3(0.0, 0.0, 0.32);
  const render::Image image = render::render_robot_with_path(leg, render::link_poses(world), path, camera, 400, 400);
  render::write_png(test::scratch_dir("render_leg") / "leg.png", image);
  const auto px = render::project(camera, 400, 400, path[16]);
  REQUIRE(px);
  const std::uint8_t* on_path = image.pixel(static_cast<int>(px->x()), static_cast<int>(px->y()));
  CHECK(on_path[2] > on_path[0] + 60);  // the path is drawn blue
}
