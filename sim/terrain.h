// What the ground is, as plain data, and its height: the one function that
// physics (logging, start height) and the renderer (drawing, shadows) share.
//
// World frame: z up, metres. A new terrain type is its name and parameters
// here, its construction and height in terrain.cc and its collision shape in
// physics.cc; the renderer draws any type from terrain_height alone, and a
// config's `terrain` section is read straight into TerrainSpec.
#pragma once

#include <vector>

#include "core/schema.h"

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

inline const config::Names<Terrain::Type> kTerrainNames{
    {{Terrain::Type::kFlat, "flat"}, {Terrain::Type::kHeightField, "heightfield"}, {Terrain::Type::kStep, "step"}}};

// What a config says about the ground; make_terrain() builds it.
struct TerrainSpec {
  Terrain::Type type = Terrain::Type::kFlat;
  double amplitude_m = 0.0;         // heightfield: bumps up to this height
  double spacing_m = 0.1;           // heightfield grid
  double size_m = 12.0;             // heightfield side length, centred on the start
  double flat_radius_m = 0.6;       // heightfield: flat where the robot starts
  double step_x_m = 1.0;            // step: its edge
  double step_height_m = 0.0;       // step: its height
  double friction = 1.0;
  template <class V> void visit(V& v) {
    using namespace config;
    v("type", type, kTerrainNames);
    v("amplitude_m", amplitude_m, between(0.0, 0.2));
    v("spacing_m", spacing_m, between(0.02, 1.0));
    v("size_m", size_m, between(1.0, 100.0));
    v("flat_radius_m", flat_radius_m, between(0.0, 10.0));
    v("step_x_m", step_x_m, between(-50.0, 50.0));
    v("step_height_m", step_height_m, between(-0.3, 0.3));
    v("friction", friction, between(0.0, 5.0));
  }
};

// The ground a spec describes; random types draw from `seed` only.
Terrain make_terrain(const TerrainSpec& spec, unsigned seed);

// Ground height at (x_m, y_m). On a height field: bilinear between its grid
// points, the edge values held outside the grid. Needs rows, cols >= 2 there.
double terrain_height(const Terrain& terrain, double x_m, double y_m);

}  // namespace quadsim::sim
