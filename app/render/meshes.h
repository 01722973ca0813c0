// Internal to the renderer: mesh files (assimp) as display lists.
#pragma once

#include <filesystem>
#include <vector>

#include "app/render/parts.h"

namespace quadsim::render {

// One material of a mesh file: its triangles in the file's frame, compiled.
struct MeshList {
  ListId list = 0;
  Rgba rgba = Rgba::Ones();  // the file's diffuse colour; white without a material
};

// Reads a mesh file and compiles it, one list per material. Needs a current
// GL context. Throws RenderError when the file cannot be read or has no triangles.
std::vector<MeshList> compile_mesh(const std::filesystem::path& file);

}  // namespace quadsim::render
