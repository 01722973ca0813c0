// A headless Bullet world holding one articulated robot (btMultiBody, double
// precision) and the ground. Bullet types stay inside physics.cc.
//
// Joints are torque driven: no Bullet motors, zero link damping, no sleeping.
// Joint indices here count the movable joints of the description in order.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/schema.h"
#include "core/types.h"
#include "sim/terrain.h"
#include "sim/urdf.h"

namespace quadsim::sim {

// The feet's contact with the ground: the robot YAML's `contact` section.
struct ContactParams {
  double friction = 1.0;             // Coulomb coefficient (Bullet multiplies both bodies')
  double stiffness_N_per_m = 0.0;    // 0: Bullet's rigid contact (ERP/CFM defaults)
  double damping_Ns_per_m = 0.0;
  double spinning_friction = 0.0;
  template <class V> void visit(V& v) {
    v("friction", friction, config::non_negative(), "friction coefficient of the feet");
    v("stiffness_N_per_m", stiffness_N_per_m, config::non_negative(), "contact stiffness of the feet; 0: rigid contact");
    v("damping_Ns_per_m", damping_Ns_per_m, config::non_negative(), "contact damping of the feet (with a stiffness)");
    v("spinning_friction", spinning_friction, config::non_negative(), "torsional friction of the feet");
  }
};

// How far from the origin, in x and in y, every terrain's ground is modelled,
// m: beyond, there is none. It was 50 m, which a 12 s run at 1.5 m/s outwalks
// on a height field. 2 km is 11 min at the largest commanded speed (3 m/s);
// scenarios refuse a command schedule that could reach further. Bullet's
// contacts against far larger boxes lose precision (a 20 km slab made the
// stairs trot fall; 50 m to 5 km walk the stairs alike).
inline constexpr double kGroundReach_m = 2000.0;

// What a run config's `physics:` section sets; PhysicsOptions adds what the
// scenario fills in (gravity, ground, terrain, feet).
struct PhysicsSettings {
  double dt_s = 0.001;
  int solver_iterations = 30;        // the reference controller's Bullet setting
  // Only the feet collide with the ground: the cheap setting for benchmarks.
  bool feet_only_collision = false;
  template <class V> void visit(V& v) {
    v("dt_s", dt_s, config::between(1e-5, 0.01), "physics time step");
    v("solver_iterations", solver_iterations, config::at_least(1), "Bullet constraint solver iterations per step");
    v("feet_only_collision", feet_only_collision, "only the feet collide with the ground");
  }
};

struct PhysicsOptions : PhysicsSettings {
  PhysicsOptions() = default;
  // A config's settings, the rest at their defaults for the scenario to fill in.
  explicit PhysicsOptions(const PhysicsSettings& settings) : PhysicsSettings(settings) {}
  Vec3 gravity_W = Vec3(0.0, 0.0, -kGravity);
  bool fixed_base = false;
  // The solver stops iterating once the squared residual falls below this
  // (PyBullet's default solverResidualThreshold); 0 always runs every iteration.
  double solver_residual_threshold = 1e-7;
  bool ground = true;
  Terrain terrain;
  std::vector<int> foot_links;       // description link indices that get foot_contact
  ContactParams foot_contact;
  double link_friction = 1.0;        // every other robot link
};

struct GroundContact {
  bool touching = false;
  Vec3 force_W = Vec3::Zero();       // force of the ground on the link, N
  Vec3 point_W = Vec3::Zero();       // force-weighted mean contact point, m
};

class PhysicsWorld {
 public:
  // Throws InputError when the description cannot be simulated (e.g. a mesh
  // that assimp cannot read).
  PhysicsWorld(const RobotDescription& description, const PhysicsOptions& options);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  const RobotDescription& description() const;
  double dt_s() const;
  const PhysicsOptions& options() const;  // as constructed (terrain, ground, ...)
  double time_s() const;
  int num_joints() const;
  int joint_index(const std::string& joint_name) const;  // -1 if absent or fixed
  const std::string& joint_name(int joint) const;

  // Position limits enforced by a Bullet limit constraint (replaces any earlier one).
  void set_position_limits(int joint, double lower_rad, double upper_rad);

  // Teleports the robot; velocities are zeroed.
  void reset(const Eigen::Isometry3d& T_WB, const Eigen::VectorXd& q);
  void set_joint_velocities(const Eigen::VectorXd& qd);
  // Restores a state as the getters below read it: the root link frame's pose
  // T_WB, its origin's velocity v_W and the angular velocity omega_W (world),
  // the joint angles and rates, and the clock. omega_W, q, qd and time_s read
  // back exactly; T_WB and v_W pass through the COM frame and a quaternion and
  // read back to 1e-12 (measured 1e-16). Bullet's own base quaternion is rebuilt,
  // not recovered, so stepping on replays the original to rounding, not bit for
  // bit (tests/sim/restore_test.cc). Contact points kept between steps are
  // cleared, so what follows does not depend on the world's past; pending
  // torques and forces are dropped, and applied_torques() and ground_contact()
  // read zero until the next step. Throws std::invalid_argument on a wrong size
  // or a non-finite value.
  void set_state(double time_s, const Eigen::Isometry3d& T_WB, const Vec3& v_W, const Vec3& omega_W,
                 const Eigen::VectorXd& q, const Eigen::VectorXd& qd);

  // Held for the next step only.
  void set_joint_torques(const Eigen::VectorXd& tau);
  void set_joint_torque(int joint, double tau);
  void apply_external_force(int link, const Vec3& force_W, const Vec3& point_W);
  void step();

  Eigen::Isometry3d base_pose() const;   // URDF root link frame in world
  Vec3 base_velocity_W() const;          // of the root link frame's origin
  Vec3 base_omega_W() const;
  Eigen::VectorXd joint_positions() const;
  Eigen::VectorXd joint_velocities() const;
  Eigen::VectorXd applied_torques() const;  // as applied in the last step
  // One joint's entry of the three above, without a vector per call (the loop reads them every step).
  double joint_position(int joint) const;
  double joint_velocity(int joint) const;
  double applied_torque(int joint) const;
  Eigen::Isometry3d link_pose(int link) const;  // URDF link frame in world
  Vec3 link_position(int link) const;           // link_pose(link).translation(), the same numbers
  GroundContact ground_contact(int link) const;  // from the last step
  double terrain_height(double x_m, double y_m) const;  // sim::terrain_height of options().terrain

  // Bullet's own articulated-body dynamics, for cross-checks (fixed base, no
  // contacts; the world state is restored afterwards).
  Eigen::VectorXd forward_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& tau);
  Eigen::MatrixXd mass_matrix(const Eigen::VectorXd& q);
  Eigen::VectorXd bias_forces(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);  // C qd + G

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadsim::sim
