#include "sim/quadruped.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/input_error.h"

namespace quadsim::sim {
namespace {

// The accepted form of a robot's nominal section, for messages (robots/laikago/laikago.yaml's values).
constexpr const char* kNominalForm =
    "nominal: {body_height_m: 0.42, drop_height_m: 0.48, stand_kp_Nm_per_rad: [220, 220, 220], "
    "stand_kd_Nms_per_rad: [1, 2, 2]} (the base origin's height above the ground walking and at the drop, m; "
    "the stand scenario's joint PD gains)";

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

PhysicsOptions with_feet(PhysicsOptions options, const RobotDescription& description, const RobotConfig& config) {
  const PerLeg<int> feet = find_feet(description, config);
  options.foot_links.assign(feet.begin(), feet.end());
  options.foot_contact = config.contact;
  return options;
}

}  // namespace

void RobotConfig::check() const {
  const std::string f = source.empty() ? std::string("(robot config)") : source.string();
  const std::size_t n_limits = position_limits_rad.size();
  if (n_limits != 0 && n_limits != 2 * kJointsPerLeg) {
    std::vector<std::string> given;
    for (double x : position_limits_rad) given.push_back(config::number_text(x));
    throw input_error(f, "position_limits_rad", "value [" + joined(given) + "] (" + std::to_string(n_limits) +
                                                    " numbers), expected " + kPositionLimitsForm);
  }
  // Each joint and each foot belongs to one leg: a name seen twice is a copy-paste slip.
  std::map<std::string, std::string> owner;  // joint or foot name -> the key that named it first
  const auto claim = [&](const std::string& what, const std::string& name_, const std::string& key) {
    const auto [it, fresh] = owner.emplace(name_, key);
    if (!fresh)
      throw input_error(f, key, what + " '" + name_ + "' is also " + it->second + "; expected each leg's own joints and foot");
  };
  for (Leg leg : kAllLegs) {
    const LegNames& ln = legs[index(leg)];
    const std::string l(name(leg));
    const std::string key = "legs." + l;
    // The accepted form of this leg's entry, for messages.
    const std::string form = l + ": {joints: [" + l + "_abduction, " + l + "_hip, " + l + "_knee], foot: " + l +
                             "_toe} (the URDF's names)";
    if (ln.joints.size() != kJointsPerLeg)
      throw input_error(f, key + ".joints", "value [" + joined(ln.joints) + "] has " + std::to_string(ln.joints.size()) +
                                                " names; expected 3, abduction, hip, knee: " + form);
    if (ln.foot.empty()) throw input_error(f, key + ".foot", "missing; expected the foot link's name: " + form);
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) claim("joint", ln.joints[k], key + ".joints[" + std::to_string(k) + "]");
    claim("foot link", ln.foot, key + ".foot");
  }
  if (has_position_limits())
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      const auto [lower, upper] = position_limit(k);
      if (!(lower < upper))
        throw input_error(f, "position_limits_rad[" + std::to_string(2 * k) + "]",
                          "lower " + config::number_text(lower) + ", upper " + config::number_text(upper) +
                              "; expected lower < upper (" + kPositionLimitsForm + ")");
    }
  // Every figure of nominal: another robot's would walk this one at the wrong height (issue 22).
  std::string missing;
  for (const auto& [key, given] : {std::pair{"body_height_m", nominal.body_height_m.has_value()},
                                   std::pair{"drop_height_m", nominal.drop_height_m.has_value()},
                                   std::pair{"stand_kp_Nm_per_rad", nominal.stand_kp_Nm_per_rad.has_value()},
                                   std::pair{"stand_kd_Nms_per_rad", nominal.stand_kd_Nms_per_rad.has_value()}})
    if (!given) missing += std::string(missing.empty() ? "" : ", ") + key;
  if (!missing.empty()) throw input_error(f, "nominal", "missing " + missing + "; expected " + kNominalForm);
  if (motor) motor->check(f);
}

PerLeg<int> find_feet(const RobotDescription& description, const RobotConfig& config) {
  PerLeg<int> feet{};
  for (Leg leg : kAllLegs) {
    const std::string& foot = config.legs[index(leg)].foot;
    feet[index(leg)] = description.find_link(foot);
    if (feet[index(leg)] < 0)
      throw input_error(config.source.string(), "legs." + std::string(name(leg)) + ".foot",
                        "link '" + foot + "' is not in " + description.source.string());
  }
  return feet;
}

namespace {

// The config, checked before anything is built from it.
const RobotConfig& checked(const RobotConfig& config) {
  config.check();
  return config;
}

}  // namespace

Quadruped::Quadruped(const RobotDescription& description, const RobotConfig& config, PhysicsOptions options)
    : model_{checked(config), {}, {}, {}}, physics_(description, with_feet(std::move(options), description, config)) {
  foot_links_ = find_feet(description, config);
  // A foot that is the base would make the whole robot one "leg" (and its contact the chassis').
  for (Leg leg : kAllLegs)
    if (config.legs[index(leg)].foot == config.base_link)
      throw input_error(config.source.string(), "legs." + std::string(name(leg)) + ".foot",
                        "link '" + config.base_link + "' is the base link; expected the link at the end of the leg");
  for (Leg leg : kAllLegs) {
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      const std::string& joint = config.legs[index(leg)].joints[k];
      const std::string key = "legs." + std::string(name(leg)) + ".joints[" + std::to_string(k) + "]";
      const int j = physics_.joint_index(joint);
      if (j < 0)
        throw input_error(config.source.string(), key,
                          "joint '" + joint + "' is not a movable joint of " + description.source.string());
      joints_[index(leg)][k] = j;
      const JointDescription& jd = description.joints[description.find_joint(joint)];
      if (config.has_position_limits()) {
        const auto [lower, upper] = config.position_limit(k);
        physics_.set_position_limits(j, lower, upper);
      } else if (!jd.has_position_limits) {
        throw input_error(config.source.string(), "position_limits_rad",
                          "missing, and joint '" + joint + "' (" + key + ") has no limits in " +
                              description.source.string() +
                              "; expected one flat list of 6 numbers, lower and upper for abduction, hip, knee, rad: "
                              "position_limits_rad: [-0.87, 1.05, -1.3, 3.4, -2.16, 0.0]");
      }
    }
  }
  // The names are known good now; the chains and the composite body follow from the URDF.
  JointAngles standing;
  for (Leg leg : kAllLegs) {
    const LegNames& names = config.legs[index(leg)];
    // The URDF's verdict on the chain, named by the robot YAML key that chose the names.
    try {
      const std::array<std::string, kJointsPerLeg> joints = {names.joints[0], names.joints[1], names.joints[2]};
      model_.legs[index(leg)] = leg_chain_params(description, config.base_link, joints, names.foot, config.leg_axis_tolerance);
    } catch (const InputError& e) {
      throw input_error(config.source.string(), "legs." + std::string(name(leg)), e.what());
    }
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) standing[names.joints[k]] = config.standing_pose_rad[static_cast<int>(k)];
  }
  model_.body = composite_body(description, config.base_link, standing);
  model_.trunk = trunk_body(description, config.base_link);
}

void Quadruped::reset(const Vec3& p_W, const Vec3& leg_q) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(physics_.num_joints());
  for (Leg leg : kAllLegs)
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) q[joints_[index(leg)][k]] = leg_q[k];
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = p_W;
  physics_.reset(T, q);
}

void Quadruped::set_state(const RobotState& s) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(physics_.num_joints());
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(physics_.num_joints());
  for (Leg leg : kAllLegs)
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      q[joints_[index(leg)][k]] = s.legs[index(leg)].q[k];
      qd[joints_[index(leg)][k]] = s.legs[index(leg)].qd[k];
    }
  Eigen::Isometry3d T_WB = Eigen::Isometry3d::Identity();
  T_WB.linear() = s.base.R_WB.normalized().toRotationMatrix();
  T_WB.translation() = s.base.p_W;
  physics_.set_state(s.time_s, T_WB, s.base.v_W, s.base.omega_W, q, qd);
}

PerLeg<Vec3> Quadruped::limited(const RobotCommand& command) const {
  PerLeg<Vec3> tau{};
  for (Leg leg : kAllLegs) {
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      const int j = joints_[index(leg)][k];
      const double limit = model_.config.torque_limit_Nm[k];
      double t = std::clamp(command[index(leg)].tau[k], -limit, limit);
      const double qd = physics_.joint_velocity(j);
      // A motor past its speed limit gives no torque that would speed it up further.
      if (std::abs(qd) > model_.config.velocity_limit_rps[k] && t * qd > 0.0) t = 0.0;
      tau[index(leg)][k] = t;
    }
  }
  return tau;
}

void Quadruped::apply(const PerLeg<Vec3>& leg_tau) {
  // Each step leaves the held torques zero, so setting the legs' joints sets all; no vector per step.
  for (Leg leg : kAllLegs)
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) physics_.set_joint_torque(joints_[index(leg)][k], leg_tau[index(leg)][k]);
  physics_.step();
}

void Quadruped::joint_states(PerLeg<Vec3>& q, PerLeg<Vec3>& qd) const {
  for (Leg leg : kAllLegs)
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      q[index(leg)][k] = physics_.joint_position(joints_[index(leg)][k]);
      qd[index(leg)][k] = physics_.joint_velocity(joints_[index(leg)][k]);
    }
}

void Quadruped::push(const Vec3& force_W, const Vec3& point_B) {
  const Eigen::Isometry3d T_WB = physics_.base_pose();
  physics_.apply_external_force(0, force_W, T_WB * point_B);
}

RobotState Quadruped::state() const {
  RobotState s;
  s.time_s = physics_.time_s();
  const Eigen::Isometry3d T_WB = physics_.base_pose();
  s.base.p_W = T_WB.translation();
  s.base.R_WB = Quat(T_WB.linear());
  s.base.v_W = physics_.base_velocity_W();
  s.base.omega_W = physics_.base_omega_W();
  for (Leg leg : kAllLegs) {
    LegState& ls = s.legs[index(leg)];
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      const int j = joints_[index(leg)][k];
      ls.q[k] = physics_.joint_position(j);
      ls.qd[k] = physics_.joint_velocity(j);
      ls.tau[k] = physics_.applied_torque(j);
    }
    const GroundContact c = physics_.ground_contact(foot_links_[index(leg)]);
    ls.contact = c.touching;
    ls.f_contact_W = c.force_W;
    ls.p_contact_W = c.point_W;
    ls.p_foot_W = physics_.link_position(foot_links_[index(leg)]);
  }
  return s;
}

}  // namespace quadsim::sim
