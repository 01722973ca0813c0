// What the ground is, as plain data, and its height: the one function that
// physics (logging, start height) and the renderer (drawing, shadows) share.
//
// World frame: z up, metres. A new terrain type is its parameters here, its
// height in terrain.cc and its collision shape in physics.cc; the renderer
// draws any type from terrain_height alone.
#pragma once

#include <vector>

namespace quadsim::sim {

// A plane at z = 0 unless a height field or step is given.
struct Terrain {
  enum class Type { kFlat, kHeightField, kStep };
  Type type = Type::kFlat;
  // kHeightField: heights_m on a square grid of rows x cols, spacing_m apart,
  // centred on the origin. kStep: height step_height_m for x >= step_x_m.
  std::vector<double> heights_m;
  int rows = 0;
  int cols = 0;
  double spacing_m = 0.0;
  double step_x_m = 0.0;
  double step_height_m = 0.0;
  double friction = 1.0;
};

// Ground height at (x_m, y_m). On a height field: bilinear between its grid
// points, the edge values held outside the grid. Needs rows, cols >= 2 there.
double terrain_height(const Terrain& terrain, double x_m, double y_m);

}  // namespace quadsim::sim
