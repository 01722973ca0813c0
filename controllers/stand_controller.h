// Standing: joint PD to a fixed pose on every leg.
#pragma once

#include "controllers/controller.h"

namespace quadsim {

struct StandGains {
  Vec3 kp_Nm_per_rad = Vec3::Constant(220.0);  // per joint of a leg: abduction, hip, knee
  Vec3 kd_Nms_per_rad = Vec3(1.0, 2.0, 2.0);   // thesis Table 3.1
};

class StandController final : public Controller {
 public:
  StandController(const Vec3& pose_rad, const StandGains& gains) : pose_rad_(pose_rad), gains_(gains) {}
  // tau = Kp (q* - q) - Kd q' on every leg.
  RobotCommand compute(const RobotState& state, const Command& command, double time_s) override;

 private:
  Vec3 pose_rad_;
  StandGains gains_;
};

}  // namespace quadsim
