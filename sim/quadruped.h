// The quadruped on top of PhysicsWorld: legs by name, torque limits, and the
// RobotState read-out the controllers consume.
#pragma once

#include <array>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/leg_chain.h"
#include "core/schema.h"
#include "core/types.h"
#include "core/urdf_chain.h"
#include "sim/actuator.h"
#include "sim/physics.h"
#include "sim/urdf.h"

namespace quadsim::sim {

// The accepted form of the robot YAML's position_limits_rad, for messages.
inline constexpr const char* kPositionLimitsForm =
    "[] (the URDF's limits) or one flat list of 6 numbers, lower and upper for abduction, hip, knee, rad: "
    "position_limits_rad: [-0.87, 1.05, -1.3, 3.4, -2.16, 0.0]";

// One leg's URDF names: the robot YAML's `legs.<leg>` entry.
struct LegNames {
  std::vector<std::string> joints;  // abduction, hip, knee (RobotConfig::check: 3)
  std::string foot;                 // link whose sphere touches the ground
  template <class V> void visit(V& v) {
    v("joints", joints, "the leg's URDF joints: abduction, hip, knee");
    v("foot", foot, "the URDF link whose origin is the foot point");
  }
};

// The robot YAML (robots/*/*.yaml), read by its visit() (app::load_robot).
// Beyond the fields' ranges, check() refuses what only several fields together
// show; the Quadruped checks the names against the URDF.
struct RobotConfig {
  std::filesystem::path source;   // the robot YAML, for messages (not a key)
  config::FilePath urdf;          // absolute
  std::string base_link;
  PerLeg<LegNames> legs;
  Vec3 standing_pose_rad = Vec3::Zero();
  Vec3 torque_limit_Nm = Vec3::Constant(100.0);
  Vec3 velocity_limit_rps = Vec3::Constant(100.0);
  // Empty (the URDF's limits apply) or lower, upper for abduction, hip, knee:
  // the YAML's flat form, read through position_limit().
  std::vector<double> position_limits_rad;
  double foot_radius_m = 0.0;
  ContactParams contact;
  double leg_axis_tolerance = kLegAxisTolerance;  // how far a leg's axis may be off +-x / +-y
  // The robot's operating figures: what scenarios use unless they set their own.
  // Unset in a default RobotConfig, and check() requires every one (a robot
  // YAML must give them), since another robot's figures would silently be wrong.
  struct Nominal {
    std::optional<double> body_height_m;  // base origin above the ground while walking
    std::optional<double> drop_height_m;  // base origin above the ground at the start of a run
    std::optional<Vec3> stand_kp_Nm_per_rad;  // joint PD of the stand scenario
    std::optional<Vec3> stand_kd_Nms_per_rad;
    template <class V> void visit(V& v) {
      v("body_height_m", body_height_m, config::between(0.05, 2.0), "standing base height, the locomotion default (required)");
      v("drop_height_m", drop_height_m, config::between(0.05, 5.0), "base height a run starts from (required)");
      v("stand_kp_Nm_per_rad", stand_kp_Nm_per_rad, config::non_negative(), "stand controller stiffness per joint (required)");
      v("stand_kd_Nms_per_rad", stand_kd_Nms_per_rad, config::non_negative(), "stand controller damping per joint (required)");
    }
  } nominal;
  // The motors' data sheet: what `actuators.model: motor` applies (MotorSheet::joint_motors).
  // Absent: the robot has no motor figures.
  std::optional<MotorSheet> motor;

  template <class V> void visit(V& v) {
    config::PerLegSections<LegNames> leg_sections{legs};
    v("urdf", urdf, "the robot's URDF (required)");
    v("base_link", base_link, "the URDF link of the base (trunk)");
    v("legs", leg_sections, "each leg's joints and foot link, named in the URDF");
    v("standing_pose_rad", standing_pose_rad, "standing joint angles: abduction, hip, knee");
    v("torque_limit_Nm", torque_limit_Nm, config::positive(), "joint torque limit per joint (ideal actuators)");
    v("velocity_limit_rps", velocity_limit_rps, config::positive(), "joint speed limit per joint (ideal actuators)");
    v("position_limits_rad", position_limits_rad, "empty, or lower and upper angle of abduction, hip, knee (6 numbers)");
    v("foot_radius_m", foot_radius_m, config::non_negative(), "foot sphere radius, for the ground height of a foot");
    v("contact", contact, "the feet's contact with the ground");
    v("leg_axis_tolerance", leg_axis_tolerance, config::between(0.0, 1e-3), "how far the URDF's joint axes may be from the leg model's");
    v("nominal", nominal, "the robot's operating figures");
    v("motor", motor, "the motors' data sheet, for actuators.model motor; unset: none");
  }

  // Throws InputError "<source>: <key>: ...", one line, unless: position_limits_rad
  // is empty or 6 numbers with lower < upper per joint; each leg names 3 joints
  // and a foot, no name used twice; every nominal figure is given; a motor sheet
  // is one complete form. app::load_robot and the Quadruped both call it.
  void check() const;

  bool has_position_limits() const { return !position_limits_rad.empty(); }
  // Joint k's (lower, upper), rad, when has_position_limits().
  std::array<double, 2> position_limit(std::size_t k) const { return {position_limits_rad[2 * k], position_limits_rad[2 * k + 1]}; }
};

// The robot as scenarios and controllers see it, built once by the Quadruped
// from the URDF and the robot YAML and never changed after: the YAML's facts,
// each leg's chain (kinematics and link inertias, exact as the URDF) and the
// whole robot as one rigid body. Nothing in it is typed but the YAML.
struct RobotModel {
  RobotConfig config;
  PerLeg<LegChainParams> legs{};  // each leg's chain at q = 0, base axes (leg_chain_params)
  CompositeBody body;               // the whole robot at the standing pose, base frame (composite_body)
  RigidBody trunk;                  // the base link and what is fixed to it, base frame (trunk_body)
};

class Quadruped {
 public:
  // Throws InputError naming the robot YAML (and its key) when config.check()
  // does, a joint or link is missing from the URDF, a joint has no position limits from either
  // source, a foot is the base link, or a leg is not one chain (leg_chain_params).
  Quadruped(const RobotDescription& description, const RobotConfig& config, PhysicsOptions options);

  const RobotModel& model() const { return model_; }
  const RobotConfig& config() const { return model_.config; }
  PhysicsWorld& physics() { return physics_; }
  const PhysicsWorld& physics() const { return physics_; }

  // Base at p_W, level, legs in the standing pose, at rest.
  void reset(const Vec3& p_W, const Vec3& leg_q);
  // Restores s.time_s, s.base and each leg's q and qd (PhysicsWorld::set_state).
  // tau, contact, f_contact_W, p_contact_W and p_foot_W are outputs and are ignored.
  void set_state(const RobotState& s);
  // Clamps torques to the limits (and to zero beyond the velocity limit in
  // the direction of motion), then steps the physics once: apply(limited(command)).
  void step(const RobotCommand& command) { apply(limited(command)); }
  // The ideal actuator: each leg's `tau` clamped as step() does, at the present joint rates.
  PerLeg<Vec3> limited(const RobotCommand& command) const;
  // Steps the physics once under these joint torques as they are (an actuator model has limited them).
  void apply(const PerLeg<Vec3>& tau);
  // The joint angles and rates now, per leg (what state() reports, without the contacts).
  void joint_states(PerLeg<Vec3>& q, PerLeg<Vec3>& qd) const;
  void push(const Vec3& force_W, const Vec3& point_B);  // for the next step

  RobotState state() const;
  double time_s() const { return physics_.time_s(); }
  int foot_link(Leg leg) const { return foot_links_[index(leg)]; }

 private:
  RobotModel model_;
  PhysicsWorld physics_;
  PerLeg<std::array<int, kJointsPerLeg>> joints_;  // PhysicsWorld joint indices
  PerLeg<int> foot_links_;
};

// Description link indices of the feet named in the config (throws InputError).
PerLeg<int> find_feet(const RobotDescription& description, const RobotConfig& config);

}  // namespace quadsim::sim
