// Whole runs with the motor model and a joint fault (issue 26): the trot on
// the Laikago's motors keeps every torque inside their curve and still walks;
// a limp FR knee from t = 5 s is in the log and the summary, the same bytes twice.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "app/run/run.h"
#include "app/config/run_config.h"
#include "app/simulation/simulation_impl.h"
#include "sim/actuator.h"
#include "test_paths.h"

using namespace quadsim;

namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// log.csv as columns by name.
std::map<std::string, std::vector<double>> columns(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string n; std::getline(header, n, ',');) names.push_back(n);
  std::map<std::string, std::vector<double>> out;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::size_t i = 0;
    for (std::string v; std::getline(row, v, ','); ++i) out[names.at(i)].push_back(std::stod(v));
  }
  return out;
}

app::RunResult run_trot(const std::filesystem::path& out, std::vector<std::string> overrides) {
  app::RunOptions o;
  o.config_path = test::source_dir() / "configs/trot.yaml";
  o.out_dir = out;
  o.progress = false;
  overrides.push_back("locomotion.plots=false");
  return app::run_scenario(app::load_run_config(o.config_path, overrides), o);
}

// The log's 12 significant digits on torques and rates of tens: far below this.
constexpr double kLogRounding_Nm = 1e-8;
// Issue 26's bar for the trot on the motor model: within 5 % of the command.
constexpr double kMotorWalkTolerance = 0.05;
constexpr double kCommandedVx_mps = 0.5;  // configs/trot.yaml

}  // namespace

TEST_CASE("motor trot: every logged torque is within the motor's curve, and it walks within 5 %", "[actuator][motor][slow]") {
  const auto dir = test::scratch_dir("motor_trot");
  const app::RunResult r = run_trot(dir, {"actuators.model=motor", "log.rate_hz=1000", "duration_s=8"});
  REQUIRE_FALSE(r.fell);
  REQUIRE_FALSE(r.diverged);
  CHECK(r.summary["actuators"]["model"] == "motor");
  CHECK(r.summary["vx_mean_mps"].get<double>() == Approx(kCommandedVx_mps).epsilon(kMotorWalkTolerance));
  const sim::RobotConfig robot = app::load_robot(test::source_dir() / "robots/laikago/laikago.yaml");
  REQUIRE(robot.motor);
  const auto motors = robot.motor->joint_motors();
  const auto log = columns(dir / "log.csv");
  // A 1 kHz log: row k's torque acted over the step from row k-1's state, at row k-1's joint rate.
  std::size_t rows = 0, at_the_curve = 0;
  for (Leg leg : kAllLegs)
    for (std::size_t j = 0; j < kJointsPerLeg; ++j) {
      const char* joints[] = {"abduction", "hip", "knee"};
      const std::string prefix = std::string(name(leg)) + "_" + joints[j];
      const std::vector<double>& tau = log.at(prefix + "_tau_Nm");
      const std::vector<double>& qd = log.at(prefix + "_qd_rps");
      const sim::MotorParams& m = motors[j];
      for (std::size_t k = 1; k < tau.size(); ++k) {
        const sim::TorqueRange range = sim::winding_torque_range(m, qd[k - 1]);
        const double friction = sim::friction_torque(m, qd[k - 1]);
        INFO(prefix << " at t " << log.at("time_s")[k] << ": tau " << tau[k] << ", qd " << qd[k - 1] << ", curve ["
                    << range.lower_Nm + friction << ", " << range.upper_Nm + friction << "]");
        CHECK(tau[k] >= range.lower_Nm + friction - kLogRounding_Nm);
        CHECK(tau[k] <= range.upper_Nm + friction + kLogRounding_Nm);
        if (std::abs(tau[k] - (range.upper_Nm + friction)) < kLogRounding_Nm ||
            std::abs(tau[k] - (range.lower_Nm + friction)) < kLogRounding_Nm)
          ++at_the_curve;
        ++rows;
      }
    }
  // The curve is reached, so the check has something to hold back.
  CHECK(at_the_curve > 0);
  WARN("motor trot: " << rows << " joint-rows checked, " << at_the_curve << " at the curve; vx_mean "
                      << r.summary["vx_mean_mps"].get<double>() << " m/s");
}

TEST_CASE("limp FR knee from t = 5 s: in the log and the summary, the same bytes twice", "[actuator][faults][slow]") {
  const std::vector<std::string> overrides = {"duration_s=6", "faults=[{t_s: 5.0, joint: FR_knee, type: limp}]"};
  const auto a = test::scratch_dir("limp_knee_a");
  const auto b = test::scratch_dir("limp_knee_b");
  const app::RunResult ra = run_trot(a, overrides);
  run_trot(b, overrides);
  CHECK(read(a / "log.csv") == read(b / "log.csv"));
  // The summary: the joint, the type and the times it acted (until the run ended or the robot fell).
  const auto& faults = ra.summary["faults"];
  REQUIRE(faults.size() == 1);
  CHECK(faults[0]["joint"] == "FR_knee");
  CHECK(faults[0]["type"] == "limp");
  CHECK(faults[0]["acted"] == true);
  CHECK(faults[0]["acted_from_s"].get<double>() == Approx(5.0));
  CHECK(faults[0]["acted_until_s"].get<double>() == Approx(ra.summary["sim_time_s"].get<double>()));
  // The log: the fault's channel is 1 from the first row after 5 s, and the knee gives no torque then.
  const auto log = columns(a / "log.csv");
  const std::vector<double>& t = log.at("time_s");
  const std::vector<double>& on = log.at("fault0_FR_knee_limp_bool");
  const std::vector<double>& tau = log.at("FR_knee_tau_Nm");
  constexpr double kLogStep_s = 0.01;  // configs/trot.yaml's 100 Hz
  for (std::size_t k = 0; k < t.size(); ++k) {
    CAPTURE(t[k]);
    const bool acted = t[k] > 5.0 + 0.5 * kLogStep_s;
    CHECK(on[k] == (acted ? 1.0 : 0.0));
    if (acted) CHECK(tau[k] == 0.0);
  }
}
