// Markers, arrows, paths (GL) and text lines (into the image) over the scene.
#include "app/render/overlays.h"

#include <algorithm>
#include <cstdint>

#include "app/render/gl.h"

namespace quadsim::render {
namespace {

constexpr double kMarkerLift_m = 0.002;  // above the ground, against z-fighting
constexpr double kArrowShaftRadius_m = 0.008;
constexpr double kArrowHeadRadius_m = 0.02;
constexpr double kArrowHeadLength_m = 0.045;
constexpr double kMinTube_m = 1e-9;      // shorter segments are not drawn
constexpr double kMinArrow_m = 1e-6;
constexpr int kImageRowsPerEm = 30;      // 16 px text (19 px lines) in a 480-row frame, 24 px in 720
constexpr int kMinTextSize_px = 11;      // DejaVu Sans Mono stays legible down to about this
constexpr double kTextMarginEm = 0.5;    // the box from the image's top left corner
constexpr double kTextPadEm = 0.3;       // text from the box's edges
constexpr double kTextBoxAlpha = 0.5;

// Rotation taking +z onto the unit vector d.
Eigen::Matrix3d z_onto(const Vec3& d) {
  return Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), d).toRotationMatrix();
}

void draw_marker(const Marker& m, const Primitives& primitives) {
  glPushMatrix();
  glTranslated(m.p_W.x(), m.p_W.y(), m.p_W.z() + (m.kind == Marker::Kind::kSphere ? 0.0 : kMarkerLift_m));
  glScaled(m.radius_m, m.radius_m, m.radius_m);
  gl::color(m.rgba);
  glCallList(m.kind == Marker::Kind::kDisc   ? primitives.disc
             : m.kind == Marker::Kind::kRing ? primitives.ring
                                             : primitives.sphere);
  glPopMatrix();
}

// A segment a-b as a cylinder of radius r.
void draw_tube(const Vec3& a, const Vec3& b, double r, const Primitives& primitives) {
  const Vec3 d = b - a;
  const double len = d.norm();
  if (len < kMinTube_m) return;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = z_onto(d / len);
  T.translation() = (a + b) / 2.0;
  glPushMatrix();
  gl::mult(T);
  glScaled(r, r, len);
  glCallList(primitives.cylinder);
  glPopMatrix();
}

void draw_arrow(const Arrow& a, const Primitives& primitives) {
  const Vec3 d = a.to_W - a.from_W;
  const double len = d.norm();
  if (len < kMinArrow_m) return;
  const double head = std::min(kArrowHeadLength_m, 0.5 * len);
  const Vec3 u = d / len;
  gl::color(a.rgba);
  draw_tube(a.from_W, a.to_W - head * u, kArrowShaftRadius_m, primitives);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = z_onto(u);
  T.translation() = a.to_W - head * u;
  glPushMatrix();
  gl::mult(T);
  glScaled(kArrowHeadRadius_m, kArrowHeadRadius_m, head);
  glCallList(primitives.cone);
  glPopMatrix();
}

void draw_polyline(const Polyline& line, const Primitives& primitives) {
  gl::color(line.rgba);
  for (std::size_t i = 1; i < line.points_W.size(); ++i)
    draw_tube(line.points_W[i - 1], line.points_W[i], line.radius_m, primitives);
  for (const Vec3& p : line.points_W) {
    glPushMatrix();
    glTranslated(p.x(), p.y(), p.z());
    glScaled(line.radius_m, line.radius_m, line.radius_m);
    glCallList(primitives.sphere);
    glPopMatrix();
  }
}

}  // namespace

void draw_overlay_shapes(const Overlay& overlay, const Primitives& primitives) {
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(-1.0f, -2.0f);
  for (const Marker& marker : overlay.markers) draw_marker(marker, primitives);
  glDisable(GL_POLYGON_OFFSET_FILL);
  // Arrows and paths show through the robot.
  glClear(GL_DEPTH_BUFFER_BIT);
  for (const Arrow& a : overlay.arrows) draw_arrow(a, primitives);
  for (const Polyline& p : overlay.polylines) draw_polyline(p, primitives);
}

int default_text_size_px(int image_height_px) { return std::max(kMinTextSize_px, image_height_px / kImageRowsPerEm); }

void draw_overlay_text(Image& image, const Overlay& overlay, const Font& font) {
  if (overlay.text.empty()) return;
  const std::uint8_t white[4] = {255, 255, 255, 255};
  const int margin = static_cast<int>(kTextMarginEm * font.size_px() + 0.5);
  const int pad = static_cast<int>(kTextPadEm * font.size_px() + 0.5);
  // One box around all lines: no gaps between lines for the scene to flicker through.
  int width = 0;
  for (const std::string& line : overlay.text) width = std::max(width, font.width_px(line));
  const int lines = static_cast<int>(overlay.text.size());
  shade_box(image, margin, margin, width + 2 * pad, lines * font.line_height_px() + 2 * pad, kTextBoxAlpha);
  int y = margin + pad;
  for (const std::string& line : overlay.text) {
    font.draw(image, margin + pad, y, line, white);
    y += font.line_height_px();
  }
}

}  // namespace quadsim::render
