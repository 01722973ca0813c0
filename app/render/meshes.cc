// Mesh files (sim::read_mesh): triangles grouped by material, one display list each.
#include "app/render/meshes.h"

#include <string>

#include "app/render/gl.h"
#include "core/input_error.h"

namespace quadsim::render {
namespace {

ListId compile_submesh(const MeshTriangles& sub) {
  return gl::compile([&] {
    glBegin(GL_TRIANGLES);
    for (std::size_t i = 0; i < sub.positions.size(); i += 3) {
      glNormal3fv(&sub.normals[i]);
      glVertex3fv(&sub.positions[i]);
    }
    glEnd();
  });
}

}  // namespace

std::vector<MeshTriangles> load_mesh(const std::filesystem::path& file) {
  try {
    return sim::read_mesh(file);
  } catch (const InputError& e) {
    throw RenderError(e.what());
  }
}

std::vector<MeshList> compile_mesh(const std::filesystem::path& file) {
  std::vector<MeshList> lists;
  for (const MeshTriangles& sub : load_mesh(file)) lists.push_back({compile_submesh(sub), sub.rgba});
  return lists;
}

}  // namespace quadsim::render
