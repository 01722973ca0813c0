// Unit shapes (box, sphere, cylinder, cone, disc, ring) as display lists, from
// which links, markers, arrows and paths are drawn scaled.
#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include "app/render/gl.h"
#include "app/render/parts.h"

namespace quadsim::render {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kRoundSegments = 24;  // around cylinders, cones, discs
constexpr int kSphereStacks = 12;
constexpr double kRingInner = 0.6;  // of the outer radius

void emit_cylinder() {  // radius 1, z in [-0.5, 0.5]
  glBegin(GL_QUAD_STRIP);
  for (int i = 0; i <= kRoundSegments; ++i) {
    const double a = 2.0 * kPi * i / kRoundSegments;
    glNormal3d(std::cos(a), std::sin(a), 0.0);
    glVertex3d(std::cos(a), std::sin(a), 0.5);
    glVertex3d(std::cos(a), std::sin(a), -0.5);
  }
  glEnd();
  for (double z : {0.5, -0.5}) {
    glBegin(GL_TRIANGLE_FAN);
    glNormal3d(0, 0, z > 0 ? 1 : -1);
    glVertex3d(0, 0, z);
    for (int i = 0; i <= kRoundSegments; ++i) {
      const double a = (z > 0 ? 1 : -1) * 2.0 * kPi * i / kRoundSegments;
      glVertex3d(std::cos(a), std::sin(a), z);
    }
    glEnd();
  }
}

void emit_sphere() {  // radius 1
  for (int i = 0; i < kSphereStacks; ++i) {
    const double p0 = kPi * (-0.5 + double(i) / kSphereStacks);
    const double p1 = kPi * (-0.5 + double(i + 1) / kSphereStacks);
    glBegin(GL_QUAD_STRIP);
    for (int j = 0; j <= kRoundSegments; ++j) {
      const double a = 2.0 * kPi * j / kRoundSegments;
      for (double p : {p1, p0}) {
        const Vec3 n(std::cos(p) * std::cos(a), std::cos(p) * std::sin(a), std::sin(p));
        glNormal3d(n.x(), n.y(), n.z());
        glVertex3d(n.x(), n.y(), n.z());
      }
    }
    glEnd();
  }
}

void emit_cube() {  // side 1, centred
  static const double n[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  glBegin(GL_QUADS);
  for (const auto& f : n) {
    const Vec3 N(f[0], f[1], f[2]);
    const Vec3 a = (std::abs(N.z()) > 0.5 ? Vec3::UnitX() : Vec3::UnitZ());
    const Vec3 b = N.cross(a);
    glNormal3d(N.x(), N.y(), N.z());
    for (const auto& [sa, sb] : std::array<std::pair<double, double>, 4>{{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}}) {
      const Vec3 p = 0.5 * (N + sa * a + sb * b);
      glVertex3d(p.x(), p.y(), p.z());
    }
  }
  glEnd();
}

void emit_cone() {  // base radius 1 at z = 0, apex at z = 1
  const double slope = 1.0 / std::sqrt(2.0);
  glBegin(GL_TRIANGLES);
  for (int i = 0; i < kRoundSegments; ++i) {
    const double a0 = 2.0 * kPi * i / kRoundSegments;
    const double a1 = 2.0 * kPi * (i + 1) / kRoundSegments;
    const double am = (a0 + a1) / 2.0;
    glNormal3d(slope * std::cos(am), slope * std::sin(am), slope);
    glVertex3d(0, 0, 1);
    glNormal3d(slope * std::cos(a0), slope * std::sin(a0), slope);
    glVertex3d(std::cos(a0), std::sin(a0), 0);
    glNormal3d(slope * std::cos(a1), slope * std::sin(a1), slope);
    glVertex3d(std::cos(a1), std::sin(a1), 0);
  }
  glEnd();
  glBegin(GL_TRIANGLE_FAN);
  glNormal3d(0, 0, -1);
  glVertex3d(0, 0, 0);
  for (int i = kRoundSegments; i >= 0; --i) {
    const double a = 2.0 * kPi * i / kRoundSegments;
    glVertex3d(std::cos(a), std::sin(a), 0);
  }
  glEnd();
}

void emit_annulus(double inner) {  // outer radius 1 at z = 0, facing +z
  glNormal3d(0, 0, 1);
  glBegin(GL_QUAD_STRIP);
  for (int i = 0; i <= kRoundSegments; ++i) {
    const double a = 2.0 * kPi * i / kRoundSegments;
    glVertex3d(std::cos(a), std::sin(a), 0);
    glVertex3d(inner * std::cos(a), inner * std::sin(a), 0);
  }
  glEnd();
}

}  // namespace

Primitives compile_primitives() {
  Primitives p;
  p.cube = gl::compile(emit_cube);
  p.sphere = gl::compile(emit_sphere);
  p.cylinder = gl::compile(emit_cylinder);
  p.cone = gl::compile(emit_cone);
  p.disc = gl::compile([] { emit_annulus(0.0); });
  p.ring = gl::compile([] { emit_annulus(kRingInner); });
  return p;
}

}  // namespace quadsim::render
