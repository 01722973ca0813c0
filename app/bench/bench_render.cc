// `quadsim bench render`: what a frame costs and how fast a run with video goes.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <unistd.h>

#include "app/config/data_dir.h"
#include "app/render/renderer.h"
#include "app/scenarios/render_tools.h"
#include "app/config/run_config.h"
#include "app/simulation/simulation_impl.h"
#include "controllers/stand_controller.h"
#include "sim/quadruped.h"

namespace quadsim::app {
namespace {

constexpr int kSettleSteps = 1000;
constexpr int kWarmupFrames = 5;
constexpr int kTimedFrames = 60;
constexpr double kVideoRunDuration_s = 5.0;
constexpr double kTrotRunDuration_s = 4.0;  // configs/trot.yaml: stand 1 s, then trot
constexpr double kDegPerFrame = 3.0;  // the camera orbits so no two frames are alike

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Median milliseconds per frame (render + read-out + text) of a standing robot.
double time_frames(const std::filesystem::path& robot_yaml, int width, int height, int supersample = 1) {
  const sim::RobotConfig robot = load_robot(robot_yaml);
  const RobotDescription description = sim::load_urdf(robot.urdf.path);
  sim::Quadruped quadruped(description, robot, sim::PhysicsOptions{});
  StandController controller(robot.standing_pose_rad, StandGains{});
  quadruped.reset(Vec3(0, 0, 0.48), robot.standing_pose_rad);
  for (int i = 0; i < kSettleSteps; ++i) quadruped.step(controller.compute(quadruped.state(), Command{}).torques);
  render::SceneOptions options;
  options.supersample = supersample;
  render::SceneRenderer renderer(description, options, width, height);
  render::CameraConfig camera;
  camera.mode = render::CameraMode::kOrbit;
  camera.orbit_rate_deg_per_s = kDegPerFrame;
  const auto poses = render::link_poses(quadruped.physics());
  render::Overlay overlay;
  overlay.text = {"t   1.00 s", "gait stand"};
  std::vector<double> ms;
  for (int f = 0; f < kWarmupFrames + kTimedFrames; ++f) {
    const auto t0 = std::chrono::steady_clock::now();
    renderer.render(poses, render::resolve_camera(camera, f, quadruped.state().base.p_W), overlay);
    const auto t1 = std::chrono::steady_clock::now();
    if (f >= kWarmupFrames) ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  return median(ms);
}

// A run of a config in a scratch out directory, removed afterwards.
nlohmann::json timed_run(const std::filesystem::path& config_file, std::vector<std::string> overrides) {
  const RunConfig config = load_run_config(config_file, overrides);
  RunOptions options;
  options.config_path = config_file;
  options.out_dir = std::filesystem::temp_directory_path() / ("quadsim_bench_render_" + std::to_string(getpid()));
  options.progress = false;
  const RunResult result = run_scenario(config, options);
  std::filesystem::remove_all(options.out_dir);
  const nlohmann::json& s = result.summary;
  return {{"config", config_file.filename().string()},
          {"duration_s", s["sim_time_s"]},
          {"video", config.video.enabled ? std::to_string(config.video.width) + "x" + std::to_string(config.video.height) +
                                               " at " + std::to_string(static_cast<int>(config.video.fps)) +
                                               " fps, libx264 ultrafast"
                                         : "none"},
          {"frames", s["video"]["frames"]},
          {"wall_time_s", s["wall_time_s"]},
          {"render_and_encode_wall_s", s["video"]["render_wall_s"]},
          {"real_time_factor", s["real_time_factor"]},
          {"error", s["video"]["error"]}};
}

}  // namespace

nlohmann::json bench_render() {
  const std::filesystem::path data = data_dir();
  const std::filesystem::path laikago = data / "robots/laikago/laikago.yaml";
  nlohmann::json out;
  out["benchmark"] = "render: OSMesa (llvmpipe) frames of the standing Laikago, median of " +
                     std::to_string(kTimedFrames) + " (render, read-out, text)";
  out["frame_ms_640x480"] = time_frames(laikago, 640, 480);
  out["frame_ms_1280x720"] = time_frames(laikago, 1280, 720);
  out["frame_ms_640x480_supersample_2"] = time_frames(laikago, 640, 480, 2);
  const std::filesystem::path pybullet = pybullet_reference();
  if (!pybullet.empty())
    out["frame_ms_640x480_pybullet_meshes"] = time_frames(pybullet, 640, 480);

  // Whole runs with video: physics, control, rendering and the pipe to ffmpeg (x264 ultrafast).
  const std::string duration = "duration_s=" + std::to_string(kTrotRunDuration_s);
  const nlohmann::json trot = timed_run(data / "configs/trot.yaml", {duration, "video.enabled=true"});
  const nlohmann::json trot_plain = timed_run(data / "configs/trot.yaml", {duration});
  const nlohmann::json stand =
      timed_run(data / "configs/stand.yaml", {"duration_s=" + std::to_string(kVideoRunDuration_s), "video.enabled=true"});
  out["real_time_factor_with_video"] = trot["real_time_factor"];
  out["real_time_factor_with_video_note"] =
      "configs/trot.yaml (1 s stand, then trot) with 30 fps 640x480 video; the same run without video and the "
      "standing run with video show what the controller and the video each cost";
  out["trot_with_video"] = trot;
  out["trot_without_video"] = trot_plain;
  out["stand_with_video"] = stand;
  out["targets"] = {{"frame_ms_640x480", "<= 10"}, {"real_time_factor_with_video", ">= 2"}};
  return out;
}

}  // namespace quadsim::app
