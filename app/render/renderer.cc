// The scene renderer: an OSMesa context and the order a frame is drawn in.
// The parts live beside it: primitives, meshes and robot_parts (the robot),
// camera, lighting (sky, lights, fog), ground, shadows, overlays.
#include "app/render/renderer.h"

#include <stdexcept>
#include <string>

#include "app/render/camera.h"
#include "app/render/font.h"
#include "app/render/gl.h"
#include "app/render/ground.h"
#include "app/render/lighting.h"
#include "app/render/overlays.h"
#include "app/render/parts.h"
#include "app/render/robot_parts.h"
#include "app/render/shadows.h"

namespace quadsim::render {
namespace {

constexpr int kDepthBits = 24;
constexpr int kStencilBits = 8;
constexpr int kMaxSupersample = 4;
constexpr int kFigureSupersample = 3;

}  // namespace

struct SceneRenderer::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;  // render_width() x render_height()
  int width = 0;                      // of the output image
  int height = 0;
  int render_width() const { return width * options.supersample; }
  int render_height() const { return height * options.supersample; }
  SceneOptions options;
  Primitives primitives;
  GroundMesh ground;  // built at the first frame, rebuilt as the camera moves on
  std::vector<Part> parts;
  std::unique_ptr<Font> font;  // the overlay text's, loaded with the renderer so that a missing font fails early

  void make_current() {
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, render_width(), render_height()))
      throw RenderError("OSMesaMakeCurrent failed");
    OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 of the buffer is the top of the image
  }
};

SceneRenderer::SceneRenderer(const RobotDescription& robot, const SceneOptions& options, int width_px,
                             int height_px)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (options.supersample < 1 || options.supersample > kMaxSupersample)
    throw std::invalid_argument("SceneRenderer: supersample must be 1 to " + std::to_string(kMaxSupersample) +
                                ", got " + std::to_string(options.supersample));
  m.width = width_px;
  m.height = height_px;
  m.options = options;
  m.font = std::make_unique<Font>(find_font_file(),
                                  options.text_size_px > 0 ? options.text_size_px : default_text_size_px(height_px));
  m.buffer.assign(static_cast<std::size_t>(m.render_width()) * m.render_height() * 4, 0);
  m.context = OSMesaCreateContextExt(OSMESA_RGBA, kDepthBits, kStencilBits, 0, nullptr);
  if (m.context == nullptr) throw RenderError("OSMesaCreateContextExt failed (no software OpenGL available)");
  try {
    m.make_current();
    m.primitives = compile_primitives();
    m.parts = build_parts(robot, m.primitives);
  } catch (...) {
    OSMesaDestroyContext(m.context);
    throw;
  }
}

SceneRenderer::~SceneRenderer() {
  if (impl_ && impl_->context) OSMesaDestroyContext(impl_->context);
}

int SceneRenderer::width() const { return impl_->width; }
int SceneRenderer::height() const { return impl_->height; }

Image SceneRenderer::render(const std::vector<Eigen::Isometry3d>& T_WL, const Camera& camera, const Overlay& overlay) {
  Impl& m = *impl_;
  if (T_WL.size() < static_cast<std::size_t>(links_needed(m.parts)))
    throw std::invalid_argument("SceneRenderer::render: fewer link poses than the description has links");
  m.make_current();
  glViewport(0, 0, m.render_width(), m.render_height());
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glClearColor(kSkyHorizon[0], kSkyHorizon[1], kSkyHorizon[2], 1.0f);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_FALSE);  // alpha stays opaque
  glDisable(GL_CULL_FACE);
  glShadeModel(GL_SMOOTH);
  glEnable(GL_NORMALIZE);
  glDepthFunc(GL_LEQUAL);
  draw_sky();

  glMatrixMode(GL_PROJECTION);
  gl::load(perspective(camera.fov_deg, double(m.width) / m.height));
  glMatrixMode(GL_MODELVIEW);
  gl::load(look_at(camera.eye_W, camera.target_W));
  setup_lighting();

  if (m.options.ground) {
    draw_ground(m.options.terrain, m.ground, camera.target_W);
    if (m.options.shadows) draw_shadows(m.options.terrain, m.ground, m.parts, T_WL);
  }
  draw_parts(m.parts, T_WL, true);
  draw_overlay_shapes(overlay, m.primitives);
  glFinish();

  Image image(m.width, m.height);
  if (m.options.supersample == 1) {
    image.rgba = m.buffer;
  } else {
    downsample(m.buffer, m.options.supersample, image);
  }
  draw_overlay_text(image, overlay, *m.font);
  return image;
}

std::vector<Eigen::Isometry3d> link_poses(const sim::PhysicsWorld& world) {
  std::vector<Eigen::Isometry3d> poses;
  const int n = static_cast<int>(world.description().links.size());
  poses.reserve(n);
  for (int l = 0; l < n; ++l) poses.push_back(world.link_pose(l));
  return poses;
}

Image render_robot_with_path(const RobotDescription& robot, const std::vector<Eigen::Isometry3d>& T_WL,
                             const std::vector<Vec3>& path_W, const Camera& camera, int width_px, int height_px,
                             bool ground) {
  SceneOptions options;
  options.ground = ground;
  options.supersample = kFigureSupersample;  // a single figure: smooth edges are worth the fill time
  SceneRenderer renderer(robot, options, width_px, height_px);
  Overlay overlay;
  Polyline line;
  line.points_W = path_W;
  overlay.polylines.push_back(line);
  return renderer.render(T_WL, camera, overlay);
}

}  // namespace quadsim::render
