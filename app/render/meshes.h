// Internal to the renderer: mesh files (assimp) as display lists.
#pragma once

#include <filesystem>
#include <vector>

#include "app/render/parts.h"
#include "sim/mesh.h"

namespace quadsim::render {

// One material's triangles of a mesh file, in the file's frame (no GL needed):
// what compile_mesh draws, also exported by the HTML report (app/report/report.cc).
using MeshTriangles = sim::MeshTriangles;

// Reads a mesh file through sim::read_mesh (the reader load_urdf checks every
// mesh with). Throws RenderError when it cannot be read or has no triangles.
std::vector<MeshTriangles> load_mesh(const std::filesystem::path& file);

// One material of a mesh file: its triangles in the file's frame, compiled.
struct MeshList {
  ListId list = 0;
  Rgba rgba = Rgba::Ones();  // the file's diffuse colour; white without a material
};

// Reads a mesh file and compiles it, one list per material. Needs a current
// GL context. Throws RenderError when the file cannot be read or has no triangles.
std::vector<MeshList> compile_mesh(const std::filesystem::path& file);

}  // namespace quadsim::render
