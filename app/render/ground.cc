// The ground as a mesh sampled from sim::terrain_height: flat tiles, sampled
// tiles, and vertical faces where the height jumps.
#include "app/render/ground.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>

#include "app/render/gl.h"

namespace quadsim::render {
namespace {

constexpr double kTile_m = 0.5;         // checker square
constexpr int kTilesHalf = 40;          // tiles each side of the patch centre (20 m)
constexpr int kCellsPerTile = 5;        // samples 10 cm apart on uneven tiles
// Uneven tiles farther than this many tiles from the centre (6 m, the fog
// starts at 8 m) are a fan from the tile centre to its corners, unless a face
// crosses the border; on a side shared with a full mesh the fan takes every
// border sample, so that no cracks open between them.
constexpr int kFullMeshTiles = 12;
constexpr int kTilesPerSide = 2 * kTilesHalf;
constexpr double kCell_m = kTile_m / kCellsPerTile;
// Along a cell edge, a height change above this is looked at for a jump...
constexpr double kMinJump_m = 0.002;
// ...by this many bisections (10 cm / 2^24: the face placed to 6 nm); a jump
// keeps at least half of kMinJump_m over that width, a slope does not.
constexpr int kBisections = 24;
// Normals from neighbours steeper than this (45 deg) ignore them: across a face.
constexpr double kMaxNormalSlope = 1.0;
const Rgba kTileLight(0.80, 0.80, 0.78, 1.0);
const Rgba kTileDark(0.62, 0.64, 0.66, 1.0);
const Rgba kFace(0.45, 0.38, 0.31, 1.0);  // darker than any tread, so a 5 cm riser shows
// Relief: ground above z = 0 turns towards sand, below it towards slate, fully
// (kMaxReliefTint of the way) at kReliefFullTint_m; z = 0 keeps the plain
// checker. The light alone barely tells a few centimetres of bumps apart.
constexpr double kReliefFullTint_m = 0.05;
constexpr double kMaxReliefTint = 0.6;
const Rgba kReliefHigh(0.93, 0.80, 0.55, 1.0);
const Rgba kReliefLow(0.30, 0.40, 0.55, 1.0);

// Beyond the tint's range levels still differ: height bands kBand_m high, centred
// on multiples of it (z = 0 in band 0), alternate between plain and kBandShade darker,
// so that stairs alternate tread by tread and a slope shows stripes across it.
constexpr double kBand_m = 0.05;
constexpr double kBandShade = 0.12;
// Sloped ground is hill-shaded: lighter where it faces kHillLight (a horizontal
// direction, towards the light), darker where it faces away, by up to kHillShade at a
// slope of kFullShadeSlope (tan 11 deg) and beyond. The scene's light alone barely
// tells a 10 degree incline, or 3 cm bumps, from level ground.
constexpr double kHillShade = 0.35;
constexpr double kFullShadeSlope = 0.2;
const Vec3 kHillLight = Vec3(-1.0, -0.5, 0.0).normalized();

// The checker colour at height z_m, where the ground's normal is n, tinted by the relief.
Rgba relief(const Rgba& rgba, double z_m, const Vec3& n = Vec3::UnitZ()) {
  const double s = std::clamp(z_m / kReliefFullTint_m, -1.0, 1.0);
  const Rgba& towards = s > 0.0 ? kReliefHigh : kReliefLow;
  Rgba out = rgba + kMaxReliefTint * std::abs(s) * (towards - rgba);
  const long band = std::lround(z_m / kBand_m);
  // The slope along kHillLight: > 0 where the ground faces the light.
  const double facing = n.z() > 0.0 ? n.head<2>().dot(kHillLight.head<2>()) / n.z() : 0.0;
  const double shade = (band % 2 != 0 ? kBandShade : 0.0) - kHillShade * std::clamp(facing / kFullShadeSlope, -1.0, 1.0);
  for (int i = 0; i < 3; ++i) out[i] = std::clamp(out[i] * (1.0 - shade), 0.0, 1.0);
  return out;
}

struct Vertex {
  Vec3 p;  // tile-patch frame: world shifted by (shift_x_m, shift_y_m, 0)
  Vec3 n;
  Rgba rgba;
};

// One stencil value's polygons: quads (flat tiles) and triangles.
struct Batch {
  std::vector<Vertex> quads;
  std::vector<Vertex> triangles;
};

// Where the height jumps along an edge: the point, and the height on each side.
struct Crossing {
  Vec3 p_from;  // at the point, the height from the edge's start side
  Vec3 p_to;
};

class MeshBuilder {
 public:
  MeshBuilder(const sim::Terrain& terrain, double shift_x_m, double shift_y_m)
      : terrain_(terrain), sx_(shift_x_m), sy_(shift_y_m) {}

  // Every tile of the patch: sampled and classified first, so that a fan
  // knows which neighbours are full meshes.
  void add_tiles() {
    std::vector<Tile> tiles(static_cast<std::size_t>(kTilesPerSide) * kTilesPerSide);
    auto at = [&](int i, int j) -> Tile* {
      if (i < -kTilesHalf || i >= kTilesHalf || j < -kTilesHalf || j >= kTilesHalf) return nullptr;
      return &tiles[static_cast<std::size_t>(i + kTilesHalf) * kTilesPerSide + (j + kTilesHalf)];
    };
    for (int i = -kTilesHalf; i < kTilesHalf; ++i)
      for (int j = -kTilesHalf; j < kTilesHalf; ++j) *at(i, j) = sample_tile(i, j);
    for (int i = -kTilesHalf; i < kTilesHalf; ++i)
      for (int j = -kTilesHalf; j < kTilesHalf; ++j) {
        const Tile& tile = *at(i, j);
        const Rgba& rgba = ((i + j) & 1) ? kTileDark : kTileLight;
        const double x0 = i * kTile_m, y0 = j * kTile_m;
        switch (tile.kind) {
          case Tile::Kind::kFlat: {
            // One quad, as the plain checker always was.
            Batch& batch = batches_[level_of(tile.h[0][0])];
            for (auto [dx, dy] : std::array<std::pair<double, double>, 4>{{{0, 0}, {kTile_m, 0}, {kTile_m, kTile_m}, {0, kTile_m}}})
              batch.quads.push_back({Vec3(x0 + dx, y0 + dy, tile.h[0][0]), Vec3::UnitZ(), relief(rgba, tile.h[0][0])});
            break;
          }
          case Tile::Kind::kMesh:
            for (int a = 0; a < kCellsPerTile; ++a)
              for (int b = 0; b < kCellsPerTile; ++b) add_cell(x0 + a * kCell_m, y0 + b * kCell_m, rgba);
            break;
          case Tile::Kind::kFan: {
            // Sides in border order: bottom, right, top, left.
            std::array<bool, 4> fine_side;
            const std::array<std::pair<int, int>, 4> neighbour = {{{i, j - 1}, {i + 1, j}, {i, j + 1}, {i - 1, j}}};
            for (int k = 0; k < 4; ++k) {
              const Tile* n = at(neighbour[k].first, neighbour[k].second);
              fine_side[k] = n != nullptr && n->kind == Tile::Kind::kMesh;
            }
            add_fan(x0, y0, tile.h, fine_side, rgba);
            break;
          }
        }
      }
  }

  std::map<int, Batch>& batches() { return batches_; }
  const std::vector<double>& levels() const { return levels_; }
  bool sloped() const { return sloped_; }

 private:
  double height(double x, double y) const { return sim::terrain_height(terrain_, x + sx_, y + sy_); }

  // The stencil of a horizontal polygon at height z.
  int level_of(double z) {
    for (int k = 0; k < static_cast<int>(levels_.size()); ++k)
      if (levels_[k] == z) return level_stencil(k);
    if (static_cast<int>(levels_.size()) == kMaxLevels) {
      sloped_ = true;
      return kStencilSloped;
    }
    levels_.push_back(z);
    return level_stencil(static_cast<int>(levels_.size()) - 1);
  }

  Vec3 point(double x, double y) const { return Vec3(x, y, height(x, y)); }

  // Central differences, leaving out a neighbour across a face.
  Vec3 normal(const Vec3& p) const {
    auto slope = [&](const Vec3& step) {
      double sum = 0.0;
      int n = 0;
      for (double sign : {1.0, -1.0}) {
        const double dz = sign * (height(p.x() + sign * step.x(), p.y() + sign * step.y()) - p.z());
        if (std::abs(dz) <= kMaxNormalSlope * kCell_m) {
          sum += dz / kCell_m;
          ++n;
        }
      }
      return n > 0 ? sum / n : 0.0;
    };
    return Vec3(-slope(Vec3(kCell_m, 0, 0)), -slope(Vec3(0, kCell_m, 0)), 1.0).normalized();
  }

  std::optional<Crossing> crossing(const Vec3& from, const Vec3& to) const {
    if (std::abs(to.z() - from.z()) <= kMinJump_m) return std::nullopt;
    Vec3 a = from, b = to;
    for (int k = 0; k < kBisections; ++k) {
      const Vec3 m = point((a.x() + b.x()) / 2.0, (a.y() + b.y()) / 2.0);
      // Keep the half with the larger change: the jump, if there is one.
      if (std::abs(m.z() - a.z()) >= std::abs(b.z() - m.z())) b = m; else a = m;
    }
    if (std::abs(b.z() - a.z()) < kMinJump_m / 2.0) return std::nullopt;
    const double x = (a.x() + b.x()) / 2.0, y = (a.y() + b.y()) / 2.0;
    return Crossing{Vec3(x, y, a.z()), Vec3(x, y, b.z())};
  }

  void add_polygon(const std::vector<Vec3>& ps, const std::vector<Vec3>& ns, const Rgba& rgba) {
    bool horizontal = true;
    for (const Vec3& p : ps) horizontal = horizontal && p.z() == ps[0].z();
    const int stencil = horizontal ? level_of(ps[0].z()) : kStencilSloped;
    sloped_ = sloped_ || !horizontal;
    Batch& batch = batches_[stencil];
    for (std::size_t k = 1; k + 1 < ps.size(); ++k)
      for (std::size_t v : {std::size_t{0}, k, k + 1})
        batch.triangles.push_back({ps[v], horizontal ? Vec3::UnitZ() : ns[v], relief(rgba, ps[v].z(), horizontal ? Vec3::UnitZ() : ns[v])});
  }

  using Samples = std::array<std::array<double, kCellsPerTile + 1>, kCellsPerTile + 1>;  // [x][y]
  struct Tile {
    enum class Kind { kFlat, kMesh, kFan };
    Kind kind = Kind::kFlat;
    Samples h{};
  };

  Tile sample_tile(int i, int j) const {
    Tile tile;
    const double x0 = i * kTile_m, y0 = j * kTile_m;
    bool flat = true;
    for (int a = 0; a <= kCellsPerTile; ++a)
      for (int b = 0; b <= kCellsPerTile; ++b) {
        tile.h[a][b] = height(x0 + a * kCell_m, y0 + b * kCell_m);
        flat = flat && tile.h[a][b] == tile.h[0][0];
      }
    if (flat) return tile;
    tile.kind = std::max(std::abs(i + 0.5), std::abs(j + 0.5)) < kFullMeshTiles || border_has_face(x0, y0, tile.h)
                    ? Tile::Kind::kMesh
                    : Tile::Kind::kFan;
    return tile;
  }

  // The tile's border samples, counter-clockwise from (x0, y0): on each side
  // (bottom, right, top, left) every sample where fine_side, else the corner only.
  static std::vector<Vec3> border(double x0, double y0, const Samples& h, const std::array<bool, 4>& fine_side) {
    std::vector<Vec3> ps;
    const int n = kCellsPerTile;
    auto side = [&](int k, auto&& sample) {
      for (int s = 0; s < n; s += fine_side[k] ? 1 : n) ps.push_back(sample(s));
    };
    side(0, [&](int s) { return Vec3(x0 + s * kCell_m, y0, h[s][0]); });
    side(1, [&](int s) { return Vec3(x0 + kTile_m, y0 + s * kCell_m, h[n][s]); });
    side(2, [&](int s) { return Vec3(x0 + (n - s) * kCell_m, y0 + kTile_m, h[n - s][n]); });
    side(3, [&](int s) { return Vec3(x0, y0 + (n - s) * kCell_m, h[0][n - s]); });
    return ps;
  }

  bool border_has_face(double x0, double y0, const Samples& h) const {
    const std::vector<Vec3> ps = border(x0, y0, h, {true, true, true, true});
    for (std::size_t k = 0; k < ps.size(); ++k)
      if (crossing(ps[k], ps[(k + 1) % ps.size()])) return true;
    return false;
  }

  // The tile as triangles from its centre to its border samples.
  void add_fan(double x0, double y0, const Samples& h, const std::array<bool, 4>& fine_side, const Rgba& rgba) {
    const std::vector<Vec3> border = MeshBuilder::border(x0, y0, h, fine_side);
    const Vec3 centre = point(x0 + kTile_m / 2.0, y0 + kTile_m / 2.0);
    const Vec3 n_centre = normal(centre);
    std::vector<Vec3> n(border.size());
    for (std::size_t k = 0; k < border.size(); ++k) n[k] = normal(border[k]);
    for (std::size_t k = 0; k < border.size(); ++k) {
      const std::size_t next = (k + 1) % border.size();
      add_polygon({centre, border[k], border[next]}, {n_centre, n[k], n[next]}, rgba);
    }
  }

  void add_cell(double x0, double y0, const Rgba& rgba) {
    const std::array<Vec3, 4> corner = {point(x0, y0), point(x0 + kCell_m, y0), point(x0 + kCell_m, y0 + kCell_m),
                                        point(x0, y0 + kCell_m)};
    std::array<std::optional<Crossing>, 4> cut;  // edge e from corner e to corner e + 1
    int cuts = 0;
    for (int e = 0; e < 4; ++e) cuts += (cut[e] = crossing(corner[e], corner[(e + 1) % 4])).has_value();
    if (cuts != 2) {
      // No jump (or a corner of one, drawn as a slope): two triangles.
      std::array<Vec3, 4> n;
      for (int k = 0; k < 4; ++k) n[k] = normal(corner[k]);
      add_polygon({corner[0], corner[1], corner[2]}, {n[0], n[1], n[2]}, rgba);
      add_polygon({corner[0], corner[2], corner[3]}, {n[0], n[2], n[3]}, rgba);
      return;
    }
    int e1 = 0;
    while (!cut[e1]) ++e1;
    int e2 = e1 + 1;
    while (!cut[e2]) ++e2;
    // The two sides of the jump, each a convex polygon flat-shaded by its own normal.
    auto side = [&](int from_edge, int to_edge) {
      std::vector<Vec3> ps = {cut[from_edge]->p_to};
      for (int c = (from_edge + 1) % 4; c != (to_edge + 1) % 4; c = (c + 1) % 4) ps.push_back(corner[c]);
      ps.push_back(cut[to_edge]->p_from);
      return ps;
    };
    const std::vector<Vec3> side_a = side(e1, e2), side_b = side(e2, e1);
    for (const auto* ps : {&side_a, &side_b}) {
      const Vec3 n = face_normal(*ps);
      add_polygon(*ps, std::vector<Vec3>(ps->size(), n), rgba);
    }
    // The vertical face between them, facing the lower side.
    const Vec3 a1 = cut[e1]->p_to, a2 = cut[e2]->p_from;  // side a's edge of it
    const Vec3 b1 = cut[e1]->p_from, b2 = cut[e2]->p_to;  // side b's
    const Vec3 along = a2 - a1;
    Vec3 n = Vec3(along.y(), -along.x(), 0.0).normalized();
    const bool a_lower = a1.z() + a2.z() < b1.z() + b2.z();
    if ((n.dot(side_a[1] - a1) > 0.0) != a_lower) n = -n;
    Batch& faces = batches_[0];
    for (const Vec3& p : {a1, a2, b2, a1, b2, b1}) faces.triangles.push_back({p, n, kFace});
  }

  static Vec3 face_normal(const std::vector<Vec3>& ps) {
    Vec3 n = (ps[1] - ps[0]).cross(ps[2] - ps[0]);
    if (n.z() < 0.0) n = -n;
    return n.norm() > 0.0 ? n.normalized() : Vec3::UnitZ();
  }

  const sim::Terrain& terrain_;
  double sx_, sy_;
  std::map<int, Batch> batches_;  // by stencil value
  std::vector<double> levels_;
  bool sloped_ = false;
};

void emit(GLenum mode, const std::vector<Vertex>& vertices) {
  if (vertices.empty()) return;
  glBegin(mode);
  for (const Vertex& v : vertices) {
    gl::color(v.rgba);
    glNormal3d(v.n.x(), v.n.y(), v.n.z());
    glVertex3d(v.p.x(), v.p.y(), v.p.z());
  }
  glEnd();
}

void build(const sim::Terrain& terrain, GroundMesh& mesh) {
  MeshBuilder builder(terrain, mesh.shift_x_m, mesh.shift_y_m);
  builder.add_tiles();
  if (mesh.list != 0) glDeleteLists(mesh.list, 1);
  mesh.list = gl::compile([&] {
    for (auto& [stencil, batch] : builder.batches()) {
      glStencilFunc(GL_ALWAYS, stencil, 0xff);
      emit(GL_QUADS, batch.quads);
      emit(GL_TRIANGLES, batch.triangles);
    }
  });
  mesh.level_heights_m = builder.levels();
  mesh.sloped = builder.sloped();
}

}  // namespace

void draw_ground(const sim::Terrain& terrain, GroundMesh& mesh, const Vec3& centre_W) {
  // Shift by whole double tiles so the checker stays put in the world.
  const double period = 2.0 * kTile_m;
  const double sx = period * std::round(centre_W.x() / period);
  const double sy = period * std::round(centre_W.y() / period);
  if (mesh.list == 0 || sx != mesh.shift_x_m || sy != mesh.shift_y_m) {
    mesh.shift_x_m = sx;
    mesh.shift_y_m = sy;
    build(terrain, mesh);
  }
  glEnable(GL_STENCIL_TEST);
  glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
  glPushMatrix();
  glTranslated(sx, sy, 0.0);
  glCallList(mesh.list);
  glPopMatrix();
  glStencilFunc(GL_ALWAYS, 0, 0xff);
  glDisable(GL_STENCIL_TEST);
}

}  // namespace quadsim::render
