// Closed loop: the Laikago dropped from 0.48 m stands under joint PD.
#include <catch2/catch.hpp>

#include <cmath>

#include "app/config/run_config.h"
#include "core/rotation.h"
#include "controllers/stand_controller.h"
#include "sim/quadruped.h"
#include "test_paths.h"

using namespace quadsim;

namespace {

constexpr double kDropHeight_m = 0.48;
constexpr double kSettle_s = 1.0;
constexpr double kDuration_s = 10.0;
// Issue 2's acceptance bounds.
constexpr double kHeightBand_m = 0.005;
constexpr double kMaxTilt_rad = 1.0 * M_PI / 180.0;
constexpr double kMaxFootSlide_m = 0.002;
// Contact forces are reconstructed from solver impulses: 1 % of the weight.
constexpr double kForceBalanceFraction = 0.01;

struct Standing {
  sim::RobotConfig robot;
  RobotDescription description;
  sim::Quadruped quadruped;
  StandController controller;
  explicit Standing(const std::filesystem::path& yaml)
      : robot(app::load_robot(yaml)),
        description(sim::load_urdf(robot.urdf.path)),
        quadruped(description, robot, sim::PhysicsOptions{}),
        controller(robot.standing_pose_rad, StandGains{}) {
    quadruped.reset(Vec3(0, 0, kDropHeight_m), robot.standing_pose_rad);
  }
  RobotState step() {
    const RobotState s = quadruped.state();
    quadruped.step(controller.compute(s, Command{}).torques);
    return quadruped.state();
  }
};

}  // namespace

TEST_CASE("Laikago stands for 10 s: height band, tilt, no sliding", "[closed-loop][stand]") {
  Standing st(test::source_dir() / "robots/laikago/laikago.yaml");
  RobotState s;
  while (st.quadruped.time_s() < kSettle_s - 1e-9) s = st.step();
  const double settled_height = s.base.p_W.z();
  PerLeg<Vec3> feet0;
  for (Leg leg : kAllLegs) feet0[index(leg)] = s.legs[index(leg)].p_foot_W;
  double max_height_dev = 0.0, max_tilt = 0.0, max_slide = 0.0;
  while (st.quadruped.time_s() < kDuration_s - 1e-9) {
    s = st.step();
    max_height_dev = std::max(max_height_dev, std::abs(s.base.p_W.z() - settled_height));
    max_tilt = std::max(max_tilt, tilt(s.base.R_WB.toRotationMatrix()));
    for (Leg leg : kAllLegs) {
      max_slide = std::max(max_slide, (s.legs[index(leg)].p_foot_W - feet0[index(leg)]).head<2>().norm());
      REQUIRE(s.legs[index(leg)].contact);
    }
  }
  INFO("settled height " << settled_height << " m, max deviation " << max_height_dev << " m, max tilt "
                         << max_tilt << " rad, max foot slide " << max_slide << " m");
  CHECK(settled_height > 0.4);
  CHECK(max_height_dev < kHeightBand_m);
  CHECK(max_tilt < kMaxTilt_rad);
  CHECK(max_slide < kMaxFootSlide_m);
}

TEST_CASE("ground forces carry the weight and oppose a horizontal push", "[closed-loop][contact]") {
  Standing st(test::source_dir() / "robots/laikago/laikago.yaml");
  while (st.quadruped.time_s() < 2.0) st.step();
  const double weight = st.description.total_mass_kg() * kGravity;
  auto total_force = [&] {
    Vec3 f = Vec3::Zero();
    for (const LegState& ls : st.quadruped.state().legs) f += ls.f_contact_W;
    return f;
  };
  Vec3 f = total_force();
  INFO("total ground force at rest " << f.transpose() << " N, weight " << weight << " N");
  CHECK(std::abs(f.z() - weight) < kForceBalanceFraction * weight);
  CHECK(f.head<2>().norm() < kForceBalanceFraction * weight);

  // A steady 30 N push along +y at the COM. The robot sways on its PD legs, so compare the
  // time-averaged ground force (momentum changes average out over 2 s) with the push.
  const Vec3 push(0.0, 30.0, 0.0);
  for (int i = 0; i < 1000; ++i) {
    st.quadruped.push(push, Vec3::Zero());
    st.step();
  }
  Vec3 mean = Vec3::Zero();
  constexpr int kAveragingSteps = 2000;
  for (int i = 0; i < kAveragingSteps; ++i) {
    st.quadruped.push(push, Vec3::Zero());
    st.step();
    mean += total_force() / kAveragingSteps;
  }
  INFO("mean ground force under push " << mean.transpose() << " N");
  CHECK(std::abs(mean.y() + push.y()) < kForceBalanceFraction * weight);
}

TEST_CASE("PyBullet Laikago stands too", "[closed-loop][stand][shared]") {
  test::require_shared("robots/laikago-pybullet/laikago_toes_zup.urdf");
  Standing st(test::source_dir() / "tests/data/laikago_pybullet.yaml");
  RobotState s;
  while (st.quadruped.time_s() < 3.0) s = st.step();
  INFO("base height " << s.base.p_W.z() << " m");
  CHECK(s.base.p_W.z() > 0.4);
  CHECK(tilt(s.base.R_WB.toRotationMatrix()) < kMaxTilt_rad);
}
