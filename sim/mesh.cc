#include "sim/mesh.h"

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <map>
#include <string>

#include "core/input_error.h"

namespace quadsim::sim {

std::vector<MeshTriangles> read_mesh(const std::filesystem::path& file) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      file.string(), aiProcess_Triangulate | aiProcess_GenSmoothNormals | aiProcess_PreTransformVertices |
                         aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mNumMeshes == 0)
    throw input_error(file.string(), "mesh",
                      std::string("assimp cannot read it (") + importer.GetErrorString() +
                          "); expected a mesh file with triangles (STL, OBJ, COLLADA .dae, ...)");
  std::map<unsigned, MeshTriangles> by_material;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || !mesh->HasNormals()) continue;
    MeshTriangles& sub = by_material[mesh->mMaterialIndex];
    const aiMaterial* material = scene->mMaterials[mesh->mMaterialIndex];
    aiColor4D diffuse(1, 1, 1, 1);
    // A file without materials gets assimp's default one: then the URDF colour alone counts.
    if (material->GetName() != aiString(AI_DEFAULT_MATERIAL_NAME) &&
        material->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS)
      sub.rgba = Eigen::Vector4d(diffuse.r, diffuse.g, diffuse.b, 1.0);
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (unsigned k = 0; k < 3; ++k) {
        const aiVector3D& p = mesh->mVertices[face.mIndices[k]];
        const aiVector3D& n = mesh->mNormals[face.mIndices[k]];
        sub.positions.insert(sub.positions.end(), {p.x, p.y, p.z});
        sub.normals.insert(sub.normals.end(), {n.x, n.y, n.z});
      }
    }
  }
  std::vector<MeshTriangles> out;
  for (auto& [index, sub] : by_material)
    if (!sub.positions.empty()) out.push_back(std::move(sub));
  if (out.empty())
    throw input_error(file.string(), "mesh", "has no triangles; expected a mesh file with triangles (STL, OBJ, COLLADA .dae, ...)");
  return out;
}

}  // namespace quadsim::sim
