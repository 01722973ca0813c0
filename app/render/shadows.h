// Internal to the renderer: the robot's shadows, projected along the sun onto
// the ground planes and confined to the ground's stencil marks (ground.h).
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "app/render/robot_parts.h"
#include "sim/terrain.h"

namespace quadsim::render {

// After draw_ground, before the robot. field_drawn: the height field's mesh
// was drawn (GroundLists::field). T_WL.front() is the base.
void draw_shadows(const sim::Terrain& terrain, bool field_drawn, const std::vector<Part>& parts,
                  const std::vector<Eigen::Isometry3d>& T_WL);

}  // namespace quadsim::render
