// What a run records of its `faults` schedule (the log's fault channels and
// the summary's `faults`), and the joints faults name. The schedule and the
// `actuators` section are checked as the scenario is read (app/config/run_config.cc).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/config/fault_config.h"
#include "app/outputs/summary.h"
#include "sim/quadruped.h"

namespace quadsim::app {

// The leg joints of the robot (FR FL RR RL x abduction hip knee), by name.
struct JointRef {
  Leg leg = Leg::FR;
  std::size_t joint = 0;
};
std::optional<JointRef> find_joint(const sim::RobotConfig& robot, const std::string& name);

// When each fault acted in a run: the first and last physics step at which it did.
struct FaultRecord {
  std::optional<double> first_s;
  std::optional<double> last_s;
  bool since_row = false;  // acted at a step since the last log row
};

// The log's channels for the faults, one each: fault<i>_<joint or sensor>_<type>_bool,
// 1 when the fault acted at any step since the previous row. None without faults.
std::vector<std::string> fault_channels(const std::vector<FaultConfig>& faults);
// The summary's `faults`: each fault with its target, type, value, schedule and the times it acted.
Summary faults_summary(const std::vector<FaultConfig>& faults, const std::vector<FaultRecord>& records);

}  // namespace quadsim::app
