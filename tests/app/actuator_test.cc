// The actuators between the controller and the joints (issue 26.3) and the
// joint faults (26.4): the DC-motor curve, the hybrid command, the command
// delay, the faults switching at their times, and the faults' input checks.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "app/config/faults.h"
#include "app/plant/quadruped_plant.h"
#include "app/config/run_config.h"
#include "core/input_error.h"
#include "sim/actuator.h"
#include "sim/terrain.h"
#include "input_error_of.h"
#include "test_paths.h"

using namespace quadsim;

using quadsim::test::input_error_of;

namespace {

// Torques computed in different orders agree to a few ulps of tens of N m.
constexpr double kArithmeticTolerance_Nm = 1e-12;

// The A1's published figures (robots/a1/a1.yaml), without friction.
sim::MotorParams a1_motor() { return {33.5, 21.0, 33.5, 0.0, 0.0}; }

const std::string kRobotLine = "robot: " + (test::source_dir() / "robots/laikago/laikago.yaml").string() + "\n";

}  // namespace

TEST_CASE("motor curve: the stall torque at rest, zero at the no-load speed, the line in between", "[actuator]") {
  const sim::MotorParams m = a1_motor();
  constexpr double kAsked_Nm = 100.0;  // more than the motor has, either way
  // At stall: the full torque both ways.
  CHECK(sim::motor_output_torque(m, kAsked_Nm, 0.0) == 33.5);
  CHECK(sim::motor_output_torque(m, -kAsked_Nm, 0.0) == -33.5);
  // At the no-load speed nothing is left to drive it faster; braking keeps the current limit.
  CHECK(std::abs(sim::motor_output_torque(m, kAsked_Nm, 21.0)) <= kArithmeticTolerance_Nm);
  CHECK(sim::motor_output_torque(m, -kAsked_Nm, 21.0) == -33.5);
  CHECK(std::abs(sim::motor_output_torque(m, -kAsked_Nm, -21.0)) <= kArithmeticTolerance_Nm);
  // In between, on the line: at a quarter, half and three quarters of the no-load speed.
  for (const double fraction : {0.25, 0.5, 0.75}) {
    const double qd = fraction * 21.0;
    CHECK(sim::motor_output_torque(m, kAsked_Nm, qd) == Approx(33.5 * (1.0 - fraction)).margin(kArithmeticTolerance_Nm));
    CHECK(sim::motor_output_torque(m, -kAsked_Nm, -qd) == Approx(-33.5 * (1.0 - fraction)).margin(kArithmeticTolerance_Nm));
    // Against the motion the windings brake, up to the current limit.
    CHECK(sim::motor_output_torque(m, -kAsked_Nm, qd) == -33.5);
  }
  // A torque inside the curve passes unchanged.
  CHECK(sim::motor_output_torque(m, 10.0, 5.0) == 10.0);
  // Past the no-load speed the windings can only brake.
  CHECK(sim::motor_output_torque(m, kAsked_Nm, 30.0) < 0.0);
  // A current limit below the stall torque flattens the curve's top.
  const sim::MotorParams limited{50.0, 20.0, 30.0, 0.0, 0.0};
  CHECK(sim::motor_output_torque(limited, kAsked_Nm, 0.0) == 30.0);
  CHECK(sim::motor_output_torque(limited, kAsked_Nm, 10.0) == Approx(25.0).margin(kArithmeticTolerance_Nm));
}

TEST_CASE("motor curve: the electrical figures give the DC motor's own torque at every speed", "[actuator]") {
  // Cheetah-Software's Mini Cheetah knee: kt 0.05 N m/A, R 0.173 ohm, gear 9.33, 24 V; a 40 A limit.
  constexpr double kKt = 0.05, kR = 0.173, kGear = 9.33, kV = 24.0, kI = 40.0;
  const sim::MotorParams m = sim::motor_from_electrical(kKt, kR, kGear, kV, kI);
  CHECK(m.torque_limit_Nm == Approx(kGear * kKt * kI));
  for (const double qd : {0.0, 5.0, 20.0, 40.0, 51.0}) {
    // Full voltage: i = (V - kt N qd) / R, at most the current limit, torque N kt i.
    const double i = std::min(kI, (kV - kKt * kGear * qd) / kR);
    CHECK(sim::motor_output_torque(m, 1e3, qd) == Approx(kGear * kKt * i).margin(1e-9));
  }
}

TEST_CASE("motor friction: Coulomb and viscous, against the motion, also when limp", "[actuator]") {
  const sim::MotorParams m{33.5, 21.0, 33.5, 0.2, 0.01};
  CHECK(sim::friction_torque(m, 10.0) == Approx(-0.2 - 0.1));
  CHECK(sim::friction_torque(m, -10.0) == Approx(0.2 + 0.1));
  CHECK(sim::friction_torque(m, 0.0) == 0.0);
  CHECK(sim::motor_output_torque(m, 5.0, 10.0) == Approx(5.0 - 0.3));
  // A torque factor scales the windings' torque, not the gearbox's friction.
  CHECK(sim::motor_output_torque(m, 5.0, 10.0, 0.5) == Approx(2.5 - 0.3));
}

TEST_CASE("hybrid command: tau_ff + kp (q_des - q) + kd (qd_des - qd), torques only unchanged to the bit", "[actuator]") {
  LegCommand c;
  c.tau = Vec3(1.0, -0.0, 3.0);
  c.q_des = Vec3(0.5, 0.0, 0.0);
  c.qd_des = Vec3(0.0, 0.0, 1.0);
  c.kp = Vec3(10.0, 0.0, 0.0);
  c.kd = Vec3(0.0, 0.0, 2.0);
  const Vec3 tau = sim::hybrid_torque(c, Vec3(0.25, 7.0, 0.0), Vec3(9.0, 9.0, 0.5));
  CHECK(tau[0] == 1.0 + 10.0 * 0.25);
  CHECK(tau[2] == 3.0 + 2.0 * 0.5);
  // A joint with no gains is its feed-forward torque itself: a -0 stays -0.
  CHECK(tau[1] == 0.0);
  CHECK(std::signbit(tau[1]));
}

TEST_CASE("latency FIFO: the command of exactly round(latency / dt) steps ago, zero before", "[actuator][latency]") {
  constexpr double kDt_s = 0.001;
  for (const double latency_s : {0.0, 0.0004, 0.0074, 0.02}) {
    const long n = std::lround(latency_s / kDt_s);
    sim::CommandDelay delay(static_cast<std::size_t>(n));
    for (long k = 0; k < 50; ++k) {
      RobotCommand c{};
      c[0].tau = Vec3::Constant(static_cast<double>(k + 1));
      const RobotCommand out = delay.push(c);
      CHECK(out[0].tau[0] == (k >= n ? static_cast<double>(k - n + 1) : 0.0));
    }
  }
}

namespace {

// The Laikago standing on flat ground with the scenario's actuators and faults.
struct PlantFixture {
  explicit PlantFixture(const std::vector<std::string>& overrides)
      : config(app::load_run_config(test::source_dir() / "configs/stand.yaml", overrides)),
        quadruped(app::load_quadruped(config, sim::build_terrain(config.terrain, config.seed))),
        plant(*quadruped, {}, config.estimation, config.seed, config.actuators, config.faults) {
    app::reset_to_start(*quadruped, config, "stand.yaml");
  }
  app::RunConfig config;
  std::unique_ptr<sim::Quadruped> quadruped;
  app::QuadrupedPlant plant;
};

constexpr std::size_t kKnee = 2, kHip = 1;
// A small torque on every joint: the robot barely moves in 40 ms, the switching shows.
RobotCommand constant_command() {
  RobotCommand c{};
  for (LegCommand& l : c) l.tau = Vec3(1.0, 2.0, 3.0);
  return c;
}

}  // namespace

TEST_CASE("latency in the plant: the applied torque follows the command round(latency / dt) steps later", "[actuator][latency]") {
  PlantFixture f({"actuators.latency_s=0.005"});
  constexpr long kCommandFrom = 10, kDelay = 5;
  for (long k = 0; k < 30; ++k) {
    RobotCommand c{};
    if (k >= kCommandFrom) c = constant_command();
    f.plant.step(c);
    CHECK(f.plant.state().legs[0].tau[kKnee] == (k >= kCommandFrom + kDelay ? 3.0 : 0.0));
  }
}

TEST_CASE("joint faults: limp, locked and torque_factor switch on and off at their times", "[actuator][faults]") {
  for (const char* model : {"ideal", "motor"}) {
    CAPTURE(model);
    PlantFixture f({std::string("actuators.model=") + model,
                    "faults=[{t_s: 0.010, duration_s: 0.010, joint: FR_knee, type: limp},"
                    " {t_s: 0.005, duration_s: 0.010, joint: FR_hip, type: torque_factor, value: 0.5},"
                    " {t_s: 0.020, duration_s: 0.010, joint: FL_knee, type: locked}]"});
    const bool motor = std::string(model) == "motor";
    const auto motors = f.quadruped->config().motor->joint_motors();
    const sim::MotorParams& knee = motors[kKnee];
    const sim::MotorParams& hip = motors[kHip];
    double lock_q = NAN;
    for (long k = 0; k < 40; ++k) {
      const double t = 1e-3 * static_cast<double>(k);
      CAPTURE(t);
      const RobotState before = f.plant.state();
      f.plant.step(constant_command());
      const RobotState after = f.plant.state();
      const double qd_fr_knee = before.legs[0].qd[kKnee], qd_fr_hip = before.legs[0].qd[kHip];
      // FR knee: limp on [10, 20) ms: no torque (with a motor, its gearbox friction only).
      const bool limp = k >= 10 && k < 20;
      const double fr_knee = motor ? (limp ? sim::friction_torque(knee, qd_fr_knee) : sim::motor_output_torque(knee, 3.0, qd_fr_knee))
                                   : (limp ? 0.0 : 3.0);
      CHECK(after.legs[0].tau[kKnee] == Approx(fr_knee).margin(kArithmeticTolerance_Nm));
      // FR hip: half its torque on [5, 15) ms.
      const double factor = k >= 5 && k < 15 ? 0.5 : 1.0;
      const double fr_hip = motor ? sim::motor_output_torque(hip, 2.0, qd_fr_hip, factor) : 2.0 * factor;
      CHECK(after.legs[0].tau[kHip] == Approx(fr_hip).margin(kArithmeticTolerance_Nm));
      // FL knee: locked on [20, 30) ms, about the angle it had at 20 ms.
      const double q = before.legs[1].q[kKnee], qd = before.legs[1].qd[kKnee];
      if (k == 20) lock_q = q;
      const bool locked = k >= 20 && k < 30;
      const double fl_knee = locked ? app::QuadrupedPlant::kLockedKp_Nm_per_rad * (lock_q - q) -
                                          app::QuadrupedPlant::kLockedKd_Nms_per_rad * qd
                                    : (motor ? sim::motor_output_torque(knee, 3.0, qd) : 3.0);
      CHECK(after.legs[1].tau[kKnee] == Approx(fl_knee).margin(kArithmeticTolerance_Nm));
    }
    // The record: each fault's first step and the end of its last.
    const std::vector<app::FaultRecord>& r = f.plant.fault_records();
    REQUIRE(r.size() == 3);
    CHECK(*r[0].first_s == Approx(0.010));
    CHECK(*r[0].last_s == Approx(0.020));
    CHECK(*r[1].first_s == Approx(0.005));
    CHECK(*r[2].last_s == Approx(0.030));
  }
}

TEST_CASE("bad fault and actuator entries: one line naming file, key, value and what was expected", "[actuator][bad-input]") {
  const auto load = [](const std::string& yaml) {
    return input_error_of([&] { app::load_run_config_text(kRobotLine + yaml, "run.yaml"); });
  };
  // A joint the robot does not have: the list of its joints.
  std::string msg = load("faults: [{t_s: 1, joint: FR_elbow, type: limp}]");
  CHECK_THAT(msg, Catch::StartsWith("run.yaml: faults[0].joint: value 'FR_elbow' is not a leg joint of") &&
                      Catch::Contains("expected one of FR_abduction, FR_hip, FR_knee,"));
  // Neither a joint nor a sensor, or both.
  msg = load("faults: [{t_s: 1, type: limp}]");
  CHECK_THAT(msg, Catch::StartsWith("run.yaml: faults[0].joint: missing") && Catch::Contains("expected exactly one of joint"));
  msg = load("faults: [{t_s: 1, joint: FR_knee, sensor: imu, type: limp}]");
  CHECK_THAT(msg, Catch::StartsWith("run.yaml: faults[0].sensor: value 'imu' beside joint 'FR_knee'"));
  // An unknown sensor.
  msg = load("faults: [{t_s: 1, sensor: lidar, type: imu_bias}]");
  CHECK_THAT(msg, Catch::StartsWith("run.yaml: faults[0].sensor: value 'lidar', expected imu, FR_contact"));
  // The type must fit the target.
  msg = load("faults: [{t_s: 1, sensor: imu, type: limp}]");
  CHECK_THAT(msg, Catch::StartsWith("run.yaml: faults[0].type: value limp does not fit sensor imu; expected imu_bias"));
  msg = load("faults: [{t_s: 1, joint: FR_knee, type: contact_stuck_on}]");
  CHECK_THAT(msg, Catch::StartsWith("run.yaml: faults[0].type: value contact_stuck_on does not fit a joint; expected limp,"));
  msg = load("faults: [{t_s: 1, sensor: RL_contact, type: imu_bias}]");
  CHECK_THAT(msg, Catch::Contains("expected contact_stuck_on or contact_stuck_off"));
  // A torque factor is a fraction of the torque.
  msg = load("faults: [{t_s: 1, joint: FR_knee, type: torque_factor, value: 1.5}]");
  CHECK_THAT(msg, Catch::StartsWith("run.yaml: faults[0].value: value 1.5 for torque_factor, expected in [0, 1]"));
  // A second entry is named by its index; a --set one names the command line.
  msg = load("faults: [{t_s: 1, joint: FR_knee, type: limp}, {t_s: 2, joint: FR_knee, type: encoder_freez}]");
  CHECK_THAT(msg, Catch::Contains("faults[1].type") && Catch::Contains("encoder_freez"));
  msg = input_error_of([&] {
    app::load_run_config_text(kRobotLine, "run.yaml", {"faults=[{t_s: 1, joint: knee, type: limp}]"});
  });
  CHECK_THAT(msg, Catch::StartsWith("command line: --set faults[0].joint: value 'knee'"));
  // The low-level loop runs at the physics rate divided by a whole number.
  msg = load("actuators: {loop_rate_hz: 10000}");
  CHECK_THAT(msg, Catch::StartsWith("run.yaml: actuators.loop_rate_hz: value 10000 Hz is not the physics rate 1000 Hz"));
  msg = load("actuators: {loop_rate_hz: 300}");
  CHECK_THAT(msg, Catch::StartsWith("run.yaml: actuators.loop_rate_hz: value 300 Hz"));
  CHECK_NOTHROW(app::load_run_config_text(kRobotLine + "actuators: {loop_rate_hz: 500}", "run.yaml"));
  // Every message is one line.
  CHECK(msg.find('\n') == std::string::npos);
}
