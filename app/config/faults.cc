#include "app/config/faults.h"

namespace quadsim::app {

std::optional<JointRef> find_joint(const sim::RobotConfig& robot, const std::string& joint) {
  for (Leg leg : kAllLegs)
    for (std::size_t k = 0; k < kJointsPerLeg; ++k)
      if (robot.legs[index(leg)].joints[k] == joint) return JointRef{leg, k};
  return std::nullopt;
}

std::vector<std::string> fault_channels(const std::vector<FaultConfig>& faults) {
  std::vector<std::string> c;
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const FaultConfig& f = faults[i];
    c.push_back("fault" + std::to_string(i) + "_" + (f.joint.empty() ? f.sensor : f.joint) + "_" +
                kFaultTypeNames(f.type) + "_bool");
  }
  return c;
}

Summary faults_summary(const std::vector<FaultConfig>& faults, const std::vector<FaultRecord>& records) {
  Summary list = Summary::array();
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const FaultConfig& f = faults[i];
    Summary s;
    if (!f.joint.empty()) s["joint"] = f.joint;
    else s["sensor"] = f.sensor;
    s["type"] = kFaultTypeNames(f.type);
    s["value"] = f.value;
    s["t_s"] = f.t_s;
    s["duration_s"] = f.duration_s;
    const FaultRecord& r = records[i];
    s["acted"] = r.first_s.has_value();
    s["acted_from_s"] = r.first_s ? Summary(*r.first_s) : Summary();
    s["acted_until_s"] = r.last_s ? Summary(*r.last_s) : Summary();
    list.push_back(s);
  }
  return list;
}

}  // namespace quadsim::app
