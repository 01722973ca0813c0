// Planar projected shadows (a projection matrix onto z = h along the sun), one
// darkening per pixel by the stencil.
#include "app/render/shadows.h"

#include "app/render/ground.h"
#include "app/render/gl.h"

namespace quadsim::render {
namespace {

constexpr double kShadowAlpha = 0.45;
const Rgba kShadowColour(0.05, 0.05, 0.08, kShadowAlpha);

// Projects along the sun direction onto the plane z = h.
Eigen::Matrix4d shadow_matrix(double h) {
  const Vec3& L = kSunDirection_W;
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 2) = -L.x() / L.z();
  m(0, 3) = L.x() * h / L.z();
  m(1, 2) = -L.y() / L.z();
  m(1, 3) = L.y() * h / L.z();
  m(2, 2) = 0.0;
  m(2, 3) = h;
  return m;
}

}  // namespace

void draw_shadows(const sim::Terrain& terrain, const GroundMesh& ground, const std::vector<Part>& parts,
                  const std::vector<Eigen::Isometry3d>& T_WL) {
  glDisable(GL_LIGHTING);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  // No depth test: the stencil confines shadows to their plane's visible pixels
  // (a depth-tested coplanar shadow flickers on llvmpipe), and the robot is drawn after.
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_STENCIL_TEST);
  glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);  // each pixel darkened once, however many parts overlap
  gl::color(kShadowColour);
  auto plane = [&](double h, int stencil) {
    glStencilFunc(GL_EQUAL, stencil, 0xff);
    glPushMatrix();
    gl::mult(shadow_matrix(h));
    draw_parts(parts, T_WL, false);
    glPopMatrix();
  };
  for (int k = 0; k < static_cast<int>(ground.level_heights_m.size()); ++k)
    plane(ground.level_heights_m[k], level_stencil(k));
  if (ground.sloped) {
    // Projected onto the plane at the terrain height under the base: off by
    // the local relief times the sun's slope (about 2 cm on 3 cm bumps).
    const Vec3 base_W = T_WL.front().translation();
    plane(sim::terrain_height(terrain, base_W.x(), base_W.y()), kStencilSloped);
  }
  glDisable(GL_STENCIL_TEST);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glEnable(GL_LIGHTING);
}

}  // namespace quadsim::render
