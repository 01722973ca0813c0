// Internal to the renderer: the ground under the robot, checker tiles that
// follow the camera, raised on a step, or a mesh through a height field.
// The ground marks the stencil buffer where shadows may fall (shadows.h).
#pragma once

#include "app/render/parts.h"
#include "sim/terrain.h"

namespace quadsim::render {

// Stencil values of the ground planes that take shadows (a shadowed pixel is one more).
constexpr int kStencilLowerGround = 1;
constexpr int kStencilUpperGround = 4;

struct GroundLists {
  ListId patch = 0;  // checker tiles on z = 0 around the origin
  ListId field = 0;  // the height field's mesh; 0: none
};

// Needs a current GL context.
GroundLists compile_ground(const sim::Terrain& terrain);

// The ground around centre_W, lit, with stencil marks for the shadows.
void draw_ground(const sim::Terrain& terrain, const GroundLists& lists, const Vec3& centre_W);

}  // namespace quadsim::render
