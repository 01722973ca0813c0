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
    v("mode", mode, kCameraModeNames);
    v("distance_m", distance_m, config::between(0.1, 100.0));
    v("azimuth_deg", azimuth_deg, config::between(-360.0, 360.0));
    v("elevation_deg", elevation_deg, config::between(-89.0, 89.0));
    v("target_offset_m", target_offset_m);
    v("orbit_rate_deg_per_s", orbit_rate_deg_per_s, config::between(-360.0, 360.0));
    v("position_m", position_m);
    v("target_m", target_m);
    v("fov_deg", fov_deg, config::between(5.0, 120.0));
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
    v("forces", forces);
    v("contacts", contacts);
    v("footholds", footholds);
    v("pushes", pushes);
    v("text", text);
    v("force_scale_m_per_N", force_scale_m_per_N, config::between(0.0, 1.0));
    v("push_scale_m_per_N", push_scale_m_per_N, config::between(0.0, 1.0));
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
    v("enabled", enabled);
    v("file", file);
    v("width", width, config::between(16, 4096));
    v("height", height, config::between(16, 4096));
    v("fps", fps, config::between(1.0, 240.0));
    v("frames_dir", frames_dir);
    v("snapshot_times_s", snapshot_times_s, config::non_negative());
    v("ffmpeg", ffmpeg);
    v("shadows", shadows);
    v("supersample", supersample, config::between(1, 4));
    v("camera", camera);
    v("overlay", overlay);
  }
  // Whether a run has anything to render.
  bool wanted() const { return enabled || !frames_dir.empty() || !snapshot_times_s.empty(); }
};

}  // namespace quadsim::render
