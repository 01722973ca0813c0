#include "app/render/recorder.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "app/outputs/output_file.h"
#include "app/render/renderer.h"
#include "app/render/video_writer.h"
#include "core/rotation.h"

namespace quadsim::render {
namespace {

constexpr double kContactRingRadius_m = 0.045;
constexpr double kFootholdRadius_m = 0.035;
const Rgba kForceColour(0.92, 0.2, 0.12, 1.0);
const Rgba kContactColour(0.1, 0.75, 0.25, 1.0);
const Rgba kFootholdColour(0.98, 0.8, 0.1, 1.0);
// Magenta: apart from the ground forces' red, the contacts' green, the footholds' yellow, the paths' blue.
const Rgba kPushColour(0.85, 0.1, 0.85, 1.0);
constexpr double kMinPush_N = 1e-9;  // smaller is no push

std::filesystem::path inside(const std::filesystem::path& out_dir, const std::string& p) {
  const std::filesystem::path path(p);
  return path.is_absolute() ? path : out_dir / path;
}

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

// The same columns for the command and the measurement (a mono font), so the two read as one table.
std::string velocity_line(const char* label, double vx, double vy, double wz) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%s vx %+.2f  vy %+.2f m/s  wz %+.2f rad/s", label, vx, vy, wz);
  return buf;
}

// The base's (vx, vy) in the heading (yaw-only) frame, as commands are given, and its yaw rate.
Vec3 measured_velocity(const BaseState& base) {
  const double yaw_rad = rpy_from_rotation(base.R_WB.toRotationMatrix()).z();
  const Vec3 v_heading = Eigen::AngleAxisd(-yaw_rad, Vec3::UnitZ()) * base.v_W;
  return Vec3(v_heading.x(), v_heading.y(), base.omega_W.z());
}

}  // namespace

struct Recorder::Impl {
  VideoConfig config;
  std::filesystem::path out_dir;
  double duration_s = 0.0;
  double half_step_s = 0.0;
  std::unique_ptr<SceneRenderer> renderer;
  std::unique_ptr<VideoWriter> video;
  std::filesystem::path video_file;
  std::filesystem::path frames_dir;
  std::string video_error;
  long next_frame = 0;
  long frames_rendered = 0;
  std::size_t next_snapshot = 0;
  std::vector<double> snapshot_times;
  std::vector<std::string> snapshots_written;
  double render_wall_s = 0.0;
  bool finished = false;

  bool frames_wanted() const { return video != nullptr || !frames_dir.empty(); }
  double frame_time(long k) const { return static_cast<double>(k) / config.fps; }
  bool frame_due(double t) const {
    const double tk = frame_time(next_frame);
    return frames_wanted() && tk <= t + half_step_s && tk < duration_s - 1e-9;
  }
  bool snapshot_due(double t) const {
    return next_snapshot < snapshot_times.size() && snapshot_times[next_snapshot] <= t + half_step_s;
  }

  void fail_video(const std::string& message) {
    video_error = message;
    video.reset();
    std::fprintf(stderr, "quadsim: video: %s\n  the run goes on without video; its other outputs are kept\n",
                 message.c_str());
  }

  // measured: the base's velocity in the heading frame (vx, vy) and its yaw rate, when known.
  void record(double t, const sim::PhysicsWorld& world, Overlay overlay, const OverlayInfo& info,
              const std::optional<Vec3>& measured = std::nullopt) {
    if (!(frame_due(t) || snapshot_due(t))) return;
    const auto t0 = std::chrono::steady_clock::now();
    for (const Vec3& p : info.footholds_W)
      if (config.overlay.footholds)
        overlay.markers.push_back({Marker::Kind::kDisc, p, kFootholdRadius_m, kFootholdColour});
    if (config.overlay.pushes && config.overlay.push_scale_m_per_N > 0.0 && info.push_force_W.norm() > kMinPush_N) {
      // The arrow ends at the base: the force as it pushes in.
      const Vec3 p_base_W = world.base_pose().translation();
      overlay.arrows.push_back(
          {p_base_W - config.overlay.push_scale_m_per_N * info.push_force_W, p_base_W, kPushColour});
    }
    if (config.overlay.text) {
      overlay.text.push_back(format("t %6.2f s", t));
      if (!info.gait.empty()) overlay.text.push_back("gait " + info.gait);
      if (info.command)
        overlay.text.push_back(velocity_line("cmd ", info.command->vx_mps, info.command->vy_mps,
                                             info.command->wz_rps));
      if (measured) overlay.text.push_back(velocity_line("meas", measured->x(), measured->y(), measured->z()));
      overlay.text.insert(overlay.text.end(), info.text.begin(), info.text.end());
    }
    const Camera camera = resolve_camera(config.camera, t, world.base_pose().translation());
    const Image image = renderer->render(link_poses(world), camera, overlay);
    while (frame_due(t)) {
      if (video) {
        try {
          video->write(image);
        } catch (const VideoError& e) {
          fail_video(e.what());
        }
      }
      if (!frames_dir.empty()) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%05ld.png", next_frame);
        write_png(frames_dir / name, image);
      }
      ++next_frame;
      ++frames_rendered;
    }
    while (snapshot_due(t)) {
      char name[48];
      std::snprintf(name, sizeof name, "snapshot_%.3fs.png", snapshot_times[next_snapshot]);
      write_png(out_dir / name, image);
      snapshots_written.push_back((out_dir / name).string());
      ++next_snapshot;
    }
    render_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
};

Recorder::Recorder(const VideoConfig& config, const std::filesystem::path& out_dir, const sim::PhysicsWorld& world,
                   double duration_s)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.config = config;
  m.out_dir = out_dir;
  m.duration_s = duration_s;
  m.half_step_s = world.dt_s() / 2.0;
  if (!config.wanted()) return;
  m.snapshot_times = config.snapshot_times_s;
  std::sort(m.snapshot_times.begin(), m.snapshot_times.end());
  SceneOptions scene;
  scene.terrain = world.options().terrain;
  scene.ground = world.options().ground;
  scene.shadows = config.shadows;
  scene.supersample = config.supersample;
  m.renderer = std::make_unique<SceneRenderer>(world.description(), scene, config.width, config.height);
  if (!config.frames_dir.empty()) {
    m.frames_dir = inside(out_dir, config.frames_dir);
    std::filesystem::create_directories(m.frames_dir);
  }
  if (config.enabled) {
    m.video_file = inside(out_dir, config.file);
    if (m.video_file.has_parent_path()) std::filesystem::create_directories(m.video_file.parent_path());
    try {
      m.video = std::make_unique<VideoWriter>(
          VideoSettings{m.video_file, config.width, config.height, config.fps, config.ffmpeg});
    } catch (const VideoError& e) {
      m.fail_video(e.what());
    }
  }
}

Recorder::~Recorder() = default;

bool Recorder::active() const { return impl_->renderer != nullptr; }

bool Recorder::due(double time_s) const {
  return active() && (impl_->frame_due(time_s) || impl_->snapshot_due(time_s));
}

void Recorder::on_step(double time_s, const sim::Quadruped& quadruped, const OverlayInfo& info) {
  if (!due(time_s)) return;
  Overlay overlay;
  const OverlayConfig& oc = impl_->config.overlay;
  for (const LegState& leg : quadruped.state().legs) {
    if (!leg.contact) continue;
    if (oc.contacts) overlay.markers.push_back({Marker::Kind::kRing, leg.p_contact_W, kContactRingRadius_m, kContactColour});
    if (oc.forces && oc.force_scale_m_per_N > 0.0)
      overlay.arrows.push_back({leg.p_contact_W, leg.p_contact_W + oc.force_scale_m_per_N * leg.f_contact_W, kForceColour});
  }
  impl_->record(time_s, quadruped.physics(), std::move(overlay), info, measured_velocity(quadruped.state().base));
}

void Recorder::on_step(double time_s, const sim::PhysicsWorld& world, const OverlayInfo& info) {
  if (!due(time_s)) return;
  impl_->record(time_s, world, Overlay{}, info);
}

app::Summary Recorder::finish() {
  Impl& m = *impl_;
  if (m.video && !m.finished) {
    try {
      m.video->close();
    } catch (const VideoError& e) {
      m.fail_video(e.what());
    }
  }
  m.finished = true;
  nlohmann::json j;
  j["file"] = m.config.enabled && m.video_error.empty() ? nlohmann::json(m.video_file.string()) : nlohmann::json(nullptr);
  j["frames"] = m.frames_rendered;
  j["fps"] = m.config.fps;
  j["width"] = m.config.width;
  j["height"] = m.config.height;
  j["frames_dir"] = m.frames_dir.empty() ? nlohmann::json(nullptr) : nlohmann::json(m.frames_dir.string());
  j["snapshots"] = m.snapshots_written;
  j["render_wall_s"] = m.render_wall_s;
  j["error"] = m.video_error.empty() ? nlohmann::json(nullptr) : nlohmann::json(m.video_error);
  return j;
}

bool Recorder::video_failed() const { return !impl_->video_error.empty(); }

}  // namespace quadsim::render
