// The quadruped on top of PhysicsWorld: legs by name, torque limits, and the
// RobotState read-out the controllers consume.
#pragma once

#include <array>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>

#include "core/leg_chain.h"
#include "core/schema.h"
#include "core/types.h"
#include "core/urdf_chain.h"
#include "sim/actuator.h"
#include "sim/physics.h"
#include "sim/urdf.h"

namespace quadsim::sim {

struct LegNames {
  std::array<std::string, kJointsPerLeg> joints;  // abduction, hip, knee
  std::string foot;                               // link whose sphere touches the ground
};

// The robot YAML as plain data (parsed in app/config/run_config.cc).
struct RobotConfig {
  std::filesystem::path source;   // the robot YAML, for messages
  std::filesystem::path urdf;     // absolute
  std::string base_link;
  PerLeg<LegNames> legs;
  Vec3 standing_pose_rad = Vec3::Zero();
  Vec3 torque_limit_Nm = Vec3::Constant(100.0);
  Vec3 velocity_limit_rps = Vec3::Constant(100.0);
  // Per joint of a leg, (lower, upper); when absent the URDF's limits apply.
  std::optional<std::array<std::array<double, 2>, kJointsPerLeg>> position_limits_rad;
  double foot_radius_m = 0.0;
  ContactParams contact;
  // Each joint's motor (abduction, hip, knee), from the robot YAML's `motor`
  // section: what `actuators.model: motor` applies. Absent: the robot has no motor figures.
  std::optional<std::array<MotorParams, kJointsPerLeg>> motor;
  double leg_axis_tolerance = kLegAxisTolerance;  // how far a leg's axis may be off +-x / +-y
  // The robot's operating figures: what scenarios use unless they set their own.
  // No defaults: a robot YAML must give them (app::load_robot requires its
  // `nominal:` section), since another robot's figures would silently be wrong.
  struct Nominal {
    double body_height_m = std::numeric_limits<double>::quiet_NaN();  // base origin above the ground while walking
    double drop_height_m = std::numeric_limits<double>::quiet_NaN();  // base origin above the ground at the start of a run
    Vec3 stand_kp_Nm_per_rad = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());  // joint PD of the stand scenario
    Vec3 stand_kd_Nms_per_rad = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  } nominal;
};

// The robot as scenarios and controllers see it, built once by the Quadruped
// from the URDF and the robot YAML and never changed after: the YAML's facts,
// each leg's chain (kinematics and link inertias, exact as the URDF) and the
// whole robot as one rigid body. Nothing in it is typed but the YAML.
struct RobotModel {
  RobotConfig config;
  PerLeg<LaikagoLegParams> legs{};  // each leg's chain at q = 0, base axes (leg_chain_params)
  CompositeBody body;               // the whole robot at the standing pose, base frame (composite_body)
  RigidBody trunk;                  // the base link and what is fixed to it, base frame (trunk_body)
};

class Quadruped {
 public:
  // Throws InputError naming the robot YAML (and its key) when a joint or link
  // is missing from the URDF, a joint has no position limits from either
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
