// The ground: checker tiles, the step's two levels and face, the height field's mesh.
#include "app/render/ground.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "app/render/gl.h"

namespace quadsim::render {
namespace {

constexpr double kTile_m = 0.5;         // checker square
constexpr int kTilesHalf = 40;          // tiles each side of the patch centre (20 m)
constexpr double kUnderField_m = 0.01;  // the plain ground below a height field's lowest point
const Rgba kTileLight(0.80, 0.80, 0.78, 1.0);
const Rgba kTileDark(0.62, 0.64, 0.66, 1.0);
const Rgba kStepSide(0.55, 0.50, 0.45, 1.0);

ListId compile_patch() {
  return gl::compile([] {
    glNormal3d(0, 0, 1);
    glBegin(GL_QUADS);
    for (int i = -kTilesHalf; i < kTilesHalf; ++i)
      for (int j = -kTilesHalf; j < kTilesHalf; ++j) {
        gl::color(((i + j) & 1) ? kTileDark : kTileLight);
        const double x = i * kTile_m, y = j * kTile_m;
        glVertex3d(x, y, 0);
        glVertex3d(x + kTile_m, y, 0);
        glVertex3d(x + kTile_m, y + kTile_m, 0);
        glVertex3d(x, y + kTile_m, 0);
      }
    glEnd();
  });
}

// A triangle mesh through the grid points, checkered per cell.
ListId compile_field(const sim::Terrain& t) {
  auto point = [&](int r, int c) {
    return Vec3((c - (t.cols - 1) / 2.0) * t.spacing_m, (r - (t.rows - 1) / 2.0) * t.spacing_m,
                t.heights_m[static_cast<std::size_t>(r) * t.cols + c]);
  };
  auto normal = [&](int r, int c) {
    const Vec3 dx = point(r, std::min(c + 1, t.cols - 1)) - point(r, std::max(c - 1, 0));
    const Vec3 dy = point(std::min(r + 1, t.rows - 1), c) - point(std::max(r - 1, 0), c);
    return dx.cross(dy).normalized();
  };
  return gl::compile([&] {
    glBegin(GL_TRIANGLES);
    for (int r = 0; r + 1 < t.rows; ++r)
      for (int c = 0; c + 1 < t.cols; ++c) {
        const Vec3 centre = point(r, c);
        const int checker = static_cast<int>(std::floor(centre.x() / kTile_m) + std::floor(centre.y() / kTile_m));
        gl::color((checker & 1) ? kTileDark : kTileLight);
        for (auto [dr, dc] : std::array<std::pair<int, int>, 6>{{{0, 0}, {0, 1}, {1, 1}, {0, 0}, {1, 1}, {1, 0}}}) {
          const Vec3 n = normal(r + dr, c + dc);
          const Vec3 p = point(r + dr, c + dc);
          glNormal3d(n.x(), n.y(), n.z());
          glVertex3d(p.x(), p.y(), p.z());
        }
      }
    glEnd();
  });
}

}  // namespace

GroundLists compile_ground(const sim::Terrain& t) {
  GroundLists lists;
  lists.patch = compile_patch();
  if (t.type == sim::Terrain::Type::kHeightField && t.rows >= 2 && t.cols >= 2) lists.field = compile_field(t);
  return lists;
}

void draw_ground(const sim::Terrain& t, const GroundLists& lists, const Vec3& centre_W) {
  // Shift by whole double tiles so the checker stays put in the world.
  const double period = 2.0 * kTile_m;
  const double sx = period * std::round(centre_W.x() / period);
  const double sy = period * std::round(centre_W.y() / period);
  const double base_z = lists.field ? *std::min_element(t.heights_m.begin(), t.heights_m.end()) - kUnderField_m : 0.0;
  // The planes mark the stencil so that shadows land on them only.
  const bool flat_planes = t.type != sim::Terrain::Type::kHeightField;
  if (flat_planes) glEnable(GL_STENCIL_TEST);
  glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
  glStencilFunc(GL_ALWAYS, kStencilLowerGround, 0xff);
  glPushMatrix();
  glTranslated(sx, sy, base_z);
  if (t.type == sim::Terrain::Type::kStep) {
    // Lower part: x < step_x; upper: x >= step_x, raised.
    const double clip_lower[4] = {-1, 0, 0, t.step_x_m - sx};
    glClipPlane(GL_CLIP_PLANE0, clip_lower);
    glEnable(GL_CLIP_PLANE0);
    glCallList(lists.patch);
    const double clip_upper[4] = {1, 0, 0, -(t.step_x_m - sx)};
    glClipPlane(GL_CLIP_PLANE0, clip_upper);
    glTranslated(0, 0, t.step_height_m);
    glStencilFunc(GL_ALWAYS, kStencilUpperGround, 0xff);
    glCallList(lists.patch);
    glDisable(GL_CLIP_PLANE0);
  } else {
    glCallList(lists.patch);
  }
  glPopMatrix();
  glStencilFunc(GL_ALWAYS, 0, 0xff);
  if (t.type == sim::Terrain::Type::kStep) {
    const double half = kTilesHalf * kTile_m;
    gl::color(kStepSide);
    glNormal3d(-1, 0, 0);
    glBegin(GL_QUADS);
    glVertex3d(t.step_x_m, sy - half, 0);
    glVertex3d(t.step_x_m, sy + half, 0);
    glVertex3d(t.step_x_m, sy + half, t.step_height_m);
    glVertex3d(t.step_x_m, sy - half, t.step_height_m);
    glEnd();
  }
  glDisable(GL_STENCIL_TEST);
  if (lists.field) {
    // The height field takes shadows too (shadows.cc).
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_ALWAYS, kStencilLowerGround, 0xff);
    glCallList(lists.field);
    glDisable(GL_STENCIL_TEST);
  }
}

}  // namespace quadsim::render
