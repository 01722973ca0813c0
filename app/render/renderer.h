// Off-screen rendering of a robot scene: OSMesa (software OpenGL, no display,
// no GPU), legacy fixed-function GL. This is the public interface; the parts
// beside it are internal, each named after what it draws:
//   renderer.cc      the OSMesa context and the order a frame is drawn in
//   gl.h             the only header with GL (and OSMesa) in it, helpers for the parts
//   parts.h          what the parts share without GL: display list ids, unit shapes, sun, sky
//   primitives.cc    unit box, sphere, cylinder, cone, disc, ring as display lists
//   meshes.*         mesh files through assimp (only meshes.cc sees assimp)
//   robot_parts.*    a description's visuals as draw calls, each mesh file read once
//   camera.*         projection and view matrices, project, resolve_camera
//   lighting.*       sky, lights, material, fog
//   ground.*         the terrain, drawn from sim::terrain_height; stencil marks for shadows
//   shadows.*        the robot projected along the sun onto the ground
//   overlays.*       markers, arrows, paths (GL) and text lines (into the image)
//   font.*           text through FreeType (only font.cc sees FreeType)
//
// A scene is a robot description (URDF primitives and meshes, colours from the
// URDF materials times the mesh files' material colours), the ground (checker
// tiles over any terrain, tinted by height) and overlays (arrows, markers, paths, text).
// World frame: z up, metres.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "app/render/image.h"
#include "app/render/render_config.h"
#include "sim/physics.h"
#include "sim/terrain.h"
#include "sim/urdf.h"

namespace quadsim::render {

// OSMesa could not create a context, or a mesh could not be read.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Camera {
  Vec3 eye_W = Vec3(1.5, -1.5, 0.8);
  Vec3 target_W = Vec3(0.0, 0.0, 0.3);
  double fov_deg = 40.0;  // vertical
};

// Pixel (column, row from the top) where a world point lands in a width x height
// image of the camera; nothing when it is behind the camera.
std::optional<Eigen::Vector2d> project(const Camera& camera, int width_px, int height_px, const Vec3& p_W);

// The camera of a config at a time, looking at (or from around) the base at p_base_W.
Camera resolve_camera(const CameraConfig& config, double time_s, const Vec3& p_base_W);

using Rgba = Eigen::Vector4d;  // components in [0, 1]

struct Arrow {
  Vec3 from_W = Vec3::Zero();
  Vec3 to_W = Vec3::Zero();
  Rgba rgba = Rgba(0.9, 0.15, 0.1, 1.0);
};

// A flat disc lying on the ground (contacts, footholds), or a sphere.
struct Marker {
  enum class Kind { kDisc, kRing, kSphere };
  Kind kind = Kind::kDisc;
  Vec3 p_W = Vec3::Zero();
  double radius_m = 0.03;
  Rgba rgba = Rgba(0.1, 0.8, 0.2, 1.0);
};

// A path drawn as a tube of radius_m through its points.
struct Polyline {
  std::vector<Vec3> points_W;
  double radius_m = 0.004;
  Rgba rgba = Rgba(0.1, 0.35, 0.9, 1.0);
};

struct Overlay {
  std::vector<Arrow> arrows;
  std::vector<Marker> markers;
  std::vector<Polyline> polylines;
  std::vector<std::string> text;  // lines, drawn top left
};

struct SceneOptions {
  bool ground = true;
  sim::Terrain terrain;           // drawn from sim::terrain_height, whatever its type
  bool shadows = true;            // exact on level ground; on sloped ground onto the plane under the base
  int text_size_px = 0;           // the overlay text's em size; 0: from the image height (overlays.cc)
  // Anti-aliasing: render at this multiple of the size and average each
  // block down (1: off; 2 costs about 4x the fill time). 1 to 4.
  int supersample = 1;
};

// Owns an OSMesa context and its frame buffer; not copyable. Several may
// exist in one thread (each render makes its own context current).
class SceneRenderer {
 public:
  // Throws RenderError when OSMesa fails or a mesh cannot be read, InputError
  // when the overlay font is missing (font.h: find_font_file).
  SceneRenderer(const RobotDescription& robot, const SceneOptions& options, int width_px, int height_px);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  int width() const;
  int height() const;

  // T_WL: the world pose of every description link, in description order.
  Image render(const std::vector<Eigen::Isometry3d>& T_WL, const Camera& camera, const Overlay& overlay = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Every description link's pose in a world, in description order.
std::vector<Eigen::Isometry3d> link_poses(const sim::PhysicsWorld& world);

// A robot in given link poses with a path (e.g. the single leg and its foot
// path, thesis Figs. 3.15 and 3.27), on a plain background when ground is false.
Image render_robot_with_path(const RobotDescription& robot, const std::vector<Eigen::Isometry3d>& T_WL,
                             const std::vector<Vec3>& path_W, const Camera& camera, int width_px, int height_px,
                             bool ground = false);

}  // namespace quadsim::render
