#include "controllers/stand_controller.h"

namespace quadsim {

StandOutput StandController::compute(const RobotState& state, const Command&) const {
  StandOutput out;
  for (Leg leg : kAllLegs) {
    const LegState& ls = state.legs[index(leg)];
    out.torques[index(leg)].tau =
        gains_.kp_Nm_per_rad.cwiseProduct(pose_rad_ - ls.q) - gains_.kd_Nms_per_rad.cwiseProduct(ls.qd);
  }
  return out;
}

}  // namespace quadsim
