#include "controllers/mpc/reference_trajectory.h"

#include <cmath>

namespace quadsim::mpc {

std::vector<Vector13> make_reference(const Vector13& x0, const Command& command, double height_m, int horizon_steps,
                                     double dt_s, double pitch_rad, std::optional<double> heading_rad) {
  std::vector<Vector13> ref(horizon_steps);
  const Eigen::Vector2d v_H(command.vx_mps, command.vy_mps);
  double yaw = heading_rad.value_or(x0[kYaw]);
  Eigen::Vector2d p_xy(x0[kPx], x0[kPy]);
  for (int k = 0; k < horizon_steps; ++k) {
    // Midpoint rule: the heading velocity rotates with the commanded yaw rate.
    const double yaw_mid = yaw + 0.5 * command.wz_rps * dt_s;
    p_xy += dt_s * (Eigen::Rotation2Dd(yaw_mid) * v_H);
    yaw += command.wz_rps * dt_s;
    const Eigen::Vector2d v_xy = Eigen::Rotation2Dd(yaw) * v_H;
    ref[k] = make_state(Vec3(0, pitch_rad, yaw), Vec3(p_xy.x(), p_xy.y(), height_m), Vec3(0, 0, command.wz_rps),
                        Vec3(v_xy.x(), v_xy.y(), 0));
  }
  return ref;
}

}  // namespace quadsim::mpc
