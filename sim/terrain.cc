#include "sim/terrain.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace quadsim::sim {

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
