// What the ground is, as plain data, and its height: the one function that
// physics (logging, start height) and the renderer (drawing, shadows) share.
//
// World frame: z up, metres. A new terrain type is its name, parameters and
// visit() lines here, its height (its generation, if any, and any rule across
// its keys) in terrain.cc, its collision shape in physics.cc, and its name and
// keys in tests/fuzz/scenario.dict; the renderer draws any type from
// terrain_height alone, and a config's `terrain` section is read straight
// into Terrain.
#pragma once

#include <optional>
#include <vector>

#include "core/schema.h"

namespace quadsim::sim {

// The ground: a plane at z = 0, a height field, or a profile along x. The
// fields are what a config's `terrain` section says; a height field's grid is
// generated from them and the run's seed by build_terrain().
//
// The height field: white noise (uniform, from the run's seed) on the grid,
// convolved with a Gaussian of standard deviation wavelength_m / (2 pi), so
// that wavelength_m is where its amplitude response falls to exp(-1/2) and
// shorter waves are filtered out; multiplied by a weight 0 inside
// flat_radius_m that rises smoothly (smoothstep, C1) to 1 over ramp_m beyond
// it, and by one that falls the same way to 0 over ramp_m inside the patch's
// border; then scaled so that max - min of the grid heights is exactly
// amplitude_m. The start disc and the border stay at z = 0, between the
// field's min and max. Beyond the patch (size_m square) the ground is flat at
// z = 0, as far as any other terrain's (sim/physics.h: kGroundReach_m).
struct Terrain {
  enum class Type { kFlat, kHeightField, kStep, kSlope, kStairs };
  Type type = Type::kFlat;
  // kHeightField: a square patch of size_m, centred on the start, of grid
  // points spacing_m apart (grid_points() a side).
  double amplitude_m = 0.0;         // peak-to-valley height
  double spacing_m = 0.1;           // grid spacing
  double size_m = 12.0;             // side length, centred on the start
  double flat_radius_m = 0.6;       // flat where the robot starts
  double ramp_m = 0.5;              // blend from the flat disc to the full field
  double wavelength_m = 0.6;        // shortest wavelength kept (see above)
  // kStep: 0 for x < step_x_m, step_height_m (up if > 0, down if < 0) from it on.
  double step_x_m = 1.0;
  double step_height_m = 0.0;
  // kSlope: 0 for x < slope_x_m, then a plane rising (falling if the angle is
  // negative) at slope_angle_deg along +x over slope_length_m of x, then flat.
  double slope_x_m = 1.0;
  double slope_angle_deg = 0.0;
  double slope_length_m = 3.0;
  // kStairs: 0 for x < stairs_x_m; stair k (k = 1..stairs_count) starts at
  // stairs_x_m + (k - 1) tread_m at height k riser_m (down if riser_m < 0);
  // the last one runs on.
  double stairs_x_m = 1.0;
  double riser_m = 0.05;
  double tread_m = 0.3;
  int stairs_count = 5;
  double friction = 1.0;
  // kHeightField, generated (not a config key): the grid's heights, row r and
  // column c at heights_m[r * grid_points() + c], x = (c - (n - 1) / 2) spacing_m,
  // y = (r - (n - 1) / 2) spacing_m. Empty until build_terrain() fills it.
  std::vector<double> heights_m;

  // Grid points along each side of a height field: size_m / spacing_m + 1, rounded.
  int grid_points() const;

  // The config's keys (defined below kTerrainNames).
  template <class V> void visit(V& v);
  // The rules across keys: a height field of amplitude_m > 0 has grid points
  // outside its flat disc and off its border, where the field is not held at 0.
  std::optional<config::Problem> check() const;
};

inline const config::Names<Terrain::Type> kTerrainNames{{{Terrain::Type::kFlat, "flat"},
                                                         {Terrain::Type::kHeightField, "heightfield"},
                                                         {Terrain::Type::kStep, "step"},
                                                         {Terrain::Type::kSlope, "slope"},
                                                         {Terrain::Type::kStairs, "stairs"}}};

template <class V> void Terrain::visit(V& v) {
  using namespace config;
  v("type", type, kTerrainNames, "the ground's shape");
  v("amplitude_m", amplitude_m, between(0.0, 0.5), "heightfield: peak-to-valley height");
  v("spacing_m", spacing_m, between(0.02, 1.0), "heightfield: grid spacing");
  v("size_m", size_m, between(1.0, 100.0), "heightfield: side of the square patch, centred on the start");
  v("flat_radius_m", flat_radius_m, between(0.0, 10.0), "heightfield: flat disc where the robot starts");
  v("ramp_m", ramp_m, between(0.0, 10.0), "heightfield: blend from the flat disc (and to the border) over this");
  v("wavelength_m", wavelength_m, between(0.05, 10.0), "heightfield: shortest wavelength kept");
  v("step_x_m", step_x_m, between(-50.0, 50.0), "step: x of its edge");
  v("step_height_m", step_height_m, between(-0.3, 0.3), "step: its height, negative for a step down");
  v("slope_x_m", slope_x_m, between(-50.0, 50.0), "slope: x where it starts (flat before)");
  v("slope_angle_deg", slope_angle_deg, between(-30.0, 30.0), "slope: up along +x if > 0, down if < 0");
  v("slope_length_m", slope_length_m, between(0.1, 40.0), "slope: its run along x (flat after)");
  v("stairs_x_m", stairs_x_m, between(-50.0, 50.0), "stairs: x of the first riser");
  v("riser_m", riser_m, between(-0.3, 0.3), "stairs: each stair's rise, negative for a flight down");
  v("tread_m", tread_m, between(0.05, 5.0), "stairs: each stair's depth along x");
  v("stairs_count", stairs_count, between(1, 100), "stairs: how many");
  v("friction", friction, between(0.0, 5.0), "friction coefficient of the ground");
}

// The terrain with its generated parts filled: a height field's heights_m,
// drawn from `seed` only. Other types come back as they are.
Terrain build_terrain(Terrain terrain, unsigned seed);

// Ground height at (x_m, y_m). On a height field: bilinear between its grid
// points, the border's values (0) held outside the grid, as physics has it
// (a height field must have been built: build_terrain).
// Physics' collision shapes follow it exactly (the height field to within
// Bullet's triangulation of a grid cell).
double terrain_height(const Terrain& terrain, double x_m, double y_m);

// A slope's total rise (negative for a slope down), m.
double slope_rise_m(const Terrain& terrain);

}  // namespace quadsim::sim
