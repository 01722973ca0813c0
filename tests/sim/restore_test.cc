// Restoring a state: PhysicsWorld::set_state reads back what was set, and a
// Laikago restored from a state it passed through replays what followed.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <vector>

#include "app/config/run_config.h"
#include "controllers/stand_controller.h"
#include "sim/quadruped.h"
#include "test_paths.h"

using namespace quadsim;

namespace {

constexpr double kDropHeight_m = 0.48;
constexpr int kRunSteps = 600;     // 0.6 s at the default 1 ms
constexpr int kRestoreStep = 300;  // the state after 0.3 s is restored
// The pose and the origin's velocity pass through the root's COM frame and a
// quaternion on the way in and out: rounding, nothing more.
constexpr double kReadbackTolerance = 1e-12;
// Replay bounds, 50 to 100 times the largest difference measured over the 0.3 s
// after the restore (Bullet 3.24, double; the limp fall's, the standing run's are smaller):
// base position 1.2e-14 m (standing 8.2e-17), joint angle 1.1e-12 rad (4.4e-16),
// joint rate 2.0e-10 rad/s (6.5e-14), orientation 2.7e-14 rad (2.3e-16). The
// replay is not bit-identical because a RobotState cannot carry Bullet's own base
// quaternion: set_state rebuilds it from R_WB (and the COM offset), and it lands
// within 1.1e-16 of the original, not on it; contact dynamics then grow that
// rounding. Bullet's contact caches play no part: multibody contacts are not warm
// started (SOLVER_USE_ARTICULATED_WARMSTARTING is off), and the replay in a fresh
// world is bit-identical to the one in the reused world. Were contacts warm started,
// the standing replay would differ by 5e-9 rad in the joints and 4e-6 rad/s in
// their rates, far outside these bounds.
constexpr double kReplayPosition_m = 1e-12;
constexpr double kReplayAngle_rad = 1e-10;
constexpr double kReplayRate = 1e-8;  // m/s, rad/s

// The robot under a controller that reads the state only: joint PD to the
// standing pose, or no torque at all (a limp fall).
struct Rig {
  sim::RobotConfig robot;
  RobotDescription description;
  sim::Quadruped quadruped;
  StandController controller;
  bool limp;
  explicit Rig(bool limp_legs)
      : robot(app::load_robot(test::source_dir() / "robots/laikago/laikago.yaml")),
        description(sim::load_urdf(robot.urdf.path)),
        quadruped(description, robot, sim::PhysicsOptions{}),
        controller(robot.standing_pose_rad, StandGains{}),
        limp(limp_legs) {
    quadruped.reset(Vec3(0, 0, kDropHeight_m), robot.standing_pose_rad);
  }
  std::vector<RobotState> run(int steps) {
    std::vector<RobotState> out;
    for (int i = 0; i < steps; ++i) {
      quadruped.step(limp ? RobotCommand{} : controller.compute(quadruped.state(), Command{}).torques);
      out.push_back(quadruped.state());
    }
    return out;
  }
};

// The largest difference of each restorable channel between two runs, over every step.
struct Difference {
  double time_s = 0.0, p_m = 0.0, R_rad = 0.0, v_mps = 0.0, omega_rps = 0.0, q_rad = 0.0, qd_rps = 0.0;
};

std::ostream& operator<<(std::ostream& os, const Difference& d) {
  return os << "time " << d.time_s << " s, base position " << d.p_m << " m, orientation " << d.R_rad
            << " rad, velocity " << d.v_mps << " m/s, angular velocity " << d.omega_rps << " rad/s, joint angle "
            << d.q_rad << " rad, joint rate " << d.qd_rps << " rad/s";
}

Difference max_difference(const std::vector<RobotState>& a, const std::vector<RobotState>& b) {
  REQUIRE(a.size() == b.size());
  Difference m;
  for (std::size_t i = 0; i < a.size(); ++i) {
    m.time_s = std::max(m.time_s, std::abs(a[i].time_s - b[i].time_s));
    m.p_m = std::max(m.p_m, (a[i].base.p_W - b[i].base.p_W).cwiseAbs().maxCoeff());
    m.R_rad = std::max(m.R_rad, a[i].base.R_WB.angularDistance(b[i].base.R_WB));
    m.v_mps = std::max(m.v_mps, (a[i].base.v_W - b[i].base.v_W).cwiseAbs().maxCoeff());
    m.omega_rps = std::max(m.omega_rps, (a[i].base.omega_W - b[i].base.omega_W).cwiseAbs().maxCoeff());
    for (Leg leg : kAllLegs) {
      const LegState& la = a[i].legs[index(leg)];
      const LegState& lb = b[i].legs[index(leg)];
      m.q_rad = std::max(m.q_rad, (la.q - lb.q).cwiseAbs().maxCoeff());
      m.qd_rps = std::max(m.qd_rps, (la.qd - lb.qd).cwiseAbs().maxCoeff());
    }
  }
  return m;
}

// Every restorable channel of every step equal, bit for bit.
bool identical(const std::vector<RobotState>& a, const std::vector<RobotState>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].time_s != b[i].time_s || a[i].base.p_W != b[i].base.p_W ||
        a[i].base.R_WB.coeffs() != b[i].base.R_WB.coeffs() || a[i].base.v_W != b[i].base.v_W ||
        a[i].base.omega_W != b[i].base.omega_W)
      return false;
    for (Leg leg : kAllLegs)
      if (a[i].legs[index(leg)].q != b[i].legs[index(leg)].q || a[i].legs[index(leg)].qd != b[i].legs[index(leg)].qd)
        return false;
  }
  return true;
}

}  // namespace

TEST_CASE("PhysicsWorld::set_state reads back pose, twist, joints and time", "[restore]") {
  Rig rig(false);
  sim::PhysicsWorld& physics = rig.quadruped.physics();
  const int n = physics.num_joints();
  Eigen::Isometry3d T_WB = Eigen::Isometry3d::Identity();
  T_WB.linear() = Eigen::AngleAxisd(0.7, Vec3(1.0, -2.0, 3.0).normalized()).toRotationMatrix();
  T_WB.translation() = Vec3(0.3, -0.2, 0.45);
  const Vec3 v_W(0.4, -0.3, 0.2);
  const Vec3 omega_W(0.5, -0.7, 1.1);
  Eigen::VectorXd q(n), qd(n);
  for (int j = 0; j < n; ++j) {
    q[j] = 0.05 * (j - n / 2);
    qd[j] = 0.3 * (j - n / 2) + 0.1;
  }
  const double time_s = 1.234;
  physics.set_state(time_s, T_WB, v_W, omega_W, q, qd);

  const Eigen::Isometry3d T_back = physics.base_pose();
  INFO("pose error " << (T_back.matrix() - T_WB.matrix()).cwiseAbs().maxCoeff() << ", velocity error "
                     << (physics.base_velocity_W() - v_W).cwiseAbs().maxCoeff() << " m/s");
  CHECK((T_back.matrix() - T_WB.matrix()).cwiseAbs().maxCoeff() < kReadbackTolerance);
  CHECK((physics.base_velocity_W() - v_W).cwiseAbs().maxCoeff() < kReadbackTolerance);
  // These are stored as given.
  CHECK(physics.base_omega_W() == omega_W);
  CHECK(physics.joint_positions() == q);
  CHECK(physics.joint_velocities() == qd);
  CHECK(physics.time_s() == time_s);

  CHECK_THROWS_AS(physics.set_state(time_s, T_WB, v_W, omega_W, q.head(n - 1), qd), std::invalid_argument);
  Eigen::VectorXd bad = qd;
  bad[0] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(physics.set_state(time_s, T_WB, v_W, omega_W, q, bad), std::invalid_argument);
}

TEST_CASE("Quadruped::set_state restores a RobotState and clears the last step's outputs", "[restore]") {
  Rig rig(false);
  const RobotState s = rig.run(kRestoreStep).back();
  rig.run(kRestoreStep);
  rig.quadruped.set_state(s);
  const RobotState back = rig.quadruped.state();
  INFO("restored vs remembered: " << max_difference({s}, {back}));
  CHECK(back.time_s == s.time_s);
  CHECK((back.base.p_W - s.base.p_W).cwiseAbs().maxCoeff() < kReadbackTolerance);
  CHECK(back.base.R_WB.angularDistance(s.base.R_WB) < kReadbackTolerance);
  CHECK((back.base.v_W - s.base.v_W).cwiseAbs().maxCoeff() < kReadbackTolerance);
  CHECK(back.base.omega_W == s.base.omega_W);
  for (Leg leg : kAllLegs) {
    CHECK(back.legs[index(leg)].q == s.legs[index(leg)].q);
    CHECK(back.legs[index(leg)].qd == s.legs[index(leg)].qd);
    // Standing, every foot touched the ground in the last step; no step has followed the restore.
    CHECK(s.legs[index(leg)].contact);
    CHECK_FALSE(back.legs[index(leg)].contact);
    CHECK(back.legs[index(leg)].tau == Vec3::Zero());
  }
}

TEST_CASE("a restored state replays what followed it, within rounding, and independent of the world's past",
          "[restore][closed-loop]") {
  for (const bool limp : {false, true}) {
    SECTION(limp ? "limp fall" : "standing under joint PD") {
      Rig original(limp);
      const RobotState remembered = original.run(kRestoreStep).back();
      const std::vector<RobotState> after = original.run(kRunSteps - kRestoreStep);

      original.quadruped.set_state(remembered);
      const std::vector<RobotState> replay = original.run(kRunSteps - kRestoreStep);
      const Difference d = max_difference(after, replay);
      INFO("replay vs original over " << (kRunSteps - kRestoreStep) << " steps: " << d);
      CHECK(d.time_s == 0.0);
      CHECK(d.p_m < kReplayPosition_m);
      CHECK(d.R_rad < kReplayAngle_rad);
      CHECK(d.q_rad < kReplayAngle_rad);
      CHECK(d.v_mps < kReplayRate);
      CHECK(d.omega_rps < kReplayRate);
      CHECK(d.qd_rps < kReplayRate);

      // A world that never ran before the restore gives the same bits.
      Rig fresh(limp);
      fresh.quadruped.set_state(remembered);
      const std::vector<RobotState> fresh_replay = fresh.run(kRunSteps - kRestoreStep);
      INFO("fresh world vs reused world: " << max_difference(replay, fresh_replay));
      CHECK(identical(replay, fresh_replay));
    }
  }
}
