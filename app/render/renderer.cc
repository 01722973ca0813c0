#include "app/render/renderer.h"

#include <GL/osmesa.h>

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>

namespace quadsim::render {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;
constexpr int kDepthBits = 24;
constexpr int kStencilBits = 8;
constexpr int kRoundSegments = 24;       // around cylinders, cones, discs
constexpr int kSphereStacks = 12;
constexpr double kNear_m = 0.03;
constexpr double kFar_m = 80.0;
constexpr double kTile_m = 0.5;          // checker square
constexpr int kTilesHalf = 40;           // tiles each side of the patch centre (20 m)
constexpr double kFogStart_m = 8.0;
constexpr double kFogEnd_m = 22.0;
constexpr double kMarkerLift_m = 0.002;  // above the ground, against z-fighting
constexpr double kShadowAlpha = 0.45;
// Stencil values of the ground planes that take shadows (a shadowed pixel is one more).
constexpr GLint kStencilLowerGround = 1;
constexpr GLint kStencilUpperGround = 4;
constexpr double kArrowShaftRadius_m = 0.008;
constexpr double kArrowHeadRadius_m = 0.02;
constexpr double kArrowHeadLength_m = 0.045;
constexpr int kReferenceHeightPx = 240;  // text scale 1 per this many image rows
constexpr int kMaxSupersample = 4;
constexpr int kFigureSupersample = 3;
const Vec3 kSunDirection_W = Vec3(0.55, 0.3, 1.0).normalized();  // towards the sun
const Rgba kSkyTop(0.50, 0.66, 0.86, 1.0);
const Rgba kSkyHorizon(0.86, 0.90, 0.95, 1.0);
const Rgba kTileLight(0.80, 0.80, 0.78, 1.0);
const Rgba kTileDark(0.62, 0.64, 0.66, 1.0);
const Rgba kStepSide(0.55, 0.50, 0.45, 1.0);

void color(const Rgba& c) { glColor4d(c[0], c[1], c[2], c[3]); }

// Box filter: each factor x factor block of the RGBA source becomes one pixel
// of out (whose size gives the target), rounded to nearest.
void downsample(const std::vector<unsigned char>& source, int source_width, int factor, Image& out) {
  const int samples = factor * factor;
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      int sum[4] = {0, 0, 0, 0};
      for (int dy = 0; dy < factor; ++dy) {
        const unsigned char* row =
            source.data() + (static_cast<std::size_t>(y * factor + dy) * source_width + x * factor) * 4;
        for (int dx = 0; dx < factor * 4; ++dx) sum[dx % 4] += row[dx];
      }
      std::uint8_t* px = out.rgba.data() + (static_cast<std::size_t>(y) * out.width + x) * 4;
      for (int c = 0; c < 4; ++c) px[c] = static_cast<std::uint8_t>((sum[c] + samples / 2) / samples);
    }
  }
}

// Column-major 4x4 for glLoadMatrixd / glMultMatrixd.
std::array<double, 16> gl_matrix(const Eigen::Matrix4d& m) {
  std::array<double, 16> a{};
  Eigen::Map<Eigen::Matrix4d>(a.data()) = m;
  return a;
}
void mult(const Eigen::Matrix4d& m) { glMultMatrixd(gl_matrix(m).data()); }
void mult(const Eigen::Isometry3d& T) { mult(T.matrix()); }

Eigen::Matrix4d perspective(double fov_deg, double aspect) {
  const double f = 1.0 / std::tan(fov_deg * kDegToRad / 2.0);
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = f / aspect;
  p(1, 1) = f;
  p(2, 2) = (kFar_m + kNear_m) / (kNear_m - kFar_m);
  p(2, 3) = 2.0 * kFar_m * kNear_m / (kNear_m - kFar_m);
  p(3, 2) = -1.0;
  return p;
}

Eigen::Matrix4d look_at(const Vec3& eye, const Vec3& target) {
  const Vec3 f = (target - eye).normalized();
  Vec3 s = f.cross(Vec3::UnitZ());
  if (s.norm() < 1e-9) s = Vec3::UnitX();
  s.normalize();
  const Vec3 u = s.cross(f);
  Eigen::Matrix4d v = Eigen::Matrix4d::Identity();
  v.block<1, 3>(0, 0) = s.transpose();
  v.block<1, 3>(1, 0) = u.transpose();
  v.block<1, 3>(2, 0) = -f.transpose();
  v(0, 3) = -s.dot(eye);
  v(1, 3) = -u.dot(eye);
  v(2, 3) = f.dot(eye);
  return v;
}

// Projects along the sun direction onto the plane z = h.
Eigen::Matrix4d shadow_matrix(double h) {
  const Vec3& L = kSunDirection_W;
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 2) = -L.x() / L.z();
  m(0, 3) = L.x() * h / L.z();
  m(1, 2) = -L.y() / L.z();
  m(1, 3) = L.y() * h / L.z();
  m(2, 2) = 0.0;
  m(2, 3) = h;
  return m;
}

// Rotation taking +z onto the unit vector d.
Eigen::Matrix3d z_onto(const Vec3& d) {
  return Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), d).toRotationMatrix();
}

// ---- unit primitives, each compiled once into a display list ----
void emit_cylinder() {  // radius 1, z in [-0.5, 0.5]
  glBegin(GL_QUAD_STRIP);
  for (int i = 0; i <= kRoundSegments; ++i) {
    const double a = 2.0 * kPi * i / kRoundSegments;
    glNormal3d(std::cos(a), std::sin(a), 0.0);
    glVertex3d(std::cos(a), std::sin(a), 0.5);
    glVertex3d(std::cos(a), std::sin(a), -0.5);
  }
  glEnd();
  for (double z : {0.5, -0.5}) {
    glBegin(GL_TRIANGLE_FAN);
    glNormal3d(0, 0, z > 0 ? 1 : -1);
    glVertex3d(0, 0, z);
    for (int i = 0; i <= kRoundSegments; ++i) {
      const double a = (z > 0 ? 1 : -1) * 2.0 * kPi * i / kRoundSegments;
      glVertex3d(std::cos(a), std::sin(a), z);
    }
    glEnd();
  }
}

void emit_sphere() {  // radius 1
  for (int i = 0; i < kSphereStacks; ++i) {
    const double p0 = kPi * (-0.5 + double(i) / kSphereStacks);
    const double p1 = kPi * (-0.5 + double(i + 1) / kSphereStacks);
    glBegin(GL_QUAD_STRIP);
    for (int j = 0; j <= kRoundSegments; ++j) {
      const double a = 2.0 * kPi * j / kRoundSegments;
      for (double p : {p1, p0}) {
        const Vec3 n(std::cos(p) * std::cos(a), std::cos(p) * std::sin(a), std::sin(p));
        glNormal3d(n.x(), n.y(), n.z());
        glVertex3d(n.x(), n.y(), n.z());
      }
    }
    glEnd();
  }
}

void emit_cube() {  // side 1, centred
  static const double n[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  glBegin(GL_QUADS);
  for (const auto& f : n) {
    const Vec3 N(f[0], f[1], f[2]);
    const Vec3 a = (std::abs(N.z()) > 0.5 ? Vec3::UnitX() : Vec3::UnitZ());
    const Vec3 b = N.cross(a);
    glNormal3d(N.x(), N.y(), N.z());
    for (const auto& [sa, sb] : std::array<std::pair<double, double>, 4>{{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}}) {
      const Vec3 p = 0.5 * (N + sa * a + sb * b);
      glVertex3d(p.x(), p.y(), p.z());
    }
  }
  glEnd();
}

void emit_cone() {  // base radius 1 at z = 0, apex at z = 1
  const double slope = 1.0 / std::sqrt(2.0);
  glBegin(GL_TRIANGLES);
  for (int i = 0; i < kRoundSegments; ++i) {
    const double a0 = 2.0 * kPi * i / kRoundSegments;
    const double a1 = 2.0 * kPi * (i + 1) / kRoundSegments;
    const double am = (a0 + a1) / 2.0;
    glNormal3d(slope * std::cos(am), slope * std::sin(am), slope);
    glVertex3d(0, 0, 1);
    glNormal3d(slope * std::cos(a0), slope * std::sin(a0), slope);
    glVertex3d(std::cos(a0), std::sin(a0), 0);
    glNormal3d(slope * std::cos(a1), slope * std::sin(a1), slope);
    glVertex3d(std::cos(a1), std::sin(a1), 0);
  }
  glEnd();
  glBegin(GL_TRIANGLE_FAN);
  glNormal3d(0, 0, -1);
  glVertex3d(0, 0, 0);
  for (int i = kRoundSegments; i >= 0; --i) {
    const double a = 2.0 * kPi * i / kRoundSegments;
    glVertex3d(std::cos(a), std::sin(a), 0);
  }
  glEnd();
}

void emit_annulus(double inner) {  // outer radius 1 at z = 0, facing +z
  glNormal3d(0, 0, 1);
  glBegin(GL_QUAD_STRIP);
  for (int i = 0; i <= kRoundSegments; ++i) {
    const double a = 2.0 * kPi * i / kRoundSegments;
    glVertex3d(std::cos(a), std::sin(a), 0);
    glVertex3d(inner * std::cos(a), inner * std::sin(a), 0);
  }
  glEnd();
}

template <typename F>
GLuint compile(F&& emit) {
  const GLuint list = glGenLists(1);
  glNewList(list, GL_COMPILE);
  emit();
  glEndList();
  return list;
}

// One material's triangles of a mesh file, in the file's frame.
struct SubMesh {
  std::vector<float> positions;  // xyz per vertex, 3 vertices per triangle
  std::vector<float> normals;
  Rgba rgba = Rgba::Ones();
};

std::vector<SubMesh> load_mesh(const std::filesystem::path& file) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      file.string(), aiProcess_Triangulate | aiProcess_GenSmoothNormals | aiProcess_PreTransformVertices |
                         aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mNumMeshes == 0)
    throw RenderError("cannot read mesh '" + file.string() + "': " + importer.GetErrorString());
  std::map<unsigned, SubMesh> by_material;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || !mesh->HasNormals()) continue;
    SubMesh& sub = by_material[mesh->mMaterialIndex];
    const aiMaterial* material = scene->mMaterials[mesh->mMaterialIndex];
    aiColor4D diffuse(1, 1, 1, 1);
    // A file without materials gets assimp's default one: then the URDF colour alone counts.
    if (material->GetName() != aiString(AI_DEFAULT_MATERIAL_NAME) &&
        material->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS)
      sub.rgba = Rgba(diffuse.r, diffuse.g, diffuse.b, 1.0);
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (unsigned k = 0; k < 3; ++k) {
        const aiVector3D& p = mesh->mVertices[face.mIndices[k]];
        const aiVector3D& n = mesh->mNormals[face.mIndices[k]];
        sub.positions.insert(sub.positions.end(), {p.x, p.y, p.z});
        sub.normals.insert(sub.normals.end(), {n.x, n.y, n.z});
      }
    }
  }
  std::vector<SubMesh> out;
  for (auto& [index, sub] : by_material)
    if (!sub.positions.empty()) out.push_back(std::move(sub));
  if (out.empty()) throw RenderError("mesh '" + file.string() + "' has no triangles");
  return out;
}

GLuint compile_submesh(const SubMesh& sub) {
  return compile([&] {
    glBegin(GL_TRIANGLES);
    for (std::size_t i = 0; i < sub.positions.size(); i += 3) {
      glNormal3fv(&sub.normals[i]);
      glVertex3fv(&sub.positions[i]);
    }
    glEnd();
  });
}

}  // namespace

std::optional<Eigen::Vector2d> project(const Camera& camera, int width_px, int height_px, const Vec3& p_W) {
  const Eigen::Vector4d clip = perspective(camera.fov_deg, double(width_px) / height_px) *
                               look_at(camera.eye_W, camera.target_W) * p_W.homogeneous();
  if (clip.w() <= 0.0) return std::nullopt;
  const double x_ndc = clip.x() / clip.w();
  const double y_ndc = clip.y() / clip.w();
  return Eigen::Vector2d((x_ndc + 1.0) / 2.0 * width_px, (1.0 - y_ndc) / 2.0 * height_px);
}

Camera resolve_camera(const CameraConfig& c, double time_s, const Vec3& p_base_W) {
  Camera cam;
  cam.fov_deg = c.fov_deg;
  if (c.mode == "fixed") {
    cam.eye_W = c.position_m;
    cam.target_W = c.target_m;
    return cam;
  }
  const double azimuth = (c.azimuth_deg + (c.mode == "orbit" ? c.orbit_rate_deg_per_s * time_s : 0.0)) * kDegToRad;
  const double elevation = c.elevation_deg * kDegToRad;
  cam.target_W = Vec3(p_base_W.x(), p_base_W.y(), 0.0) + c.target_offset_m;
  cam.eye_W = cam.target_W + c.distance_m * Vec3(std::cos(elevation) * std::cos(azimuth),
                                                 std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  return cam;
}

struct SceneRenderer::Impl {
  // One draw call of a link's visual: a display list in the shape frame, scaled.
  struct Part {
    int link = 0;
    Eigen::Isometry3d T_LS = Eigen::Isometry3d::Identity();
    Vec3 scale = Vec3::Ones();
    GLuint list = 0;
    Rgba rgba = Rgba::Ones();
  };

  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;  // render_width() x render_height()
  int width = 0;                      // of the output image
  int height = 0;
  int render_width() const { return width * options.supersample; }
  int render_height() const { return height * options.supersample; }
  SceneOptions options;
  std::vector<Part> parts;
  GLuint cube = 0, sphere = 0, cylinder = 0, cone = 0, disc = 0, ring = 0, ground_patch = 0, terrain = 0;

  void make_current() {
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, render_width(), render_height()))
      throw RenderError("OSMesaMakeCurrent failed");
    OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 of the buffer is the top of the image
  }

  void build_robot(const RobotDescription& robot) {
    std::map<std::filesystem::path, std::vector<std::pair<GLuint, Rgba>>> meshes;
    for (int l = 0; l < static_cast<int>(robot.links.size()); ++l) {
      for (const Shape& s : robot.links[l].visuals) {
        Part p;
        p.link = l;
        p.T_LS = s.T_LS;
        p.rgba = s.rgba;
        switch (s.type) {
          case Shape::Type::kBox:
            p.list = cube;
            p.scale = s.box_size;
            break;
          case Shape::Type::kCylinder:
            p.list = cylinder;
            p.scale = Vec3(s.radius, s.radius, s.length);
            break;
          case Shape::Type::kSphere:
            p.list = sphere;
            p.scale = Vec3::Constant(s.radius);
            break;
          case Shape::Type::kMesh: {
            auto it = meshes.find(s.mesh);
            if (it == meshes.end()) {
              std::vector<std::pair<GLuint, Rgba>> lists;
              for (const SubMesh& sub : load_mesh(s.mesh)) lists.emplace_back(compile_submesh(sub), sub.rgba);
              it = meshes.emplace(s.mesh, std::move(lists)).first;
            }
            p.scale = s.mesh_scale;
            for (const auto& [list, rgba] : it->second) {
              Part q = p;
              q.list = list;
              q.rgba = Rgba(s.rgba[0] * rgba[0], s.rgba[1] * rgba[1], s.rgba[2] * rgba[2], s.rgba[3]);
              parts.push_back(q);
            }
            continue;
          }
        }
        parts.push_back(p);
      }
    }
  }

  // Checker tiles on z = 0 around the origin; drawn shifted to follow the camera.
  void build_ground() {
    ground_patch = compile([] {
      glNormal3d(0, 0, 1);
      glBegin(GL_QUADS);
      for (int i = -kTilesHalf; i < kTilesHalf; ++i)
        for (int j = -kTilesHalf; j < kTilesHalf; ++j) {
          color(((i + j) & 1) ? kTileDark : kTileLight);
          const double x = i * kTile_m, y = j * kTile_m;
          glVertex3d(x, y, 0);
          glVertex3d(x + kTile_m, y, 0);
          glVertex3d(x + kTile_m, y + kTile_m, 0);
          glVertex3d(x, y + kTile_m, 0);
        }
      glEnd();
    });
    const sim::Terrain& t = options.terrain;
    if (t.type != sim::Terrain::Type::kHeightField || t.rows < 2 || t.cols < 2) return;
    // Height field: a triangle mesh through the grid points, checkered per cell.
    auto point = [&](int r, int c) {
      return Vec3((c - (t.cols - 1) / 2.0) * t.spacing_m, (r - (t.rows - 1) / 2.0) * t.spacing_m,
                  t.heights_m[static_cast<std::size_t>(r) * t.cols + c]);
    };
    auto normal = [&](int r, int c) {
      const Vec3 dx = point(r, std::min(c + 1, t.cols - 1)) - point(r, std::max(c - 1, 0));
      const Vec3 dy = point(std::min(r + 1, t.rows - 1), c) - point(std::max(r - 1, 0), c);
      return dx.cross(dy).normalized();
    };
    terrain = compile([&] {
      glBegin(GL_TRIANGLES);
      for (int r = 0; r + 1 < t.rows; ++r)
        for (int c = 0; c + 1 < t.cols; ++c) {
          const Vec3 centre = point(r, c);
          const int checker = static_cast<int>(std::floor(centre.x() / kTile_m) + std::floor(centre.y() / kTile_m));
          color((checker & 1) ? kTileDark : kTileLight);
          for (auto [dr, dc] : std::array<std::pair<int, int>, 6>{{{0, 0}, {0, 1}, {1, 1}, {0, 0}, {1, 1}, {1, 0}}}) {
            const Vec3 n = normal(r + dr, c + dc);
            const Vec3 p = point(r + dr, c + dc);
            glNormal3d(n.x(), n.y(), n.z());
            glVertex3d(p.x(), p.y(), p.z());
          }
        }
      glEnd();
    });
  }

  void setup_lights() {
    const float sun[4] = {float(kSunDirection_W.x()), float(kSunDirection_W.y()), float(kSunDirection_W.z()), 0.0f};
    const float fill_dir[4] = {-0.2f, -0.8f, 0.3f, 0.0f};
    const float sun_diffuse[4] = {0.78f, 0.76f, 0.72f, 1.0f};
    const float sun_specular[4] = {0.35f, 0.35f, 0.35f, 1.0f};
    const float fill_diffuse[4] = {0.30f, 0.31f, 0.34f, 1.0f};
    const float none[4] = {0, 0, 0, 1};
    const float ambient[4] = {0.30f, 0.30f, 0.32f, 1.0f};
    glLightfv(GL_LIGHT0, GL_POSITION, sun);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, sun_diffuse);
    glLightfv(GL_LIGHT0, GL_SPECULAR, sun_specular);
    glLightfv(GL_LIGHT1, GL_POSITION, fill_dir);
    glLightfv(GL_LIGHT1, GL_DIFFUSE, fill_diffuse);
    glLightfv(GL_LIGHT1, GL_SPECULAR, none);
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
    glEnable(GL_LIGHT0);
    glEnable(GL_LIGHT1);
  }

  void draw_sky() {
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_LIGHTING);
    glDisable(GL_FOG);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glBegin(GL_QUADS);
    color(kSkyHorizon);
    glVertex2d(-1, -1);
    glVertex2d(1, -1);
    color(kSkyTop);
    glVertex2d(1, 1);
    glVertex2d(-1, 1);
    glEnd();
    glEnable(GL_DEPTH_TEST);
  }

  // The plain ground, the step or the height field.
  void draw_ground(const Vec3& centre_W) {
    const sim::Terrain& t = options.terrain;
    // Shift by whole double tiles so the checker stays put in the world.
    const double period = 2.0 * kTile_m;
    const double sx = period * std::round(centre_W.x() / period);
    const double sy = period * std::round(centre_W.y() / period);
    const double base_z = terrain ? *std::min_element(t.heights_m.begin(), t.heights_m.end()) - 0.01 : 0.0;
    // The planes mark the stencil so that shadows land on them only.
    const bool flat_planes = t.type != sim::Terrain::Type::kHeightField;
    if (flat_planes) glEnable(GL_STENCIL_TEST);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    glStencilFunc(GL_ALWAYS, kStencilLowerGround, 0xff);
    glPushMatrix();
    glTranslated(sx, sy, base_z);
    if (t.type == sim::Terrain::Type::kStep) {
      // Lower part: x < step_x; upper: x >= step_x, raised.
      const double clip_lower[4] = {-1, 0, 0, t.step_x_m - sx};
      glClipPlane(GL_CLIP_PLANE0, clip_lower);
      glEnable(GL_CLIP_PLANE0);
      glCallList(ground_patch);
      const double clip_upper[4] = {1, 0, 0, -(t.step_x_m - sx)};
      glClipPlane(GL_CLIP_PLANE0, clip_upper);
      glTranslated(0, 0, t.step_height_m);
      glStencilFunc(GL_ALWAYS, kStencilUpperGround, 0xff);
      glCallList(ground_patch);
      glDisable(GL_CLIP_PLANE0);
    } else {
      glCallList(ground_patch);
    }
    glPopMatrix();
    glStencilFunc(GL_ALWAYS, 0, 0xff);
    if (t.type == sim::Terrain::Type::kStep) {
      const double half = kTilesHalf * kTile_m;
      color(kStepSide);
      glNormal3d(-1, 0, 0);
      glBegin(GL_QUADS);
      glVertex3d(t.step_x_m, sy - half, 0);
      glVertex3d(t.step_x_m, sy + half, 0);
      glVertex3d(t.step_x_m, sy + half, t.step_height_m);
      glVertex3d(t.step_x_m, sy - half, t.step_height_m);
      glEnd();
    }
    glDisable(GL_STENCIL_TEST);
    if (terrain) {
      // The height field takes shadows too (draw_shadows).
      glEnable(GL_STENCIL_TEST);
      glStencilFunc(GL_ALWAYS, kStencilLowerGround, 0xff);
      glCallList(terrain);
      glDisable(GL_STENCIL_TEST);
    }
  }

  // Height of the height field at (x, y), bilinear between its grid points
  // (clamped to the grid), as build_ground lays them out.
  double terrain_height(double x, double y) const {
    const sim::Terrain& t = options.terrain;
    const double c = std::clamp(x / t.spacing_m + (t.cols - 1) / 2.0, 0.0, t.cols - 1.0);
    const double r = std::clamp(y / t.spacing_m + (t.rows - 1) / 2.0, 0.0, t.rows - 1.0);
    const int c0 = std::min(static_cast<int>(c), t.cols - 2), r0 = std::min(static_cast<int>(r), t.rows - 2);
    const double fc = c - c0, fr = r - r0;
    const auto h = [&](int rr, int cc) { return t.heights_m[static_cast<std::size_t>(rr) * t.cols + cc]; };
    return (1 - fr) * ((1 - fc) * h(r0, c0) + fc * h(r0, c0 + 1)) + fr * ((1 - fc) * h(r0 + 1, c0) + fc * h(r0 + 1, c0 + 1));
  }

  void draw_robot(const std::vector<Eigen::Isometry3d>& T_WL, bool with_colour) {
    for (const Part& p : parts) {
      glPushMatrix();
      mult(T_WL[p.link] * p.T_LS);
      glScaled(p.scale.x(), p.scale.y(), p.scale.z());
      if (with_colour) color(p.rgba);
      glCallList(p.list);
      glPopMatrix();
    }
  }

  void draw_shadows(const std::vector<Eigen::Isometry3d>& T_WL) {
    const sim::Terrain& t = options.terrain;
    glDisable(GL_LIGHTING);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    // No depth test: the stencil confines shadows to their plane's visible pixels
    // (a depth-tested coplanar shadow flickers on llvmpipe), and the robot is drawn after.
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_STENCIL_TEST);
    glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);  // each pixel darkened once, however many parts overlap
    glColor4d(0.05, 0.05, 0.08, kShadowAlpha);
    auto plane = [&](double h, GLint stencil) {
      glStencilFunc(GL_EQUAL, stencil, 0xff);
      glPushMatrix();
      mult(shadow_matrix(h));
      draw_robot(T_WL, false);
      glPopMatrix();
    };
    if (t.type == sim::Terrain::Type::kHeightField && terrain != 0) {
      // Projected onto the plane at the terrain height under the base: off by
      // the local relief times the sun's slope (about 2 cm on 3 cm bumps).
      const Vec3 base_W = T_WL.front().translation();
      plane(terrain_height(base_W.x(), base_W.y()), kStencilLowerGround);
    } else if (t.type == sim::Terrain::Type::kStep) {
      const double clip_lower[4] = {-1, 0, 0, t.step_x_m};
      glClipPlane(GL_CLIP_PLANE0, clip_lower);
      glEnable(GL_CLIP_PLANE0);
      plane(0.0, kStencilLowerGround);
      const double clip_upper[4] = {1, 0, 0, -t.step_x_m};
      glClipPlane(GL_CLIP_PLANE0, clip_upper);
      plane(t.step_height_m, kStencilUpperGround);
      glDisable(GL_CLIP_PLANE0);
    } else {
      plane(0.0, kStencilLowerGround);
    }
    glDisable(GL_STENCIL_TEST);
    glEnable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glEnable(GL_LIGHTING);
  }

  void draw_marker(const Marker& m) {
    glPushMatrix();
    glTranslated(m.p_W.x(), m.p_W.y(), m.p_W.z() + (m.kind == Marker::Kind::kSphere ? 0.0 : kMarkerLift_m));
    glScaled(m.radius_m, m.radius_m, m.radius_m);
    color(m.rgba);
    glCallList(m.kind == Marker::Kind::kDisc ? disc : m.kind == Marker::Kind::kRing ? ring : sphere);
    glPopMatrix();
  }

  // A segment a-b as a cylinder of radius r.
  void draw_tube(const Vec3& a, const Vec3& b, double r) {
    const Vec3 d = b - a;
    const double len = d.norm();
    if (len < 1e-9) return;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = z_onto(d / len);
    T.translation() = (a + b) / 2.0;
    glPushMatrix();
    mult(T);
    glScaled(r, r, len);
    glCallList(cylinder);
    glPopMatrix();
  }

  void draw_arrow(const Arrow& a) {
    const Vec3 d = a.to_W - a.from_W;
    const double len = d.norm();
    if (len < 1e-6) return;
    const double head = std::min(kArrowHeadLength_m, 0.5 * len);
    const Vec3 u = d / len;
    color(a.rgba);
    draw_tube(a.from_W, a.to_W - head * u, kArrowShaftRadius_m);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = z_onto(u);
    T.translation() = a.to_W - head * u;
    glPushMatrix();
    mult(T);
    glScaled(kArrowHeadRadius_m, kArrowHeadRadius_m, head);
    glCallList(cone);
    glPopMatrix();
  }

  void draw_polyline(const Polyline& line) {
    color(line.rgba);
    for (std::size_t i = 1; i < line.points_W.size(); ++i)
      draw_tube(line.points_W[i - 1], line.points_W[i], line.radius_m);
    for (const Vec3& p : line.points_W) {
      glPushMatrix();
      glTranslated(p.x(), p.y(), p.z());
      glScaled(line.radius_m, line.radius_m, line.radius_m);
      glCallList(sphere);
      glPopMatrix();
    }
  }
};

SceneRenderer::SceneRenderer(const RobotDescription& robot, const SceneOptions& options, int width_px,
                             int height_px)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (options.supersample < 1 || options.supersample > kMaxSupersample)
    throw std::invalid_argument("SceneRenderer: supersample must be 1 to " + std::to_string(kMaxSupersample) +
                                ", got " + std::to_string(options.supersample));
  m.width = width_px;
  m.height = height_px;
  m.options = options;
  m.buffer.assign(static_cast<std::size_t>(m.render_width()) * m.render_height() * 4, 0);
  m.context = OSMesaCreateContextExt(OSMESA_RGBA, kDepthBits, kStencilBits, 0, nullptr);
  if (m.context == nullptr) throw RenderError("OSMesaCreateContextExt failed (no software OpenGL available)");
  try {
    m.make_current();
    m.cube = compile(emit_cube);
    m.sphere = compile(emit_sphere);
    m.cylinder = compile(emit_cylinder);
    m.cone = compile(emit_cone);
    m.disc = compile([] { emit_annulus(0.0); });
    m.ring = compile([] { emit_annulus(0.6); });
    m.build_ground();
    m.build_robot(robot);
  } catch (...) {
    OSMesaDestroyContext(m.context);
    throw;
  }
}

SceneRenderer::~SceneRenderer() {
  if (impl_ && impl_->context) OSMesaDestroyContext(impl_->context);
}

int SceneRenderer::width() const { return impl_->width; }
int SceneRenderer::height() const { return impl_->height; }

Image SceneRenderer::render(const std::vector<Eigen::Isometry3d>& T_WL, const Camera& camera, const Overlay& overlay) {
  Impl& m = *impl_;
  if (T_WL.size() < [&] {
        int n = 0;
        for (const auto& p : m.parts) n = std::max(n, p.link + 1);
        return static_cast<std::size_t>(n);
      }())
    throw std::invalid_argument("SceneRenderer::render: fewer link poses than the description has links");
  m.make_current();
  glViewport(0, 0, m.render_width(), m.render_height());
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glClearColor(kSkyHorizon[0], kSkyHorizon[1], kSkyHorizon[2], 1.0f);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_FALSE);  // alpha stays opaque
  glDisable(GL_CULL_FACE);
  glShadeModel(GL_SMOOTH);
  glEnable(GL_NORMALIZE);
  glDepthFunc(GL_LEQUAL);
  m.draw_sky();

  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(gl_matrix(perspective(camera.fov_deg, double(m.width) / m.height)).data());
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(gl_matrix(look_at(camera.eye_W, camera.target_W)).data());
  m.setup_lights();
  glEnable(GL_LIGHTING);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  const float specular[4] = {0.3f, 0.3f, 0.3f, 1.0f};
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, specular);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 40.0f);
  const float fog_colour[4] = {float(kSkyHorizon[0]), float(kSkyHorizon[1]), float(kSkyHorizon[2]), 1.0f};
  glFogi(GL_FOG_MODE, GL_LINEAR);
  glFogfv(GL_FOG_COLOR, fog_colour);
  glFogf(GL_FOG_START, kFogStart_m);
  glFogf(GL_FOG_END, kFogEnd_m);
  glEnable(GL_FOG);

  if (m.options.ground) {
    m.draw_ground(camera.target_W);
    if (m.options.shadows) m.draw_shadows(T_WL);
  }
  m.draw_robot(T_WL, true);

  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(-1.0f, -2.0f);
  for (const Marker& marker : overlay.markers) m.draw_marker(marker);
  glDisable(GL_POLYGON_OFFSET_FILL);
  // Arrows and paths show through the robot.
  glClear(GL_DEPTH_BUFFER_BIT);
  for (const Arrow& a : overlay.arrows) m.draw_arrow(a);
  for (const Polyline& p : overlay.polylines) m.draw_polyline(p);
  glFinish();

  Image image(m.width, m.height);
  if (m.options.supersample == 1) {
    image.rgba = m.buffer;
  } else {
    downsample(m.buffer, m.render_width(), m.options.supersample, image);
  }
  const int scale = m.options.text_scale > 0 ? m.options.text_scale : std::max(1, m.height / kReferenceHeightPx);
  const std::uint8_t white[4] = {255, 255, 255, 255};
  int y = 4 * scale;
  for (const std::string& line : overlay.text) {
    draw_text(image, 4 * scale, y, line, scale, white);
    y += text_height_px(scale);
  }
  return image;
}

std::vector<Eigen::Isometry3d> link_poses(const sim::PhysicsWorld& world) {
  std::vector<Eigen::Isometry3d> poses;
  const int n = static_cast<int>(world.description().links.size());
  poses.reserve(n);
  for (int l = 0; l < n; ++l) poses.push_back(world.link_pose(l));
  return poses;
}

Image render_robot_with_path(const RobotDescription& robot, const std::vector<Eigen::Isometry3d>& T_WL,
                             const std::vector<Vec3>& path_W, const Camera& camera, int width_px, int height_px,
                             bool ground) {
  SceneOptions options;
  options.ground = ground;
  options.supersample = kFigureSupersample;  // a single figure: smooth edges are worth the fill time
  SceneRenderer renderer(robot, options, width_px, height_px);
  Overlay overlay;
  Polyline line;
  line.points_W = path_W;
  overlay.polylines.push_back(line);
  return renderer.render(T_WL, camera, overlay);
}

}  // namespace quadsim::render
