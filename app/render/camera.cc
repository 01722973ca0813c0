// Where the camera is and how the world projects onto the image.
#include "app/render/camera.h"

#include <cmath>
#include <numbers>

#include "app/render/renderer.h"

namespace quadsim::render {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kNear_m = 0.03;
constexpr double kFar_m = 80.0;

}  // namespace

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

Eigen::Matrix4d look_at(const Vec3& eye_W, const Vec3& target_W) {
  const Vec3 f = (target_W - eye_W).normalized();
  Vec3 s = f.cross(Vec3::UnitZ());
  if (s.norm() < 1e-9) s = Vec3::UnitX();  // looking straight up or down
  s.normalize();
  const Vec3 u = s.cross(f);
  Eigen::Matrix4d v = Eigen::Matrix4d::Identity();
  v.block<1, 3>(0, 0) = s.transpose();
  v.block<1, 3>(1, 0) = u.transpose();
  v.block<1, 3>(2, 0) = -f.transpose();
  v(0, 3) = -s.dot(eye_W);
  v(1, 3) = -u.dot(eye_W);
  v(2, 3) = f.dot(eye_W);
  return v;
}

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
  if (c.mode == CameraMode::kFixed) {
    cam.eye_W = c.position_m;
    cam.target_W = c.target_m;
    return cam;
  }
  const double azimuth = (c.azimuth_deg + (c.mode == CameraMode::kOrbit ? c.orbit_rate_deg_per_s * time_s : 0.0)) * kDegToRad;
  const double elevation = c.elevation_deg * kDegToRad;
  cam.target_W = Vec3(p_base_W.x(), p_base_W.y(), 0.0) + c.target_offset_m;
  cam.eye_W = cam.target_W + c.distance_m * Vec3(std::cos(elevation) * std::cos(azimuth),
                                                 std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  return cam;
}

}  // namespace quadsim::render
