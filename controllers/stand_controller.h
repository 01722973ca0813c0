// Standing: joint PD to a fixed pose on every leg.
#pragma once

#include "core/types.h"

namespace quadsim {

struct StandGains {
  Vec3 kp_Nm_per_rad = Vec3::Constant(220.0);  // per joint of a leg: abduction, hip, knee
  Vec3 kd_Nms_per_rad = Vec3(1.0, 2.0, 2.0);   // thesis Table 3.1
};

struct StandOutput {
  RobotCommand torques;
};

class StandController {
 public:
  StandController(const Vec3& pose_rad, const StandGains& gains) : pose_rad_(pose_rad), gains_(gains) {}
  // tau = Kp (q* - q) - Kd q' on every leg; the command is not used.
  StandOutput compute(const RobotState& state, const Command& command) const;

 private:
  Vec3 pose_rad_;
  StandGains gains_;
};

}  // namespace quadsim
