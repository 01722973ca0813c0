// The `video` section of a scenario: what a run renders and where it goes.
// Header only, so that app/config/run_config.h can hold it; the renderer reads it.
#pragma once

#include <string>
#include <vector>

#include "core/schema.h"
#include "core/types.h"

namespace quadsim::render {

// Where the camera looks from. Angles in degrees, lengths in metres.
//   follow: looks at the base (x, y) plus target_offset_m from distance_m, at
//           azimuth_deg (around world z, from +x) and elevation_deg;
//   orbit:  as follow, the azimuth turning at orbit_rate_deg_per_s;
//   fixed:  from position_m towards target_m.
enum class CameraMode { kFollow, kFixed, kOrbit };
inline const config::Names<CameraMode> kCameraModeNames{
    {{CameraMode::kFollow, "follow"}, {CameraMode::kFixed, "fixed"}, {CameraMode::kOrbit, "orbit"}}};

struct CameraConfig {
  CameraMode mode = CameraMode::kFollow;
  double distance_m = 1.8;
  double azimuth_deg = -60.0;     // -90: from the robot's right side (-y)
  double elevation_deg = 18.0;
  Vec3 target_offset_m = Vec3(0.0, 0.0, 0.3);  // follow/orbit: target z is this, not the base z
  double orbit_rate_deg_per_s = 20.0;
  Vec3 position_m = Vec3(1.2, -1.6, 0.8);
  Vec3 target_m = Vec3(0.0, 0.0, 0.3);
  double fov_deg = 40.0;          // vertical field of view
  template <class V> void visit(V& v) {
    v("mode", mode, kCameraModeNames, "follow: looks at the base; orbit: follow, turning; fixed: from position_m to target_m");
    v("distance_m", distance_m, config::between(0.1, 100.0), "follow, orbit: distance from the target");
    v("azimuth_deg", azimuth_deg, config::between(-360.0, 360.0), "follow, orbit: angle around world z, from +x (-90: from the right side)");
    v("elevation_deg", elevation_deg, config::between(-89.0, 89.0), "follow, orbit: angle above the horizon");
    v("target_offset_m", target_offset_m, "follow, orbit: target is the base (x, y) plus this; its z is this, not the base z");
    v("orbit_rate_deg_per_s", orbit_rate_deg_per_s, config::between(-360.0, 360.0), "orbit: how fast the azimuth turns");
    v("position_m", position_m, "fixed: the camera position, world frame");
    v("target_m", target_m, "fixed: where it looks, world frame");
    v("fov_deg", fov_deg, config::between(5.0, 120.0), "vertical field of view");
  }
};

// What the overlays show. Ground forces are drawn from the foot,
// force_scale_m_per_N long per newton; pushes into the base origin,
// push_scale_m_per_N long per newton (longer: a push lasts a few frames and must be seen).
struct OverlayConfig {
  bool forces = true;
  bool contacts = true;
  bool footholds = true;
  bool pushes = true;
  bool text = true;
  double force_scale_m_per_N = 0.0015;
  double push_scale_m_per_N = 0.003;
  template <class V> void visit(V& v) {
    v("forces", forces, "draw the ground forces from the feet");
    v("contacts", contacts, "mark the feet in contact");
    v("footholds", footholds, "mark the planned footholds");
    v("pushes", pushes, "draw pushes into the base origin");
    v("text", text, "print time, gait and command");
    v("force_scale_m_per_N", force_scale_m_per_N, config::between(0.0, 1.0), "arrow length per newton of ground force");
    v("push_scale_m_per_N", push_scale_m_per_N, config::between(0.0, 1.0), "arrow length per newton of push");
  }
};

// Relative output paths are inside the run's out directory. The video is on
// when `enabled` (or `quadsim run --video FILE`); frames_dir (or --frames DIR)
// receives frame_00000.png...; snapshot_<t>s.png is written at each of
// snapshot_times_s. Frames are sampled at fps from the simulation.
struct VideoConfig {
  bool enabled = false;
  std::string file = "video.mp4";
  int width = 640;
  int height = 480;
  double fps = 30.0;
  std::string frames_dir;                  // empty: no PNG frames
  std::vector<double> snapshot_times_s;    // simulated seconds
  std::string ffmpeg = "ffmpeg";           // a name looked up in PATH, or a path
  bool shadows = true;
  int supersample = 1;                     // anti-aliasing: render this many times larger, average down
  CameraConfig camera;
  OverlayConfig overlay;
  template <class V> void visit(V& v) {
    v("enabled", enabled, "write the video (also quadsim run --video FILE)");
    v("file", file, "the MP4, relative to the out directory");
    v("width", width, config::between(16, 4096), "frame width, pixels");
    v("height", height, config::between(16, 4096), "frame height, pixels");
    v("fps", fps, config::between(1.0, 240.0), "frames per simulated second");
    v("frames_dir", frames_dir, "also write frame_00000.png... here; empty: no PNG frames");
    v("snapshot_times_s", snapshot_times_s, config::non_negative(), "write snapshot_<t>s.png at each of these simulated times");
    v("ffmpeg", ffmpeg, "the ffmpeg executable: a name looked up in PATH, or a path");
    v("shadows", shadows, "draw shadows");
    v("supersample", supersample, config::between(1, 4), "anti-aliasing: render this many times larger, average down");
    v("camera", camera, "where the camera looks from");
    v("overlay", overlay, "what the overlays show");
  }
  // Whether a run has anything to render.
  bool wanted() const { return enabled || !frames_dir.empty() || !snapshot_times_s.empty(); }
};

}  // namespace quadsim::render
