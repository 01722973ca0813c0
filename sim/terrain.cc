#include "sim/terrain.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>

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

// A length for a message, to 6 significant digits.
std::string text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// 0 below 0, 1 above 1, smoothstep between: continuous with its first derivative.
double smoothstep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

// The height field's grid heights (see terrain.h for the generator).
std::vector<double> height_field(const Terrain& t, unsigned seed) {
  const int n = t.grid_points();
  const std::vector<double> kernel = gaussian_kernel(t.wavelength_m / (2.0 * M_PI) / t.spacing_m);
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
  std::vector<double> heights(static_cast<std::size_t>(n) * n, 0.0);
  const double centre = (n - 1) / 2.0;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      double sum = 0.0;
      for (int k = 0; k < static_cast<int>(kernel.size()); ++k) sum += kernel[k] * along_x[static_cast<std::size_t>(r + k) * n + c];
      // Blend into the flat start disc over the ramp, and into the flat ground beyond the
      // patch over the same ramp inside its border, so that the border is at z = 0 all round.
      const double radius_m = std::hypot((c - centre) * t.spacing_m, (r - centre) * t.spacing_m);
      const double edge_m = std::min({c, r, n - 1 - c, n - 1 - r}) * t.spacing_m;
      const double weight = t.ramp_m > 0.0 ? smoothstep((radius_m - t.flat_radius_m) / t.ramp_m) * smoothstep(edge_m / t.ramp_m)
                                           : (radius_m < t.flat_radius_m || edge_m <= 0.0 ? 0.0 : 1.0);
      heights[static_cast<std::size_t>(r) * n + c] = weight * sum;
    }
  // Peak to valley is the amplitude, exactly; z = 0 (the disc) lies between.
  const auto [lo, hi] = std::minmax_element(heights.begin(), heights.end());
  const double range = *hi - *lo;
  const double scale = range > 0.0 ? t.amplitude_m / range : 0.0;
  for (double& h : heights) h *= scale;
  return heights;
}

}  // namespace

int Terrain::grid_points() const { return static_cast<int>(std::lround(size_m / spacing_m)) + 1; }

std::optional<config::Problem> Terrain::check() const {
  if (type != Type::kHeightField || !(amplitude_m > 0.0)) return std::nullopt;
  // The grid points off the border (weight 0 there) farthest from the start: next to a corner.
  const int n = grid_points();
  const double off_centre_m = (1.0 - (n - 1) / 2.0) * spacing_m;  // grid point (1, 1), as height_field places it
  const double reach_m = n >= 3 ? std::hypot(off_centre_m, off_centre_m) : 0.0;
  // height_field's weight is 0 within flat_radius_m (and at it, with a ramp).
  const bool free_to_rise = n >= 3 && (ramp_m > 0.0 ? reach_m > flat_radius_m : reach_m >= flat_radius_m);
  if (free_to_rise) return std::nullopt;
  return config::Problem{
      "flat_radius_m", "value " + text(flat_radius_m) + " m leaves the height field flat: its grid points off the border (size_m " +
                           text(size_m) + ", spacing_m " + text(spacing_m) + ") lie at most " +
                           text(reach_m) + " m from the start, inside the flat disc, so amplitude_m " +
                           text(amplitude_m) + " cannot show; expected flat_radius_m below " +
                           text(reach_m) + " m or a larger size_m"};
}

Terrain build_terrain(Terrain terrain, unsigned seed) {
  terrain.heights_m.clear();
  if (terrain.type == Terrain::Type::kHeightField) terrain.heights_m = height_field(terrain, seed);
  return terrain;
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
      const int n = t.grid_points();
      if (n < 2 || t.heights_m.size() != static_cast<std::size_t>(n) * n)
        throw std::logic_error("sim::terrain_height: a height field not built (sim::build_terrain), or under 2 grid points a side");
      const double gx = x_m / t.spacing_m + (n - 1) / 2.0;
      const double gy = y_m / t.spacing_m + (n - 1) / 2.0;
      const int ix = std::clamp(static_cast<int>(std::floor(gx)), 0, n - 2);
      const int iy = std::clamp(static_cast<int>(std::floor(gy)), 0, n - 2);
      const double fx = std::clamp(gx - ix, 0.0, 1.0);
      const double fy = std::clamp(gy - iy, 0.0, 1.0);
      auto h = [&](int r, int c) { return t.heights_m[static_cast<std::size_t>(r) * n + c]; };
      return (1 - fy) * ((1 - fx) * h(iy, ix) + fx * h(iy, ix + 1)) + fy * ((1 - fx) * h(iy + 1, ix) + fx * h(iy + 1, ix + 1));
    }
  }
  return 0.0;
}

}  // namespace quadsim::sim
