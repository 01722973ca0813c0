#include "controllers/mpc/reference_trajectory.h"

#include <cmath>

namespace quadsim::mpc {

std::vector<Vector13> make_reference(const Vector13& x0, const Command& command, double height_m, int horizon_steps,
                                     double dt_s, const ReferenceOptions& options) {
  std::vector<Vector13> ref(horizon_steps);
  const Eigen::Vector2d v_H(command.vx_mps, command.vy_mps);
  const Eigen::Vector2d v0(x0[kVx], x0[kVy]);
  // The commanded velocity at heading `yaw`, world frame, within the bound of x0's.
  const auto velocity = [&](double yaw) {
    Eigen::Vector2d error = Eigen::Rotation2Dd(yaw) * v_H - v0;
    if (error.norm() > options.max_velocity_error_mps) error *= options.max_velocity_error_mps / error.norm();
    return Eigen::Vector2d(v0 + error);
  };
  double yaw = options.heading_rad.value_or(x0[kYaw]);
  Eigen::Vector2d p_xy(x0[kPx], x0[kPy]);
  for (int k = 0; k < horizon_steps; ++k) {
    // Midpoint rule: the heading velocity rotates with the commanded yaw rate.
    p_xy += dt_s * velocity(yaw + 0.5 * command.wz_rps * dt_s);
    yaw += command.wz_rps * dt_s;
    const Eigen::Vector2d v_xy = velocity(yaw);
    ref[k] = make_state(Vec3(0, options.pitch_rad, yaw), Vec3(p_xy.x(), p_xy.y(), height_m),
                        Vec3(0, 0, command.wz_rps), Vec3(v_xy.x(), v_xy.y(), 0));
  }
  return ref;
}

}  // namespace quadsim::mpc
