// Internal to the renderer: the robot's shadows, projected along the sun onto
// planes and confined by the ground's stencil marks (ground.h): onto each
// horizontal level exactly, onto sloped ground at the height under the base.
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "app/render/ground.h"
#include "app/render/robot_parts.h"
#include "sim/terrain.h"

namespace quadsim::render {

// After draw_ground (with this mesh), before the robot. T_WL.front() is the base.
void draw_shadows(const sim::Terrain& terrain, const GroundMesh& ground, const std::vector<Part>& parts,
                  const std::vector<Eigen::Isometry3d>& T_WL);

}  // namespace quadsim::render
