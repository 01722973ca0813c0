#include "app/run_config.h"
#include "app/config_io.h"

namespace quadsim::app {

sim::RobotConfig load_robot(const std::filesystem::path& file) {
  RobotFile rf;
  config::ConfigReader::read_file(file, rf, config::load_yaml(file));
  const std::string f = file.string();
  if (rf.urdf.path.empty()) throw input_error(f, "urdf", "missing; expected the path of the robot's URDF");
  std::error_code ec;  // a name too long for the file system is not found, not an exception
  if (!std::filesystem::is_regular_file(rf.urdf.path, ec))
    throw input_error(f, "urdf", "file '" + rf.urdf.path.string() + "' not found");
  if (rf.position_limits_rad.size() != 0 && rf.position_limits_rad.size() != 2 * kJointsPerLeg)
    throw input_error(f, "position_limits_rad", "expected [] or 6 numbers: lower, upper for abduction, hip, knee");

  sim::RobotConfig rc;
  rc.source = std::filesystem::absolute(file);
  rc.urdf = rf.urdf.path;
  rc.base_link = rf.base_link;
  const PerLeg<const LegNamesConfig*> legs = {&rf.legs.FR, &rf.legs.FL, &rf.legs.RR, &rf.legs.RL};
  for (Leg leg : kAllLegs) {
    const LegNamesConfig& ln = *legs[index(leg)];
    const std::string key = "legs." + std::string(name(leg));
    if (ln.joints.size() != kJointsPerLeg)
      throw input_error(f, key + ".joints", "has " + std::to_string(ln.joints.size()) +
                                                " names; expected 3 (abduction, hip, knee)");
    if (ln.foot.empty()) throw input_error(f, key + ".foot", "missing; expected the foot link's name");
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) rc.legs[index(leg)].joints[k] = ln.joints[k];
    rc.legs[index(leg)].foot = ln.foot;
  }
  rc.standing_pose_rad = rf.standing_pose_rad;
  rc.torque_limit_Nm = rf.torque_limit_Nm;
  rc.velocity_limit_rps = rf.velocity_limit_rps;
  if (!rf.position_limits_rad.empty()) {
    std::array<std::array<double, 2>, kJointsPerLeg> lim{};
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      lim[k] = {rf.position_limits_rad[2 * k], rf.position_limits_rad[2 * k + 1]};
      if (!(lim[k][0] < lim[k][1]))
        throw input_error(f, "position_limits_rad[" + std::to_string(2 * k) + "]", "expected lower < upper");
    }
    rc.position_limits_rad = lim;
  }
  rc.foot_radius_m = rf.foot_radius_m;
  rc.leg_axis_tolerance = rf.leg_axis_tolerance;
  rc.nominal = rf.nominal;
  rc.contact = {rf.contact.friction, rf.contact.stiffness_N_per_m, rf.contact.damping_Ns_per_m,
                rf.contact.spinning_friction};
  return rc;
}

RunConfig load_run_config(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  YAML::Node root = config::load_yaml(file);
  if (!root.IsMap()) throw input_error(file.string(), "(top level)", "expected a mapping of keys");
  for (const auto& o : overrides) config::apply_override(root, file, o);
  RunConfig rc;
  config::ConfigReader::read_file(file, rc, root);
  // The single-leg swing experiment has no quadruped (its leg is in swing_leg).
  if (rc.scenario != ScenarioKind::kSwingLeg && rc.robot.path.empty())
    throw input_error(file.string(), "robot", "missing; expected the robot YAML's path");
  if (rc.log.rate_hz * rc.physics.dt_s > 1.0 + 1e-12)
    throw input_error(file.string(), "log.rate_hz", "faster than the physics step; expected <= 1 / physics.dt_s");
  for (const auto& [key, px] : {std::pair{"video.width", rc.video.width}, std::pair{"video.height", rc.video.height}})
    if (px % 2 != 0)
      throw input_error(file.string(), key, "value " + std::to_string(px) + " is odd; expected an even number (H.264 yuv420p)");
  return rc;
}

}  // namespace quadsim::app
