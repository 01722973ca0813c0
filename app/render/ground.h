// Internal to the renderer: the ground, drawn from sim::terrain_height alone,
// so that a new terrain type needs no renderer change.
//
// Checker tiles (0.5 m) over 40 m x 40 m around the camera target. A tile
// whose height samples are all equal is one flat quad; any other tile within
// 6 m of the centre is a mesh through its samples (10 cm apart), and where the
// height jumps along a cell edge (a discontinuity, found by bisection) the
// cell is split there and a vertical face joins the two sides. Farther uneven
// tiles are a fan to their border samples unless a face crosses the border.
// Features narrower than the samples, and faces that end inside a cell, are
// not drawn exactly. The tiles are tinted by height (sand above z = 0, slate
// below), darkened in alternate 5 cm height bands and hill-shaded by their slope
// (ground.cc), so that bumps, steps, stairs and slopes show apart from the
// lighting; the vertical faces are a darker brown than any tread. The ground marks the stencil buffer:
// each horizontal level its own value, sloped ground another, faces none; the
// shadows are projected onto each level and the sloped ground (shadows.h).
#pragma once

#include <vector>

#include "app/render/parts.h"
#include "sim/terrain.h"

namespace quadsim::render {

// The ground's display list for one placement of the tiles, rebuilt when the
// camera target moves the tiles. The GL context owns the list.
struct GroundMesh {
  ListId list = 0;
  double shift_x_m = 0.0;  // where the tiles' centre is
  double shift_y_m = 0.0;
  std::vector<double> level_heights_m;  // level k has stencil level_stencil(k)
  bool sloped = false;                  // some ground takes kStencilSloped
};

// Stencil values the ground leaves (a shadowed pixel is one more).
constexpr int kMaxLevels = 8;  // more distinct levels count as sloped ground
constexpr int level_stencil(int level) { return 2 * level + 1; }
constexpr int kStencilSloped = level_stencil(kMaxLevels);

// The ground around centre_W, lit, with its stencil marks. Needs a current GL
// context; rebuilds mesh when the tiles move (or on the first call).
void draw_ground(const sim::Terrain& terrain, GroundMesh& mesh, const Vec3& centre_W);

}  // namespace quadsim::render
