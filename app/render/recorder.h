// Records a run: a runner calls on_step once per physics step and the
// recorder renders at the video rate (frames k / fps, each at the first step
// within half a step of it), streams them to ffmpeg, writes PNG frames and
// snapshots, as the `video` config asks.
//
//   render::Recorder recorder(config.video, options.out_dir, quadruped.physics(), config.duration_s);
//   for each step: recorder.on_step(t, quadruped, {.gait = "trot", .command = cmd, .footholds_W = plan,
//                                                  .push_force_W = plant.push_force_W(t)});
//   summary["video"] = recorder.finish();
//
// A missing or failing ffmpeg does not stop the run: the recorder says so on
// stderr once, stops the video, keeps everything else (PNG frames,
// snapshots, the run's own outputs) and reports it in finish() and video_failed().
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/outputs/summary.h"

#include "app/render/render_config.h"
#include "sim/physics.h"
#include "sim/quadruped.h"

namespace quadsim::render {

// What a runner knows beyond the physics, for the overlays. All optional.
struct OverlayInfo {
  std::string gait;                   // shown in the text overlay when not empty
  std::optional<Command> command;     // shown as vx, vy, wz
  std::vector<Vec3> footholds_W;      // planned footholds, drawn as discs on the ground
  Vec3 push_force_W = Vec3::Zero();   // the push acting on the base now, N, world; drawn into the base when not zero
  std::vector<std::string> text;      // extra lines under the others
};

class Recorder {
 public:
  // Nothing is rendered when !config.wanted(). Relative paths are inside
  // out_dir. Frames cover [0, duration_s): duration_s * fps of them.
  // Throws RenderError when OSMesa or a mesh fails; never for ffmpeg.
  Recorder(const VideoConfig& config, const std::filesystem::path& out_dir, const sim::PhysicsWorld& world,
           double duration_s);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  bool active() const;
  // Whether on_step at this time renders anything (to skip building OverlayInfo).
  bool due(double time_s) const;

  // Ground forces, contacts and the measured velocity (heading frame, beside
  // the command) come from the quadruped's state.
  void on_step(double time_s, const sim::Quadruped& quadruped, const OverlayInfo& info = {});
  // Any world (e.g. the fixed-base single leg): links and the given overlays only.
  void on_step(double time_s, const sim::PhysicsWorld& world, const OverlayInfo& info = {});

  // Closes the video. Returns {file, frames, fps, width, height, frames_dir,
  // snapshots, render_wall_s, error} for the summary.
  app::Summary finish();
  bool video_failed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadsim::render
