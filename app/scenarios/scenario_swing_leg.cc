// The single-leg swing experiment of thesis Sect. 3.2: the thesis leg on a
// fixed base, the foot on a circle, law (i) or (ii), plant analytic or Bullet.

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <sstream>

#include "app/config/data_dir.h"
#include "app/scenarios/observers.h"
#include "core/input_error.h"
#include "app/plant/quadruped_plant.h"
#include "app/render/image.h"
#include "app/render/renderer.h"
#include "app/run/run_common.h"
#include "app/scenarios/render_tools.h"
#include "app/scenarios/scenario.h"
#include "app/scenarios/swing_leg_setup.h"
#include "controllers/leg/thesis_leg.h"
#include "controllers/swing/analytic_leg_plant.h"
#include "controllers/swing/circle_reference.h"
#include "controllers/swing/swing_controller.h"
#include "sim/physics.h"
#include "sim/urdf.h"

namespace quadsim::app {
namespace {

constexpr std::array<const char*, kJointsPerLeg> kJointLabels = {"abduction", "hip", "knee"};
// Beyond this rate the simulation has exploded, whatever the controller.
constexpr double kMaxJointRate_rps = 1e3;

}  // namespace

std::vector<std::string> swing_channels() {
  std::vector<std::string> c = {"time_s"};
  for (const char* j : kJointLabels)
    for (const char* what : {"_q_rad", "_qd_rps", "_tau_Nm", "_q_ref_rad", "_qd_ref_rps", "_qdd_ref_rps2"})
      c.push_back(std::string(j) + what);
  for (const char* p : {"foot_", "foot_ref_"})
    for (const char* axis : {"x", "y", "z"}) c.push_back(std::string(p) + axis + "_m");
  for (const char* name : {"foot_error_m", "jacobian_sigma_min_m", "near_singular_bool", "saturated_bool"})
    c.emplace_back(name);
  return c;
}

namespace {


// Figs. 3.15 / 3.27: the leg in its final pose and the path its foot traced, seen
// from -y (the X-Z plane of frame 0). Returns "" or what went wrong; the run goes on.
std::string render_leg_figure(const SwingLegConfig& c, const Vec3& q, const std::vector<Vec3>& path,
                              const std::filesystem::path& file) {
  constexpr int kWidth_px = 640, kHeight_px = 480;
  try {
    const std::filesystem::path urdf = c.urdf.path.empty()
                                           ? data_dir() / "robots/thesis_leg/thesis_leg_isotropic.urdf"
                                           : c.urdf.path;
    sim::PhysicsOptions o;
    o.fixed_base = true;
    o.ground = false;
    sim::PhysicsWorld world(sim::load_urdf(urdf), o);
    Eigen::VectorXd Q = Eigen::VectorXd::Zero(world.num_joints());
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      const int j = world.joint_index(c.joints[k]);
      if (j >= 0) Q[j] = q[k];
    }
    world.reset(Eigen::Isometry3d::Identity(), Q);
    // Straight from -y onto the foot path's plane, so that the axes' scale is exact there.
    double y_path_m = 0.0;
    for (const Vec3& p : path) y_path_m += p.y() / static_cast<double>(path.size());
    render::Camera camera;
    camera.target_W = Vec3(0.0, y_path_m, -0.25);
    camera.eye_W = Vec3(0.0, y_path_m - 1.1, -0.25);
    camera.fov_deg = 35.0;
    const render::Image view = render::render_robot_with_path(world.description(), render::link_poses(world), path, camera,
                                                              kWidth_px, kHeight_px);
    render::write_png(file, with_xz_axes_cm(view, camera, y_path_m, "leg in its final pose and the foot path, frame 0, seen from -y"));
    return "";
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadsim: leg figure skipped: %s\n", e.what());
    return e.what();
  }
}


struct SwingLegState {
  double time_s = 0.0;
  swing::LegJointState joint;
  Vec3 p_foot_0 = Vec3::Zero();  // where the plant's foot is, frame 0
};

struct NoCommand {};
struct NoSchedule {
  NoCommand at(double) const { return {}; }
};

// A SwingPlant as the loop's plant: time, divergence, a perfect sensor.
class SwingLoopPlant {
 public:
  SwingLoopPlant(SwingPlant& plant, double dt_s) : plant_(plant), dt_s_(dt_s) {}
  SwingLegState state() const { return {static_cast<double>(steps_) * dt_s_, plant_.state(), plant_.foot_position_0()}; }
  std::optional<std::string> divergence(const SwingLegState& s) const {
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      const int i = static_cast<int>(k);
      if (!std::isfinite(s.joint.q[i]) || !std::isfinite(s.joint.qd[i]) || std::abs(s.joint.qd[i]) > kMaxJointRate_rps)
        return "joint " + std::string(kJointLabels[k]) + ": angle " + std::to_string(s.joint.q[i]) + " rad, rate " +
               std::to_string(s.joint.qd[i]) + " rad/s";
    }
    return std::nullopt;
  }
  SwingLegState sense(const SwingLegState& truth) const { return truth; }
  void step(const Vec3& tau) {
    plant_.step(tau);
    ++steps_;
  }

 private:
  SwingPlant& plant_;
  double dt_s_;
  long steps_ = 0;
};

struct SwingLegOutput {
  Vec3 torques = Vec3::Zero();
  swing::SwingReference ref;
  swing::SwingTorque law;
};

// The swing law tracking the circle; q'' is measured by differencing q'.
class SwingLegController {
 public:
  SwingLegController(const SwingSetup& setup, double dt_s) : setup_(setup), dt_s_(dt_s) {}
  SwingLegOutput compute(const SwingLegState& s, const NoCommand&) {
    SwingLegOutput out;
    out.ref = swing::circle_reference(*setup_.controller_model, setup_.circle, setup_.branch, s.time_s);
    swing::SwingInput in;
    in.q = s.joint.q;
    in.qd = s.joint.qd;
    in.ref = out.ref;
    in.g_0 = kThesisGravity_0;
    in.qdd_measured = first_ ? Vec3::Zero() : Vec3((s.joint.qd - qd_prev_) / dt_s_);
    qd_prev_ = s.joint.qd;
    first_ = false;
    out.law = swing::swing_torque(*setup_.controller_model, in, setup_.law);
    out.torques = out.law.tau;
    return out;
  }

 private:
  const SwingSetup& setup_;
  double dt_s_;
  bool first_ = true;
  Vec3 qd_prev_ = Vec3::Zero();
};

using SwingStep = Step<SwingLegState, NoCommand, SwingLegOutput>;

// Foot and joint errors after the first cycle, torques, singular and saturated steps.
class SwingEvaluator final : public Observer<SwingStep> {
 public:
  SwingEvaluator(const SwingLegConfig& c) : c_(c), stats_from_s(c.reference.circle.period_s) {}
  std::optional<Stop> on_step(const SwingStep& step) override {
    const SwingLegState& s = step.truth;
    const swing::SwingReference& ref = step.output.ref;
    const double err = (s.p_foot_0 - ref.foot.p_0).norm();
    if (!(err <= c_.diverged_foot_error_m))
      return Stop{Stop::Kind::kDiverged, "foot " + std::to_string(err) + " m off the reference (limit " +
                                             std::to_string(c_.diverged_foot_error_m) + " m)"};
    const swing::SwingTorque& u = step.output.law;
    err_max_all = std::max(err_max_all, err);
    if (s.time_s >= stats_from_s - 1e-12) {
      err_max = std::max(err_max, err);
      err_sq += err * err;
      ++n_stats;
      joint_err_max = joint_err_max.cwiseMax((ref.joint.q - s.joint.q).cwiseAbs());
    }
    torque_max = std::max(torque_max, u.tau.cwiseAbs().maxCoeff());
    near_singular_steps += u.near_singular ? 1 : 0;
    saturated_steps += u.saturated ? 1 : 0;
    final_q = s.joint.q;
    return std::nullopt;
  }

 private:
  const SwingLegConfig& c_;

 public:
  const double stats_from_s;
  double err_max = 0.0, err_max_all = 0.0, err_sq = 0.0, torque_max = 0.0;
  Vec3 joint_err_max = Vec3::Zero();
  Vec3 final_q = Vec3::Zero();
  long n_stats = 0, near_singular_steps = 0, saturated_steps = 0;
};

void append_swing_row(const SwingStep& step, std::vector<double>& row) {
  const SwingLegState& x = step.truth;
  const swing::SwingReference& ref = step.output.ref;
  const swing::SwingTorque& u = step.output.law;
  row.push_back(x.time_s);
  for (int k = 0; k < 3; ++k)
    for (double v : {x.joint.q[k], x.joint.qd[k], u.tau[k], ref.joint.q[k], ref.joint.qd[k], ref.joint.qdd[k]})
      row.push_back(v);
  for (int k = 0; k < 3; ++k) row.push_back(x.p_foot_0[k]);
  for (int k = 0; k < 3; ++k) row.push_back(ref.foot.p_0[k]);
  for (double v : {(x.p_foot_0 - ref.foot.p_0).norm(), u.jacobian_sigma_min_m, u.near_singular ? 1.0 : 0.0,
                   u.saturated ? 1.0 : 0.0})
    row.push_back(v);
}

// The foot's path at the log rate, for the leg figure.
class FootPathObserver final : public Observer<SwingStep> {
 public:
  explicit FootPathObserver(long every) : every_(every) {}
  std::optional<Stop> on_step(const SwingStep& step) override {
    if (step.index % every_ == 0) path.push_back(step.truth.p_foot_0);
    return std::nullopt;
  }
  std::vector<Vec3> path;

 private:
  long every_;
};

class SwingLegScenario final : public Scenario {
 public:
  SwingLegScenario(const RunConfig& config, const std::filesystem::path& config_path)
      : config_(config), setup_(load_swing_setup(config, config_path)), eval_(config_.swing_leg) {}
  std::string describe() const override { return setup_.title; }

  void start(const UserParts& user, const RunOptions* outputs) override {
    if (user.controller)
      throw input_error(config_.robot.path.empty() ? std::string("swing_leg") : config_.robot.path.string(), "controller",
                        "scenario swing_leg runs the thesis's single-leg laws; a user controller needs scenario stand or locomotion");
    if (outputs) out_lock_.emplace(prepare_out_dir(config_, *outputs));
    // At rest at the first reference point.
    setup_.plant->reset(swing::circle_reference(*setup_.controller_model, setup_.circle, setup_.branch, 0.0).joint.q);
    const double dt = config_.physics.dt_s;
    const long log_every = log_decimation(config_.log.rate_hz, dt);
    plant_ = std::make_unique<SwingLoopPlant>(*setup_.plant, dt);
    controller_ = std::make_unique<SwingLegController>(setup_, dt);
    loop_ = std::make_unique<SwingLoop>(*plant_, schedule_, *controller_);
    loop_->set_interrupt_check(user.interrupted);
    loop_->add(&eval_);
    if (outputs) {
      log_ = std::make_unique<LogObserver<SwingStep>>(outputs->out_dir / "log.csv", swing_channels(), log_every, append_swing_row);
      loop_->add(log_.get());
    }
    foot_path_ = std::make_unique<FootPathObserver>(log_every);
    loop_->add(foot_path_.get());
    if (user.progress) {
      progress_ = std::make_unique<Progress>(true, config_.duration_s);
      progress_line_ = std::make_unique<ProgressObserver<SwingStep>>(*progress_);
      loop_->add(progress_line_.get());
    }
    for (const auto& o : user.observers) add_user_observer(o);
  }
  void add_user_observer(std::shared_ptr<quadsim::Observer>) override {
    throw input_error("swing_leg", "observer", "scenario swing_leg has no robot state to observe; an observer needs scenario stand or locomotion");
  }
  std::optional<Stop> step() override { return loop_->step(); }
  std::optional<Stop> check() override { return loop_->check(); }
  const LoopResult& loop() const override { return loop_->result(); }
  double time_s() const override { return plant_->state().time_s; }
  void add_figures(Summary& s) const override;
  bool finish_outputs(Summary& s, const RunOptions* outputs) override;

 private:
  using SwingLoop = Loop<SwingLoopPlant, NoSchedule, SwingLegController, SwingStep>;
  RunConfig config_;
  SwingSetup setup_;
  NoSchedule schedule_;
  SwingEvaluator eval_;
  std::optional<OutDirLock> out_lock_;
  std::unique_ptr<SwingLoopPlant> plant_;
  std::unique_ptr<SwingLegController> controller_;
  std::unique_ptr<SwingLoop> loop_;
  std::unique_ptr<LogObserver<SwingStep>> log_;
  std::unique_ptr<FootPathObserver> foot_path_;
  std::unique_ptr<Progress> progress_;
  std::unique_ptr<ProgressObserver<SwingStep>> progress_line_;
};

void SwingLegScenario::add_figures(Summary& s) const {
  const SwingLegConfig& c = config_.swing_leg;
  const SwingEvaluator& eval = eval_;
  const long n = eval.n_stats;
  auto stat = [&](double v) { return n > 0 ? nlohmann::json(v) : nlohmann::json(nullptr); };
  s["controller"] = swing::kSwingLawNames(c.law.law);
  s["law"] = law_name(c);
  s["plant"] = kSwingPlantNames(c.plant);
  s["foot_error_max_m"] = stat(eval.err_max);
  s["foot_error_rms_m"] = stat(n > 0 ? std::sqrt(eval.err_sq / static_cast<double>(n)) : 0.0);
  s["foot_error_max_whole_run_m"] = eval.err_max_all;
  s["joint_error_max_rad"] = n > 0 ? nlohmann::json({eval.joint_err_max.x(), eval.joint_err_max.y(), eval.joint_err_max.z()})
                                   : nlohmann::json(nullptr);
  s["statistics_from_s"] = eval.stats_from_s;
  s["torque_max_nm"] = eval.torque_max;
  s["saturated_steps"] = eval.saturated_steps;
  s["near_singular_steps"] = eval.near_singular_steps;
  s["urdf_path"] = c.plant == SwingPlantKind::kBullet ? c.urdf.path.string() : "";
  s["inertia"] = kInertiaNames(c.inertia);
  s["controller_dynamics"] = kDynamicsNames(c.controller_dynamics);
  s["state_source"] = c.plant == SwingPlantKind::kBullet ? "Bullet ground truth" : "analytic plant state";
}

bool SwingLegScenario::finish_outputs(Summary& s, const RunOptions* outputs) {
  if (progress_) progress_->done();
  if (log_) log_->sync();  // on disk before the summary that says the run finished
  const SwingLegConfig& c = config_.swing_leg;
  if (!outputs || !c.plots) return false;
  s["figure_error"] = render_leg_figure(c, setup_.plant->state().q, foot_path_->path, outputs->out_dir / "leg_foot_path.png");
  if (outputs->progress) std::fprintf(stderr, "  plotting (scripts/plot_swing_leg.py) ...\n");
  const std::string problem = run_plot_script("plot_swing_leg.py", outputs->out_dir, setup_.title,
                                              {"--stats-from-s", std::to_string(eval_.stats_from_s)});
  if (!problem.empty()) std::fprintf(stderr, "quadsim: plots skipped: %s\n", problem.c_str());
  s["plots_error"] = problem;
  return false;
}

}  // namespace

std::unique_ptr<Scenario> prepare_swing_leg(const RunConfig& config, const std::filesystem::path& config_path) {
  // The config's own video keys (the command line's --video and --frames are refused in main).
  const char* video_key = config.video.enabled                     ? "video.enabled"
                          : !config.video.frames_dir.empty()       ? "video.frames_dir"
                          : !config.video.snapshot_times_s.empty() ? "video.snapshot_times_s"
                                                                   : nullptr;
  if (video_key) throw input_error(config_path.string(), video_key, "scenario swing_leg records no video (it has no world to film); remove it");
  return std::make_unique<SwingLegScenario>(config, config_path);
}

}  // namespace quadsim::app
