#include <cmath>
#include <memory>

#include "app/csv_log.h"
#include "app/render/recorder.h"
#include "app/run_common.h"
#include "app/scenarios.h"
#include "core/rotation.h"
#include "controllers/stand_controller.h"
#include "sim/quadruped.h"

namespace quadsim::app {

sim::PhysicsOptions physics_options(const PhysicsConfig& physics) {
  sim::PhysicsOptions o;
  o.dt_s = physics.dt_s;
  o.solver_iterations = physics.solver_iterations;
  o.feet_only_collision = physics.feet_only_collision;
  return o;
}

sim::Quadruped load_quadruped(const RunConfig& config, sim::RobotConfig& robot) {
  robot = load_robot(config.robot.path);
  const RobotDescription description = sim::load_urdf(robot.urdf);
  if (description.find_link(robot.base_link) != 0)
    throw input_error(robot.source.string(), "base_link",
                      "'" + robot.base_link + "' is not the root link of " + robot.urdf.string());
  return sim::Quadruped(description, robot, physics_options(config.physics));
}

RunResult run_stand(const RunConfig& config, const RunOptions& options) {
  // Load everything that can fail on input before touching the out directory.
  sim::RobotConfig robot;
  sim::Quadruped quadruped = load_quadruped(config, robot);
  StandController controller(robot.standing_pose_rad,
                             StandGains{config.stand.kp_Nm_per_rad, config.stand.kd_Nms_per_rad});
  prepare_out_dir(config, options);
  CsvLog log(options.out_dir / "log.csv", state_channels());
  render::Recorder recorder(config.video, options.out_dir, quadruped.physics(), config.duration_s);

  quadruped.reset(Vec3(0.0, 0.0, config.initial.base_height_m), robot.standing_pose_rad);
  const long steps = std::lround(config.duration_s / config.physics.dt_s);
  const long log_every = log_decimation(config.log.rate_hz, config.physics.dt_s);
  const Command command;  // standing: zero velocity

  RunResult result;
  Stats height;
  double max_tilt = 0.0;
  double fell_at = -1.0;
  double diverged_at = -1.0;
  std::string diverged_where;
  PerLeg<Vec3> foot_at_settle = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  bool settled = false;
  double max_foot_slide = 0.0;
  std::vector<double> row;
  row.reserve(state_channels().size());

  Progress progress(options.progress, config.duration_s);

  RobotState state = quadruped.state();
  long step = 0;
  for (; step <= steps; ++step) {
    if (step % log_every == 0) {
      row.clear();
      append_state(state, row);
      log.write(row);
    }
    render::OverlayInfo info;
    info.gait = "stand";
    info.command = command;
    recorder.on_step(state.time_s, quadruped, info);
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
    quadruped.step(controller.compute(state, command, t));
    state = quadruped.state();
    progress.update(state.time_s);
  }
  progress.done();
  const double wall = progress.wall_s();

  record_outcome({state.time_s, wall, step, fell_at, diverged_at, diverged_where}, result);
  nlohmann::json& s = result.summary;
  s["base_height_mean_m"] = height.mean;
  s["base_height_std_m"] = height.stddev();
  s["max_tilt_rad"] = max_tilt;
  s["max_foot_slide_m"] = max_foot_slide;
  s["statistics_from_s"] = config.evaluation.settle_s;
  s["robot_path"] = robot.source.string();
  s["urdf_path"] = robot.urdf.string();
  s["state_source"] = "simulator ground truth";
  s["video"] = recorder.finish();
  result.video_failed = recorder.video_failed();
  finish_summary(s, config, options);
  return result;
}

}  // namespace quadsim::app
