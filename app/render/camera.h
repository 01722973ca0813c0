// Internal to the renderer: the camera's projection and view matrices (the
// public project and resolve_camera are in renderer.h). Eigen only, no GL.
#pragma once

#include <Eigen/Core>

#include "core/types.h"

namespace quadsim::render {

// OpenGL's perspective projection (gluPerspective) between the near and far planes.
Eigen::Matrix4d perspective(double fov_deg, double aspect);

// World to eye (gluLookAt) with world z up on the screen.
Eigen::Matrix4d look_at(const Vec3& eye_W, const Vec3& target_W);

}  // namespace quadsim::render
