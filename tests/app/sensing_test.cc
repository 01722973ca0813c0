// The sensors (app/plant/sensors.h), the kalman estimator (app/plant/state_estimator.h)
// and the plant's sensing side (app/plant/quadruped_plant.h): the filter on a
// hand-made trajectory with known truth, the sensor faults' times, seeded
// noise, the truth unchanged by ideal sensors, bad config values, and the
// trot on the estimate.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "app/plant/quadruped_plant.h"
#include "app/config/run_config.h"
#include "app/plant/sensors.h"
#include "app/plant/state_estimator.h"
#include "closed_loop_run.h"
#include "controllers/leg/chain_leg.h"
#include "core/input_error.h"
#include "core/rotation.h"
#include "input_error_of.h"
#include "test_paths.h"
#include "laikago_figures.h"

using namespace quadsim;

using quadsim::test::input_error_of;

namespace {

constexpr double kDt_s = 0.001;

PerLeg<std::array<std::string, kJointsPerLeg>> joint_names() {
  PerLeg<std::array<std::string, kJointsPerLeg>> n;
  for (Leg leg : kAllLegs) n[index(leg)] = {std::string(name(leg)) + "_hip_joint", std::string(name(leg)) + "_upper_leg_joint",
                                            std::string(name(leg)) + "_lower_leg_joint"};
  return n;
}

// A moving robot for the sensors: joints on sines, the base accelerating and turning, RL in contact, RR not.
RobotState synthetic_truth(long k) {
  RobotState s;
  s.time_s = k * kDt_s;
  const double t = s.time_s;
  s.base.p_W = Vec3(0.2 * t, 0.0, 0.45);
  s.base.v_W = Vec3(0.2 + 0.1 * std::sin(3.0 * t), 0.0, 0.0);
  s.base.R_WB = Quat(Eigen::AngleAxisd(0.3 * t, Vec3::UnitZ()));
  s.base.omega_W = Vec3(0.0, 0.0, 0.3);
  for (Leg leg : kAllLegs)
    for (int j = 0; j < 3; ++j) {
      s.legs[index(leg)].q[j] = 0.5 * std::sin(2.0 * t + j + index(leg));
      s.legs[index(leg)].qd[j] = std::cos(2.0 * t + j + index(leg));
    }
  s.legs[index(Leg::RR)].contact = false;
  s.legs[index(Leg::RL)].contact = true;
  s.legs[index(Leg::RL)].f_contact_W = Vec3(0.0, 0.0, 80.0);
  return s;
}

app::FaultConfig fault(app::FaultType type, double t_s, double duration_s, std::string joint, std::string sensor, double value = 0.0) {
  app::FaultConfig f;
  f.type = type;
  f.t_s = t_s;
  f.duration_s = duration_s;
  f.joint = std::move(joint);
  f.sensor = std::move(sensor);
  f.value = value;
  return f;
}

app::SensorsConfig noisy_sensors() {
  app::SensorsConfig c;
  c.imu.accelerometer.noise_density_mps2_per_sqrt_hz = 2e-3;
  c.imu.accelerometer.bias_random_walk_mps3_per_sqrt_hz = 1e-4;
  c.imu.gyroscope.noise_density_rps_per_sqrt_hz = 2e-4;
  c.imu.gyroscope.bias_random_walk_rps2_per_sqrt_hz = 1e-5;
  c.encoders.counts_per_rev = 16384;
  c.encoders.angle_noise_rad = 1e-4;
  c.encoders.rate_noise_rps = 0.01;
  c.contact.type = app::ContactSensorType::kThreshold;
  c.contact.force_noise_N = 2.0;
  return c;
}

std::vector<app::SensorReadings> record(app::SensorSuite& suite, long steps) {
  std::vector<app::SensorReadings> out;
  for (long k = 0; k < steps; ++k) out.push_back(suite.read(synthetic_truth(k)));
  return out;
}

bool same_bytes(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0; }

}  // namespace

TEST_CASE("kalman filter: a constant-velocity body with planted feet and known IMU readings converges to the truth",
          "[estimator]") {
  // The body moves at 0.112 m/s, level, over four planted feet (the joints from
  // the legs' inverse kinematics); the IMU reads gravity only. The filter starts
  // believing it is at rest.
  const Vec3 v_W(0.1, 0.05, 0.0);
  const Vec3 p0_W(0.0, 0.0, 0.42);
  const Vec3 q_stand(0.0, 0.07, -0.59);
  PerLeg<LegChainParams> params;
  PerLeg<Vec3> feet_W;
  for (Leg leg : kAllLegs) {
    params[index(leg)] = laikago_leg_params(leg);
    feet_W[index(leg)] = p0_W + params[index(leg)].p_BH + ChainLeg(params[index(leg)]).foot_position(q_stand);
  }
  const double ground_z_W = feet_W[0].z();  // foot radius 0: the toe centres are on the ground
  app::EstimatorConfig config;
  config.type = app::EstimatorType::kKalman;
  app::KalmanEstimator filter(config, params, 0.0, kDt_s);
  const auto truth_at = [&](long k) {
    RobotState s;
    s.time_s = k * kDt_s;
    s.base.p_W = p0_W + v_W * s.time_s;
    s.base.v_W = v_W;
    for (Leg leg : kAllLegs) {
      const ChainLeg model(params[index(leg)]);
      LegState& ls = s.legs[index(leg)];
      ls.q = model.inverse_kinematics(feet_W[index(leg)] - s.base.p_W - model.params().p_BH, KneeBranch::kBackward);
      ls.qd = model.joint_rates_from_foot_velocity(ls.q, -v_W);
      ls.contact = true;
      ls.p_foot_W = feet_W[index(leg)];
    }
    return s;
  };
  RobotState start = truth_at(0);
  start.base.v_W = Vec3::Zero();  // wrong by 0.112 m/s
  filter.reset(start, ground_z_W);
  // Converged within 0.2 s (the velocity measurement's gain is ~0.06 per step:
  // a time constant of ~20 steps) and then stays with the truth to rounding.
  constexpr long kConvergedStep = 200;
  constexpr double kVelocityTol_mps = 1e-4;   // 0.1 % of the initial error
  constexpr double kPositionTol_m = 2e-3;     // the distance covered before converging, mostly corrected by the feet
  constexpr double kAttitudeTol_rad = 1e-9;   // level and not turning: gravity keeps it exact
  constexpr long kSteps = 1000;
  double max_v_err = 0.0, max_p_err = 0.0;
  for (long k = 1; k <= kSteps; ++k) {
    const RobotState truth = truth_at(k);
    app::SensorReadings r;
    r.time_s = truth.time_s;
    r.imu.accel_B = Vec3(0.0, 0.0, kGravity);
    r.imu.gyro_B = Vec3::Zero();
    for (Leg leg : kAllLegs) {
      r.legs[index(leg)].q = truth.legs[index(leg)].q;
      r.legs[index(leg)].qd = truth.legs[index(leg)].qd;
      r.legs[index(leg)].contact = true;
    }
    filter.update(r);
    if (k >= kConvergedStep) {
      max_v_err = std::max(max_v_err, (filter.base().v_W - v_W).norm());
      max_p_err = std::max(max_p_err, (filter.base().p_W - truth.base.p_W).norm());
    }
  }
  INFO("after " << kConvergedStep << " steps: max velocity error " << max_v_err << " m/s, max position error " << max_p_err << " m");
  CHECK(max_v_err < kVelocityTol_mps);
  CHECK(max_p_err < kPositionTol_m);
  CHECK(Eigen::AngleAxisd(filter.base().R_WB).angle() < kAttitudeTol_rad);
}

TEST_CASE("kalman filter: the attitude filter removes a tilt error at its gain's rate, yaw held by the gyro", "[estimator]") {
  app::EstimatorConfig config;
  config.attitude_gain_per_s = 2.0;
  PerLeg<LegChainParams> params;
  for (Leg leg : kAllLegs) params[index(leg)] = laikago_leg_params(leg);
  app::KalmanEstimator filter(config, params, 0.0, kDt_s);
  RobotState start;
  start.base.p_W = Vec3(0.0, 0.0, 0.42);
  constexpr double kTiltError_rad = 0.05, kYaw_rad = 0.3;
  // The truth: level at yaw 0.3 rad, at rest. The filter starts tilted by 0.05 rad.
  const Quat truth(Eigen::AngleAxisd(kYaw_rad, Vec3::UnitZ()));
  start.base.R_WB = truth * Quat(Eigen::AngleAxisd(kTiltError_rad, Vec3(1.0, 1.0, 0.0).normalized()));
  filter.reset(start, 0.0);
  app::SensorReadings r;
  r.imu.accel_B = Vec3(0.0, 0.0, kGravity);  // level: gravity along body z
  for (Leg leg : kAllLegs) r.legs[index(leg)].valid = {false, false, false};  // no leg says anything
  constexpr double kSeconds = 3.0;
  for (long k = 0; k < std::lround(kSeconds / kDt_s); ++k) filter.update(r);
  const Vec3 rpy = rpy_from_rotation(filter.base().R_WB.toRotationMatrix());
  // Decays as exp(-gain t): 0.05 * exp(-6) = 1.2e-4 rad; the small-angle error term allows a little more.
  constexpr double kTiltTol_rad = 2e-4;
  constexpr double kYawTol_rad = 0.02;  // the tilt's correction turns about a tilted axis, moving yaw a little
  INFO("roll " << rpy.x() << ", pitch " << rpy.y() << ", yaw " << rpy.z());
  CHECK(std::abs(rpy.x()) < kTiltTol_rad);
  CHECK(std::abs(rpy.y()) < kTiltTol_rad);
  CHECK(std::abs(rpy.z() - kYaw_rad) < kYawTol_rad);
}

TEST_CASE("sensor faults: each switches on and off at its times", "[sensors][faults]") {
  using app::FaultType;
  const double on_s = 0.1, duration_s = 0.1;
  const std::vector<app::FaultConfig> faults = {
      fault(FaultType::kEncoderFreeze, on_s, duration_s, "FR_upper_leg_joint", ""),
      fault(FaultType::kEncoderDropout, on_s, duration_s, "FL_lower_leg_joint", ""),
      fault(FaultType::kImuBias, on_s, duration_s, "", "imu", 0.05),
      fault(FaultType::kContactStuckOn, on_s, duration_s, "", "RR_contact"),
      fault(FaultType::kContactStuckOff, on_s, duration_s, "", "RL_contact"),
      fault(FaultType::kLimp, 0.0, 1.0, "FR_lower_leg_joint", ""),  // an actuator fault: not the sensors'
  };
  app::SensorSuite suite(app::SensorsConfig{}, joint_names(), faults, 0, kDt_s);
  constexpr long kSteps = 300;
  double frozen_q = 0.0;
  for (long k = 0; k < kSteps; ++k) {
    const RobotState truth = synthetic_truth(k);
    const app::SensorReadings r = suite.read(truth);
    const bool on = app::acting(faults[0], truth.time_s);
    INFO("t = " << truth.time_s << " s, fault " << (on ? "on" : "off"));
    const app::LegReading& fr = r.legs[index(Leg::FR)];
    const app::LegReading& fl = r.legs[index(Leg::FL)];
    if (on && k == std::lround(on_s / kDt_s)) frozen_q = truth.legs[index(Leg::FR)].q[1];
    // encoder_freeze: the hip holds the angle of the fault's first step, still flagged valid.
    CHECK(fr.q[1] == (on ? frozen_q : truth.legs[index(Leg::FR)].q[1]));
    CHECK(fr.valid[1]);
    CHECK(fr.q[2] == truth.legs[index(Leg::FR)].q[2]);  // the limp fault leaves the encoders alone
    // encoder_dropout: the knee repeats its last reading before the fault, flagged invalid.
    CHECK(fl.valid[2] == !on);
    if (!on) CHECK(fl.q[2] == truth.legs[index(Leg::FL)].q[2]);
    else CHECK(fl.q[2] == synthetic_truth(std::lround(on_s / kDt_s) - 1).legs[index(Leg::FL)].q[2]);
    // imu_bias: every gyro axis off by the value.
    const Vec3 gyro_true = truth.base.R_WB.conjugate() * truth.base.omega_W;
    CHECK((r.imu.gyro_B - gyro_true - (on ? Vec3::Constant(0.05) : Vec3::Zero())).norm() < 1e-12);
    // contact_stuck_on / _off against RR out of contact and RL in it.
    CHECK(r.legs[index(Leg::RR)].contact == on);
    CHECK(r.legs[index(Leg::RL)].contact == !on);
  }
}

TEST_CASE("sensor faults: a target that is no joint or sensor of the robot is an InputError naming it", "[sensors][faults]") {
  const auto make = [](app::FaultConfig f) { app::SensorSuite(app::SensorsConfig{}, joint_names(), {f}, 0, kDt_s, "scenario.yaml"); };
  const std::string joint = input_error_of([&] { make(fault(app::FaultType::kEncoderFreeze, 1.0, 1.0, "FR_elbow", "")); });
  CHECK_THAT(joint, Catch::Contains("scenario.yaml") && Catch::Contains("faults[0].joint") && Catch::Contains("FR_elbow") &&
                        Catch::Contains("FR_hip_joint"));
  const std::string sensor = input_error_of([&] { make(fault(app::FaultType::kContactStuckOn, 1.0, 1.0, "", "imu")); });
  CHECK_THAT(sensor, Catch::Contains("faults[0].sensor") && Catch::Contains("'imu'") && Catch::Contains("FR_contact"));
  CHECK(std::count(sensor.begin(), sensor.end(), '\n') == 0);
}

TEST_CASE("sensor noise: seeded, the same bytes twice, each sensor's draws its own", "[sensors][determinism]") {
  const auto suite = [](const app::SensorsConfig& c, unsigned seed) {
    return app::SensorSuite(c, joint_names(), {}, seed, kDt_s);
  };
  constexpr long kSteps = 200;
  app::SensorSuite a = suite(noisy_sensors(), 7), b = suite(noisy_sensors(), 7), other_seed = suite(noisy_sensors(), 8);
  app::SensorsConfig more_accel_noise = noisy_sensors();
  more_accel_noise.imu.accelerometer.noise_density_mps2_per_sqrt_hz *= 3.0;
  app::SensorSuite c = suite(more_accel_noise, 7);
  const auto ra = record(a, kSteps), rb = record(b, kSteps), rc = record(c, kSteps), rd = record(other_seed, kSteps);
  bool differs_by_seed = false, accel_differs = false;
  for (long k = 0; k < kSteps; ++k) {
    CHECK(same_bytes(ra[k].imu.accel_B, rb[k].imu.accel_B));
    CHECK(same_bytes(ra[k].imu.gyro_B, rb[k].imu.gyro_B));
    // More accelerometer noise changes the accelerometer only.
    CHECK(same_bytes(ra[k].imu.gyro_B, rc[k].imu.gyro_B));
    accel_differs = accel_differs || !same_bytes(ra[k].imu.accel_B, rc[k].imu.accel_B);
    for (Leg leg : kAllLegs) {
      const std::size_t i = index(leg);
      CHECK(same_bytes(ra[k].legs[i].q, rb[k].legs[i].q));
      CHECK(same_bytes(ra[k].legs[i].qd, rb[k].legs[i].qd));
      CHECK(same_bytes(ra[k].legs[i].force_W, rb[k].legs[i].force_W));
      CHECK(same_bytes(ra[k].legs[i].q, rc[k].legs[i].q));
      CHECK(same_bytes(ra[k].legs[i].force_W, rc[k].legs[i].force_W));
      differs_by_seed = differs_by_seed || !same_bytes(ra[k].legs[i].qd, rd[k].legs[i].qd);
    }
  }
  CHECK(accel_differs);
  CHECK(differs_by_seed);
  // The encoders report whole counts of 2 pi / 16384.
  const double count_rad = 2.0 * M_PI / 16384;
  const double counts = ra[10].legs[0].q[1] / count_rad;
  CHECK(std::abs(counts - std::round(counts)) < 1e-6);
}

TEST_CASE("sensors: rate and latency hold and delay the readings", "[sensors]") {
  app::SensorsConfig c;
  c.encoders.sampling.rate_hz = 100.0;    // every 10th physics step
  c.encoders.sampling.latency_s = 0.005;  // out 5 steps later
  app::SensorSuite suite(c, joint_names(), {}, 0, kDt_s);
  for (long k = 0; k < 60; ++k) {
    const app::SensorReadings r = suite.read(synthetic_truth(k));
    // The newest sample out: taken at the last multiple of 10 steps at least 5 steps ago (the first until then).
    const long sampled = k < 5 ? 0 : ((k - 5) / 10) * 10;
    INFO("step " << k << ", expected the sample of step " << sampled);
    CHECK(r.legs[0].q[0] == synthetic_truth(sampled).legs[0].q[0]);
  }
}

TEST_CASE("ideal sensors with the truth (and the default noisy_truth without noise) give exactly the simulator's state",
          "[sensors][estimator]") {
  app::RunConfig config;
  config.robot.path = test::source_dir() / "robots/laikago/laikago.yaml";
  auto quadruped = app::load_quadruped(config, sim::Terrain{});
  quadruped->reset(Vec3(0.0, 0.0, 0.486), quadruped->config().standing_pose_rad);
  for (app::EstimatorType type : {app::EstimatorType::kTruth, app::EstimatorType::kNoisyTruth}) {
    app::SensingSetup sensing;
    sensing.estimator.type = type;
    app::QuadrupedPlant plant(*quadruped, {}, sensing, 3);
    CHECK_FALSE(plant.logs_sensing());
    for (int k = 0; k < 200; ++k) {
      const RobotState truth = plant.state();
      const RobotState seen = plant.sense(truth);
      REQUIRE((same_bytes(seen.base.p_W, truth.base.p_W) && same_bytes(seen.base.v_W, truth.base.v_W) &&
               same_bytes(seen.base.omega_W, truth.base.omega_W) &&
               std::memcmp(seen.base.R_WB.coeffs().data(), truth.base.R_WB.coeffs().data(), 4 * sizeof(double)) == 0));
      for (Leg leg : kAllLegs) {
        const LegState &a = seen.legs[index(leg)], &b = truth.legs[index(leg)];
        REQUIRE((same_bytes(a.q, b.q) && same_bytes(a.qd, b.qd) && same_bytes(a.tau, b.tau) && a.contact == b.contact &&
                 same_bytes(a.f_contact_W, b.f_contact_W) && same_bytes(a.p_contact_W, b.p_contact_W) &&
                 same_bytes(a.p_foot_W, b.p_foot_W)));
      }
      plant.step(RobotCommand{});
    }
  }
}

TEST_CASE("sensing config: noisy_truth's noise under another estimator, and an inverted hysteresis, are one-line InputErrors",
          "[sensors][config]") {
  const std::string robot = "robot: " + (test::source_dir() / "robots/laikago/laikago.yaml").string() + "\nscenario: locomotion\n";
  const std::string noise = input_error_of([&] {
    app::load_run_config_text(robot + "estimator: {type: kalman}\nestimation: {velocity_noise_mps: 0.02}\n", "s.yaml");
  });
  CHECK_THAT(noise, Catch::Contains("s.yaml") && Catch::Contains("estimation.velocity_noise_mps") && Catch::Contains("0.02") &&
                        Catch::Contains("expected"));
  CHECK(std::count(noise.begin(), noise.end(), '\n') == 0);
  const std::string set = input_error_of([&] {
    app::load_run_config_text(robot, "s.yaml", {"estimator.type=truth", "estimation.position_noise_m=0.01"});
  });
  CHECK_THAT(set, Catch::Contains("--set estimation.position_noise_m"));
  const std::string hysteresis = input_error_of([&] {
    app::load_run_config_text(robot + "sensors: {contact: {type: threshold, on_threshold_N: 10, off_threshold_N: 20}}\n", "s.yaml");
  });
  CHECK_THAT(hysteresis, Catch::Contains("sensors.contact.off_threshold_N") && Catch::Contains("20"));
  const std::string type = input_error_of([&] { app::load_run_config_text(robot + "estimator: {type: ekf}\n", "s.yaml"); });
  CHECK_THAT(type, Catch::Contains("estimator.type") && Catch::Contains("ekf") && Catch::Contains("kalman"));
  const std::string rate = input_error_of([&] { app::load_run_config_text(robot + "sensors: {imu: {rate_hz: -5}}\n", "s.yaml"); });
  CHECK_THAT(rate, Catch::Contains("sensors.imu.rate_hz") && Catch::Contains("-5"));
}

// The closed loop on the estimate: the must-show runs, 20 s each
// (about 2 s of wall time each in Release).
namespace {
constexpr double kVelocityFraction = 0.03;        // mean vx within 3 % of the command
constexpr double kEstimatorVelocityRms_mps = 0.05;
constexpr double kEstimatorHeightRms_m = 0.01;
constexpr double kCommand_mps = 0.5;
const std::string kA1 = "robot=../robots/a1/a1.yaml";

void check_walks_on_estimate(const test::Run& r) {
  INFO(r.summary.dump(2));
  REQUIRE_FALSE(r.summary["fell"].get<bool>());
  CHECK(r.summary["sim_time_s"].get<double>() >= 20.0 - 1e-9);
  CHECK(r.summary["estimator"] == "kalman");
  CHECK(std::abs(r.summary["vx_mean_mps"].get<double>() - kCommand_mps) < kVelocityFraction * kCommand_mps);
  CHECK(r.summary["estimator_velocity_rms_error_mps"].get<double>() <= kEstimatorVelocityRms_mps);
  CHECK(r.summary["estimator_height_rms_error_m"].get<double>() <= kEstimatorHeightRms_m);
}
}  // namespace

TEST_CASE("trot on the kalman estimate with ideal sensors walks 20 s, Laikago and A1; the log has the estimate beside the truth",
          "[closed-loop][estimator]") {
  const test::Run r = test::run("trot.yaml", {"duration_s=20", "estimator.type=kalman"}, "trot_kalman");
  check_walks_on_estimate(r);
  // The estimate's x beside the truth's: apart (an estimate), but close.
  const auto est = r.column("est_base_x_m"), x = r.column("base_x_m");
  REQUIRE(est.size() == x.size());
  CHECK(est != x);
  constexpr double kDriftTol_m = 0.05;  // 0.5 % of the 9.5 m walked
  CHECK(std::abs(est.back() - x.back()) < kDriftTol_m);
  check_walks_on_estimate(test::run("trot.yaml", {"duration_s=20", "estimator.type=kalman", kA1}, "trot_kalman_a1"));
}

TEST_CASE("trot on the kalman estimate with the realistic sensors (configs/realistic.yaml) walks 20 s, Laikago and A1",
          "[closed-loop][estimator]") {
  const test::Run r = test::run("realistic.yaml", {}, "realistic_kalman");
  check_walks_on_estimate(r);
  // What the sensors reported is logged: the accelerometer's z reads about g, noisily.
  const auto az = r.column("imu_az_mps2");
  CHECK(std::abs(az[az.size() / 2] - kGravity) < 0.5 * kGravity);
  check_walks_on_estimate(test::run("realistic.yaml", {kA1}, "realistic_kalman_a1"));
}

TEST_CASE("realistic sensors and the kalman estimator: the same log bytes twice", "[closed-loop][determinism]") {
  const auto log_of = [](const std::string& scratch) {
    test::run("realistic.yaml", {"duration_s=3"}, scratch);
    std::ifstream in(std::filesystem::path(QUADSIM_BINARY_DIR) / "test_scratch" / scratch / "log.csv", std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string a = log_of("realistic_det_a"), b = log_of("realistic_det_b");
  REQUIRE_FALSE(a.empty());
  CHECK(a == b);
}

TEST_CASE("the plant's sensing side takes the fault list: a stuck contact sensor reaches the controller's state only while it acts",
          "[sensors][faults]") {
  app::RunConfig config;
  config.robot.path = test::source_dir() / "robots/laikago/laikago.yaml";
  auto quadruped = app::load_quadruped(config, sim::Terrain{});
  quadruped->reset(Vec3(0.0, 0.0, 0.486), quadruped->config().standing_pose_rad);
  app::SensingSetup sensing;
  sensing.estimator.type = app::EstimatorType::kKalman;
  const std::vector<app::FaultConfig> faults = {fault(app::FaultType::kContactStuckOn, 0.05, 0.05, "", "FR_contact"),
                                                fault(app::FaultType::kLimp, 0.0, 1.0, "FR_knee", "")};
  app::QuadrupedPlant plant(*quadruped, {}, sensing, 0, {}, faults, "scenario.yaml");
  CHECK(plant.logs_sensing());
  for (int k = 0; k < 150; ++k) {
    const RobotState truth = plant.state();
    const RobotState seen = plant.sense(truth);
    const bool on = app::acting(faults[0], truth.time_s);
    INFO("t = " << truth.time_s << " s");
    CHECK(seen.legs[index(Leg::FR)].contact == (on || truth.legs[index(Leg::FR)].contact));
    CHECK(seen.legs[index(Leg::FL)].contact == truth.legs[index(Leg::FL)].contact);
    plant.step(RobotCommand{});
  }
  // A bad target names the scenario file and the fault's key.
  const std::string bad = input_error_of([&] {
    app::QuadrupedPlant(*quadruped, {}, sensing, 0, {}, {fault(app::FaultType::kEncoderDropout, 0.0, 1.0, "knee", "")}, "scenario.yaml");
  });
  CHECK_THAT(bad, Catch::Contains("scenario.yaml") && Catch::Contains("faults[0].joint") && Catch::Contains("'knee'"));
}
