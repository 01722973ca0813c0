#include "app/run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

#include "app/csv_log.h"
#include "controllers/rotation.h"
#include "controllers/stand_controller.h"
#include "sim/quadruped.h"

namespace quadsim::app {
namespace {

// Beyond these the simulation has exploded, whatever the controller.
constexpr double kMaxJointRate_rps = 1e3;
constexpr double kMaxBaseSpeed_mps = 1e2;
constexpr double kMaxBaseDistance_m = 1e3;
// Runs shorter than this (simulated) print no progress.
constexpr double kProgressMinDuration_s = 3.0;

constexpr std::array<const char*, kJointsPerLeg> kJointLabels = {"abduction", "hip", "knee"};

std::unique_ptr<Controller> make_controller(const RunConfig& config, const sim::RobotConfig& robot) {
  // controller is a Choice, so this is the only value that reaches here.
  StandGains gains{config.stand.kp_Nm_per_rad, config.stand.kd_Nms_per_rad};
  return std::make_unique<StandController>(robot.standing_pose_rad, gains);
}

sim::PhysicsOptions physics_options(const RunConfig& config) {
  sim::PhysicsOptions o;
  o.dt_s = config.physics.dt_s;
  o.solver_iterations = config.physics.solver_iterations;
  o.feet_only_collision = config.physics.feet_only_collision;
  return o;
}

void write_atomically(const std::filesystem::path& file, const std::string& text) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  std::filesystem::rename(tmp, file);
}

// Running mean and variance (Welford), for the summary.
struct Stats {
  long n = 0;
  double mean = 0.0;
  double m2 = 0.0;
  void add(double x) {
    ++n;
    const double d = x - mean;
    mean += d / static_cast<double>(n);
    m2 += d * (x - mean);
  }
  double stddev() const { return n > 1 ? std::sqrt(m2 / static_cast<double>(n)) : 0.0; }
};

class Progress {
 public:
  Progress(bool enabled, double duration_s) : enabled_(enabled && duration_s >= kProgressMinDuration_s), duration_s_(duration_s) {}
  void update(double sim_s, double wall_s) {
    if (!enabled_ || wall_s < next_wall_s_) return;
    next_wall_s_ = wall_s + 1.0;
    std::fprintf(stderr, "\r  t = %6.2f / %.2f s  (%3.0f%%)  %.1fx real time   ", sim_s, duration_s_,
                 100.0 * sim_s / duration_s_, wall_s > 0 ? sim_s / wall_s : 0.0);
    std::fflush(stderr);
    printed_ = true;
  }
  void done() {
    if (printed_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_;
  double duration_s_;
  double next_wall_s_ = 1.0;
  bool printed_ = false;
};

}  // namespace

std::vector<std::string> state_channels() {
  std::vector<std::string> c = {"time_s",        "base_x_m",       "base_y_m",      "base_z_m",
                                "base_roll_rad", "base_pitch_rad", "base_yaw_rad",  "base_vx_mps",
                                "base_vy_mps",   "base_vz_mps",    "base_wx_rps",   "base_wy_rps",
                                "base_wz_rps"};
  for (Leg leg : kAllLegs) {
    const std::string l(name(leg));
    for (const char* j : kJointLabels) {
      c.push_back(l + "_" + j + "_q_rad");
      c.push_back(l + "_" + j + "_qd_rps");
      c.push_back(l + "_" + j + "_tau_Nm");
    }
    c.push_back(l + "_contact_bool");
    for (const char* axis : {"x", "y", "z"}) c.push_back(l + "_f" + axis + "_N");
    for (const char* axis : {"x", "y", "z"}) c.push_back(l + "_foot_" + axis + "_m");
  }
  return c;
}

void append_state(const RobotState& s, std::vector<double>& row) {
  const Vec3 rpy = rpy_from_rotation(s.base.R_WB.toRotationMatrix());
  row.push_back(s.time_s);
  for (int i = 0; i < 3; ++i) row.push_back(s.base.p_W[i]);
  for (int i = 0; i < 3; ++i) row.push_back(rpy[i]);
  for (int i = 0; i < 3; ++i) row.push_back(s.base.v_W[i]);
  for (int i = 0; i < 3; ++i) row.push_back(s.base.omega_W[i]);
  for (const LegState& ls : s.legs) {
    for (int k = 0; k < 3; ++k) {
      row.push_back(ls.q[k]);
      row.push_back(ls.qd[k]);
      row.push_back(ls.tau[k]);
    }
    row.push_back(ls.contact ? 1.0 : 0.0);
    for (int i = 0; i < 3; ++i) row.push_back(ls.f_contact_W[i]);
    for (int i = 0; i < 3; ++i) row.push_back(ls.p_foot_W[i]);
  }
}

std::optional<std::string> find_divergence(const RobotState& s, const sim::RobotConfig& robot) {
  auto bad = [](double x, double limit) { return !std::isfinite(x) || std::abs(x) > limit; };
  char buf[160];
  for (Leg leg : kAllLegs) {
    const LegState& ls = s.legs[index(leg)];
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      if (bad(ls.q[k], 1e3) || bad(ls.qd[k], kMaxJointRate_rps)) {
        std::snprintf(buf, sizeof buf, "joint %s: angle %g rad, rate %g rad/s", robot.legs[index(leg)].joints[k].c_str(),
                      ls.q[k], ls.qd[k]);
        return std::string(buf);
      }
    }
  }
  for (int i = 0; i < 3; ++i) {
    if (bad(s.base.p_W[i], kMaxBaseDistance_m) || bad(s.base.v_W[i], kMaxBaseSpeed_mps)) {
      std::snprintf(buf, sizeof buf, "base: position (%g, %g, %g) m, velocity (%g, %g, %g) m/s", s.base.p_W.x(),
                    s.base.p_W.y(), s.base.p_W.z(), s.base.v_W.x(), s.base.v_W.y(), s.base.v_W.z());
      return std::string(buf);
    }
  }
  if (!s.base.R_WB.coeffs().allFinite()) return std::string("base: orientation is not finite");
  return std::nullopt;
}

RunResult run_scenario(const RunConfig& config, const RunOptions& options) {
  // Load everything that can fail on input before touching the out directory.
  const sim::RobotConfig robot = load_robot(config.robot.path);
  const sim::RobotDescription description = sim::load_urdf(robot.urdf);
  if (description.find_link(robot.base_link) != 0)
    throw input_error(robot.source.string(), "base_link",
                      "'" + robot.base_link + "' is not the root link of " + robot.urdf.string());
  sim::Quadruped quadruped(description, robot, physics_options(config));
  std::unique_ptr<Controller> controller = make_controller(config, robot);

  std::filesystem::create_directories(options.out_dir);
  std::filesystem::remove(options.out_dir / "summary.json");
  write_atomically(options.out_dir / "config.resolved.yaml",
                   "# Resolved configuration of " + options.config_path.string() + " (quadsim " + git_revision() +
                       "): every value, defaults included.\n" + config::to_yaml(config));
  CsvLog log(options.out_dir / "log.csv", state_channels());

  quadruped.reset(Vec3(0.0, 0.0, config.initial.base_height_m), robot.standing_pose_rad);
  const long steps = std::lround(config.duration_s / config.physics.dt_s);
  const long log_every = std::max(1L, std::lround(1.0 / (config.log.rate_hz * config.physics.dt_s)));
  const Command command;  // standing: zero velocity

  RunResult result;
  Stats height;
  double max_tilt = 0.0;
  double fell_at = -1.0;
  double diverged_at = -1.0;
  std::string diverged_where;
  PerLeg<Vec3> foot_at_settle;
  bool settled = false;
  double max_foot_slide = 0.0;
  std::vector<double> row;
  row.reserve(state_channels().size());

  Progress progress(options.progress, config.duration_s);
  const auto wall_start = std::chrono::steady_clock::now();
  auto wall_s = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count(); };

  RobotState state = quadruped.state();
  long step = 0;
  for (; step <= steps; ++step) {
    if (step % log_every == 0) {
      row.clear();
      append_state(state, row);
      log.write(row);
    }
    if (auto where = find_divergence(state, robot)) {
      diverged_at = state.time_s;
      diverged_where = *where;
      break;
    }
    const Mat3 R = state.base.R_WB.toRotationMatrix();
    const double t = state.time_s;
    if (fell_at < 0.0 && (state.base.p_W.z() < config.evaluation.min_base_height_m ||
                          tilt(R) > config.evaluation.max_tilt_rad)) {
      fell_at = t;
      if (config.evaluation.stop_on_fall) break;
    }
    if (t >= config.evaluation.settle_s) {
      height.add(state.base.p_W.z());
      max_tilt = std::max(max_tilt, tilt(R));
      for (Leg leg : kAllLegs) {
        const Vec3& p = state.legs[index(leg)].p_foot_W;
        if (!settled) foot_at_settle[index(leg)] = p;
        max_foot_slide = std::max(max_foot_slide, (p - foot_at_settle[index(leg)]).head<2>().norm());
      }
      settled = true;
    }
    if (step == steps) break;
    quadruped.step(controller->compute(state, command, t));
    state = quadruped.state();
    progress.update(state.time_s, wall_s());
  }
  progress.done();
  const double wall = wall_s();

  result.diverged = diverged_at >= 0.0;
  result.fell = fell_at >= 0.0;
  nlohmann::json& s = result.summary;
  s["sim_time_s"] = state.time_s;
  s["wall_time_s"] = wall;
  s["real_time_factor"] = wall > 0.0 ? state.time_s / wall : 0.0;
  s["steps"] = step;
  s["fell"] = result.fell;
  s["fell_at_s"] = result.fell ? nlohmann::json(fell_at) : nlohmann::json(nullptr);
  s["diverged"] = result.diverged;
  s["diverged_at_s"] = result.diverged ? nlohmann::json(diverged_at) : nlohmann::json(nullptr);
  s["diverged_where"] = diverged_where;
  s["base_height_mean_m"] = height.mean;
  s["base_height_std_m"] = height.stddev();
  s["max_tilt_rad"] = max_tilt;
  s["max_foot_slide_m"] = max_foot_slide;
  s["statistics_from_s"] = config.evaluation.settle_s;
  s["controller"] = config.controller;
  s["seed"] = config.seed;
  s["config_path"] = std::filesystem::absolute(options.config_path).lexically_normal().string();
  s["robot_path"] = robot.source.string();
  s["urdf_path"] = robot.urdf.string();
  s["git_revision"] = git_revision();
  s["state_source"] = "simulator ground truth";
  write_atomically(options.out_dir / "summary.json", s.dump(2) + "\n");
  return result;
}

}  // namespace quadsim::app
