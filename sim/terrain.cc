#include "sim/terrain.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>

namespace quadsim::sim {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
// The Gaussian kernel is cut at this many standard deviations (weights below 1e-4 of the peak).
constexpr double kKernelSigmas = 4.3;

// Normalised 1-D Gaussian weights of standard deviation sigma_cells, centre at index half.
std::vector<double> gaussian_kernel(double sigma_cells) {
  const int half = std::max(1, static_cast<int>(std::ceil(kKernelSigmas * sigma_cells)));
  std::vector<double> w(2 * half + 1);
  double sum = 0.0;
  for (int k = -half; k <= half; ++k) sum += w[k + half] = std::exp(-0.5 * k * k / (sigma_cells * sigma_cells));
  for (double& x : w) x /= sum;
  return w;
}

// 0 below 0, 1 above 1, smoothstep between: continuous with its first derivative.
double smoothstep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

// The height field of the spec (see terrain.h for the generator).
void make_height_field(const TerrainSpec& tc, unsigned seed, Terrain& t) {
  t.spacing_m = tc.spacing_m;
  t.rows = t.cols = static_cast<int>(std::lround(tc.size_m / tc.spacing_m)) + 1;
  const int n = t.cols;
  const std::vector<double> kernel = gaussian_kernel(tc.wavelength_m / (2.0 * M_PI) / tc.spacing_m);
  const int half = static_cast<int>(kernel.size() / 2);
  // Noise on a grid padded by the kernel's half width, so the field's edges are smoothed like its centre.
  const int padded = n + 2 * half;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> noise(static_cast<std::size_t>(padded) * padded);
  for (double& h : noise) h = u(rng);
  // Separable convolution: along columns (padded rows x n), then along rows (n x n).
  std::vector<double> along_x(static_cast<std::size_t>(padded) * n, 0.0);
  for (int r = 0; r < padded; ++r)
    for (int c = 0; c < n; ++c) {
      double sum = 0.0;
      for (int k = 0; k < static_cast<int>(kernel.size()); ++k) sum += kernel[k] * noise[static_cast<std::size_t>(r) * padded + c + k];
      along_x[static_cast<std::size_t>(r) * n + c] = sum;
    }
  t.heights_m.assign(static_cast<std::size_t>(n) * n, 0.0);
  const double centre = (n - 1) / 2.0;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      double sum = 0.0;
      for (int k = 0; k < static_cast<int>(kernel.size()); ++k) sum += kernel[k] * along_x[static_cast<std::size_t>(r + k) * n + c];
      // Blend into the flat start disc over the ramp, and into the flat ground beyond the
      // patch over the same ramp inside its border, so that the border is at z = 0 all round.
      const double radius_m = std::hypot((c - centre) * t.spacing_m, (r - centre) * t.spacing_m);
      const double edge_m = std::min({c, r, n - 1 - c, n - 1 - r}) * t.spacing_m;
      const double weight = tc.ramp_m > 0.0 ? smoothstep((radius_m - tc.flat_radius_m) / tc.ramp_m) * smoothstep(edge_m / tc.ramp_m)
                                            : (radius_m < tc.flat_radius_m || edge_m <= 0.0 ? 0.0 : 1.0);
      t.heights_m[static_cast<std::size_t>(r) * n + c] = weight * sum;
    }
  // Peak to valley is the amplitude, exactly; z = 0 (the disc) lies between.
  const auto [lo, hi] = std::minmax_element(t.heights_m.begin(), t.heights_m.end());
  const double range = *hi - *lo;
  const double scale = range > 0.0 ? tc.amplitude_m / range : 0.0;
  for (double& h : t.heights_m) h *= scale;
}

}  // namespace

Terrain make_terrain(const TerrainSpec& tc, unsigned seed) {
  Terrain t;
  t.type = tc.type;
  t.friction = tc.friction;
  switch (tc.type) {
    case Terrain::Type::kFlat: break;
    case Terrain::Type::kStep:
      t.step_x_m = tc.step_x_m;
      t.step_height_m = tc.step_height_m;
      break;
    case Terrain::Type::kSlope:
      t.slope_x_m = tc.slope_x_m;
      t.slope_angle_deg = tc.slope_angle_deg;
      t.slope_length_m = tc.slope_length_m;
      break;
    case Terrain::Type::kStairs:
      t.stairs_x_m = tc.stairs_x_m;
      t.riser_m = tc.riser_m;
      t.tread_m = tc.tread_m;
      t.stairs_count = tc.stairs_count;
      break;
    case Terrain::Type::kHeightField: make_height_field(tc, seed, t); break;
  }
  return t;
}

double slope_rise_m(const Terrain& t) { return t.slope_length_m * std::tan(t.slope_angle_deg * kDegToRad); }

double terrain_height(const Terrain& terrain, double x_m, double y_m) {
  const Terrain& t = terrain;
  switch (t.type) {
    case Terrain::Type::kFlat: return 0.0;
    case Terrain::Type::kStep: return x_m >= t.step_x_m ? t.step_height_m : 0.0;
    case Terrain::Type::kSlope: {
      const double along_m = std::clamp(x_m - t.slope_x_m, 0.0, t.slope_length_m);
      return along_m * std::tan(t.slope_angle_deg * kDegToRad);
    }
    case Terrain::Type::kStairs: {
      if (x_m < t.stairs_x_m) return 0.0;
      const double k = std::min<double>(t.stairs_count, std::floor((x_m - t.stairs_x_m) / t.tread_m) + 1.0);
      return k * t.riser_m;
    }
    case Terrain::Type::kHeightField: {
      // Bilinear in the grid, as Bullet triangulates it closely enough for logging. Outside
      // the grid the border's height is held, which is z = 0 all round (make_height_field),
      // the height of physics' flat ground beyond the patch.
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
