#include "sim/terrain.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>

namespace quadsim::sim {

// Flat, a step, or a seeded height field of bumps up to amplitude_m, smoothed
// over neighbours, flat around the start.
Terrain make_terrain(const TerrainSpec& tc, unsigned seed) {
  Terrain t;
  t.friction = tc.friction;
  if (tc.type == Terrain::Type::kFlat) return t;
  if (tc.type == Terrain::Type::kStep) {
    t.type = Terrain::Type::kStep;
    t.step_x_m = tc.step_x_m;
    t.step_height_m = tc.step_height_m;
    return t;
  }
  t.type = Terrain::Type::kHeightField;
  t.spacing_m = tc.spacing_m;
  t.rows = t.cols = static_cast<int>(std::lround(tc.size_m / tc.spacing_m)) + 1;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, tc.amplitude_m);
  std::vector<double> raw(static_cast<std::size_t>(t.rows) * t.cols);
  for (double& h : raw) h = u(rng);
  t.heights_m.assign(raw.size(), 0.0);
  const double half = (t.cols - 1) / 2.0;
  for (int r = 0; r < t.rows; ++r) {
    for (int c = 0; c < t.cols; ++c) {
      const double x = (c - half) * t.spacing_m, y = (r - half) * t.spacing_m;
      if (std::hypot(x, y) < tc.flat_radius_m) continue;
      double sum = 0.0;
      int n = 0;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const int rr = std::clamp(r + dr, 0, t.rows - 1), cc = std::clamp(c + dc, 0, t.cols - 1);
          sum += raw[static_cast<std::size_t>(rr) * t.cols + cc];
          ++n;
        }
      // Smoothing shrinks the peaks; rescale so bumps still reach the amplitude.
      t.heights_m[static_cast<std::size_t>(r) * t.cols + c] = std::min(tc.amplitude_m, 1.5 * sum / n);
    }
  }
  return t;
}

double terrain_height(const Terrain& terrain, double x_m, double y_m) {
  const Terrain& t = terrain;
  switch (t.type) {
    case Terrain::Type::kFlat: return 0.0;
    case Terrain::Type::kStep: return x_m >= t.step_x_m ? t.step_height_m : 0.0;
    case Terrain::Type::kHeightField: {
      // Bilinear in the grid, as Bullet triangulates it closely enough for logging.
      const double gx = x_m / t.spacing_m + (t.cols - 1) / 2.0;
      const double gy = y_m / t.spacing_m + (t.rows - 1) / 2.0;
      const int ix = std::clamp(static_cast<int>(std::floor(gx)), 0, t.cols - 2);
      const int iy = std::clamp(static_cast<int>(std::floor(gy)), 0, t.rows - 2);
      const double fx = std::clamp(gx - ix, 0.0, 1.0);
      const double fy = std::clamp(gy - iy, 0.0, 1.0);
      auto h = [&](int r, int c) { return t.heights_m[static_cast<std::size_t>(r) * t.cols + c]; };
      return (1 - fy) * ((1 - fx) * h(iy, ix) + fx * h(iy, ix + 1)) + fy * ((1 - fx) * h(iy + 1, ix) + fx * h(iy + 1, ix + 1));
    }
  }
  return 0.0;
}

}  // namespace quadsim::sim
