// Mesh files through assimp, as triangles: the one reader that the URDF check
// (sim/urdf.cc), the renderer and the HTML report share, so a mesh the check
// accepts is one they can draw.
#pragma once

#include <filesystem>
#include <vector>

#include <Eigen/Core>

namespace quadsim::sim {

// One material's triangles of a mesh file, in the file's frame.
struct MeshTriangles {
  std::vector<float> positions;  // xyz per vertex, 3 vertices per triangle
  std::vector<float> normals;
  Eigen::Vector4d rgba = Eigen::Vector4d::Ones();  // the file's diffuse colour; white without a material
};

// Reads a mesh file. Throws InputError "<file>: mesh: <problem>" when assimp
// cannot read it or it holds no triangles (a text file named .stl, say).
std::vector<MeshTriangles> read_mesh(const std::filesystem::path& file);

}  // namespace quadsim::sim
