// Orientation helpers: Z-Y-X Euler angles (roll, pitch, yaw) as in thesis eq. 2.51,
// R = Rz(yaw) Ry(pitch) Rx(roll), with the usual R_y of eq. 2.2 (not eq. 2.49, ERRATA 4).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/types.h"

namespace quadsim {

// rpy_from_rotation(R).z() alone, the same bits: the loop's controller and
// statistics need the heading only, and libm's atan2 and asin are not cheap.
inline double yaw_from_rotation(const Mat3& R) { return std::atan2(R(1, 0), R(0, 0)); }

inline Vec3 rpy_from_rotation(const Mat3& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  return Vec3(std::atan2(R(2, 1), R(2, 2)), pitch, yaw_from_rotation(R));
}

inline Mat3 rotation_from_rpy(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

// The angle a, wrapped into (-pi, pi].
inline double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

// Angle between the body's z axis and the world's, rad.
inline double tilt(const Mat3& R_WB) { return std::acos(std::clamp(R_WB(2, 2), -1.0, 1.0)); }

}  // namespace quadsim
