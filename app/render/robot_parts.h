// Internal to the renderer: a robot description as draw calls. URDF boxes,
// cylinders and spheres become scaled unit primitives; each mesh file is read
// once (assimp, meshes.cc) and becomes one display list per material.
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "app/render/parts.h"

namespace quadsim::render {

// One draw call of a link's visual: a display list in the shape frame, scaled.
struct Part {
  int link = 0;
  Eigen::Isometry3d T_LS = Eigen::Isometry3d::Identity();
  Vec3 scale = Vec3::Ones();
  ListId list = 0;
  Rgba rgba = Rgba::Ones();  // the URDF colour times the mesh material's
};

// Needs a current GL context. Throws RenderError when a mesh cannot be read.
std::vector<Part> build_parts(const RobotDescription& robot, const Primitives& primitives);

// The number of link poses draw_parts needs.
int links_needed(const std::vector<Part>& parts);

// T_WL: every link's world pose. Without colour: in the current colour (shadows).
void draw_parts(const std::vector<Part>& parts, const std::vector<Eigen::Isometry3d>& T_WL, bool with_colour);

}  // namespace quadsim::render
