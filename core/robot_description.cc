#include "core/robot_description.h"

#include <algorithm>

namespace quadsim {

int RobotDescription::find_link(const std::string& link_name) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == link_name) return static_cast<int>(i);
  return -1;
}

int RobotDescription::find_joint(const std::string& joint_name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == joint_name) return static_cast<int>(i);
  return -1;
}

double RobotDescription::total_mass_kg() const {
  double m = 0.0;
  for (const auto& link : links) m += link.mass_kg;
  return m;
}

int RobotDescription::num_movable_joints() const {
  return static_cast<int>(std::count_if(joints.begin(), joints.end(),
                                        [](const JointDescription& j) { return j.type != JointDescription::Type::kFixed; }));
}

}  // namespace quadsim
