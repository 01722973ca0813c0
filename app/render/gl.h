// Internal to the renderer: the one header that includes OpenGL (through
// OSMesa's header, the only GL the renderer links). Every other renderer
// header is free of GL, OSMesa and assimp types; display lists cross them as
// ListId (parts.h), which is GLuint.
#pragma once

#include <GL/osmesa.h>

#include <array>
#include <type_traits>

#include <Eigen/Geometry>

#include "app/render/parts.h"

namespace quadsim::render::gl {

static_assert(std::is_same_v<ListId, GLuint>, "ListId must be GLuint");

inline void color(const Rgba& c) { glColor4d(c[0], c[1], c[2], c[3]); }

// Column-major 4x4 for glLoadMatrixd / glMultMatrixd.
inline std::array<double, 16> matrix(const Eigen::Matrix4d& m) {
  std::array<double, 16> a{};
  Eigen::Map<Eigen::Matrix4d>(a.data()) = m;
  return a;
}
inline void load(const Eigen::Matrix4d& m) { glLoadMatrixd(matrix(m).data()); }
inline void mult(const Eigen::Matrix4d& m) { glMultMatrixd(matrix(m).data()); }
inline void mult(const Eigen::Isometry3d& T) { mult(T.matrix()); }

// The GL calls of emit, compiled once into a display list.
template <typename F>
ListId compile(F&& emit) {
  const GLuint list = glGenLists(1);
  glNewList(list, GL_COMPILE);
  emit();
  glEndList();
  return list;
}

}  // namespace quadsim::render::gl
