// The loop's per-step reads of the plant (issue 25): one joint at a time and a
// link's position alone give the numbers of the whole-vector and whole-pose
// reads bit for bit, so the truth read needs no vector and no rotation per foot.
#include <catch2/catch.hpp>

#include <string>

#include "app/config/run_config.h"
#include "sim/quadruped.h"
#include "test_paths.h"

using namespace quadsim;

namespace {

constexpr double kDropHeight_m = 0.48;  // the feet land within the run
constexpr int kSteps = 400;             // 0.4 s at 1 ms: falling, landing, settling

}  // namespace

TEST_CASE("sim: per-joint reads and link_position equal the vector reads and link_pose bit for bit", "[sim]") {
  for (const char* robot_file : {"robots/laikago/laikago.yaml", "robots/a1/a1.yaml"}) {
    const sim::RobotConfig robot = app::load_robot(test::source_dir() / robot_file);
    const RobotDescription description = sim::load_urdf(robot.urdf.path);
    sim::Quadruped quadruped(description, robot, sim::PhysicsOptions{});
    quadruped.reset(Vec3(0, 0, kDropHeight_m), robot.standing_pose_rad);
    const sim::PhysicsWorld& world = quadruped.physics();
    for (int step = 0; step < kSteps; ++step) {
      quadruped.step(RobotCommand{});
      INFO(robot_file << " step " << step);
      const Eigen::VectorXd q = world.joint_positions(), qd = world.joint_velocities(), tau = world.applied_torques();
      for (int j = 0; j < world.num_joints(); ++j) {
        CHECK(world.joint_position(j) == q[j]);
        CHECK(world.joint_velocity(j) == qd[j]);
        CHECK(world.applied_torque(j) == tau[j]);
      }
      // Every link: the feet take the short path (frame origin at the Bullet frame's), the others the pose.
      for (int link = 0; link < static_cast<int>(description.links.size()); ++link) {
        INFO("link " << description.links[static_cast<std::size_t>(link)].name);
        CHECK(world.link_position(link) == world.link_pose(link).translation());
      }
    }
  }
}
