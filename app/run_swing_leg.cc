// The single-leg swing experiment of thesis Sect. 3.2: the thesis leg on a
// fixed base, the foot on a circle, law (i) or (ii), plant analytic or Bullet.

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <sstream>

#include "app/csv_log.h"
#include "app/run_common.h"
#include "app/scenarios.h"
#include "controllers/leg/thesis_leg.h"
#include "controllers/swing/analytic_leg_plant.h"
#include "controllers/swing/circle_reference.h"
#include "controllers/swing/swing_controller.h"
#include "sim/physics.h"
#include "sim/urdf.h"
#include "app/render/image.h"
#include "app/render/renderer.h"
#include "sim/physics.h"

namespace quadsim::app {
namespace {

constexpr std::array<const char*, kJointsPerLeg> kJointLabels = {"abduction", "hip", "knee"};
// Circle samples checked for reach before the run: 0.1 deg apart.
constexpr int kReachSamples = 3600;
// Beyond this rate the simulation has exploded, whatever the controller.
constexpr double kMaxJointRate_rps = 1e3;

std::string vec_text(const Vec3& v) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

// A plant: one leg with a fixed base, stepped at dt under held torques.
class SwingPlant {
 public:
  virtual ~SwingPlant() = default;
  virtual void reset(const Vec3& q) = 0;
  virtual void step(const Vec3& tau) = 0;
  virtual swing::LegJointState state() const = 0;
  virtual Vec3 foot_position_0() const = 0;
};

// M q'' + C q' + G = tau of the leg's exact rigid-body model, RK4 (eq. 3.3).
class AnalyticPlant final : public SwingPlant {
 public:
  AnalyticPlant(const ThesisLegParams& params, double dt_s) : model_(params), dt_s_(dt_s) {}
  void reset(const Vec3& q) override { x_ = {q, Vec3::Zero()}; }
  void step(const Vec3& tau) override { x_ = swing::rk4_leg_step(model_, x_, tau, kThesisGravity_0, dt_s_); }
  swing::LegJointState state() const override { return x_; }
  Vec3 foot_position_0() const override { return model_.foot_position(x_.q); }

 private:
  ThesisLeg model_;
  double dt_s_;
  swing::LegJointState x_;
};

// The leg's URDF in a fixed-base Bullet world; the base frame is frame 0.
class BulletPlant final : public SwingPlant {
 public:
  BulletPlant(const RobotDescription& description, const sim::PhysicsOptions& options,
              std::array<int, kJointsPerLeg> joints, int foot_link)
      : world_(description, options), joints_(joints), foot_link_(foot_link) {}
  void reset(const Vec3& q) override {
    Eigen::VectorXd q_all = Eigen::VectorXd::Zero(world_.num_joints());
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) q_all[joints_[k]] = q[static_cast<int>(k)];
    world_.reset(Eigen::Isometry3d::Identity(), q_all);
  }
  void step(const Vec3& tau) override {
    Eigen::VectorXd t = Eigen::VectorXd::Zero(world_.num_joints());
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) t[joints_[k]] = tau[static_cast<int>(k)];
    world_.set_joint_torques(t);
    world_.step();
  }
  swing::LegJointState state() const override {
    const Eigen::VectorXd q = world_.joint_positions();
    const Eigen::VectorXd qd = world_.joint_velocities();
    swing::LegJointState s;
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      s.q[static_cast<int>(k)] = q[joints_[k]];
      s.qd[static_cast<int>(k)] = qd[joints_[k]];
    }
    return s;
  }
  Vec3 foot_position_0() const override { return world_.link_pose(foot_link_).translation(); }

 private:
  sim::PhysicsWorld world_;
  std::array<int, kJointsPerLeg> joints_;
  int foot_link_;
};

// PhysicsWorld's index of a movable joint: movable joints counted in description order.
int movable_joint_index(const RobotDescription& d, const std::string& name) {
  int k = 0;
  for (const JointDescription& j : d.joints) {
    if (j.type == JointDescription::Type::kFixed) continue;
    if (j.name == name) return k;
    ++k;
  }
  return -1;
}

ThesisLegParams leg_params(const std::string& inertia, ThesisDynamicsModel model) {
  return inertia == "rod" ? thesis_leg_params_rod(model) : thesis_leg_params_isotropic(model);
}

// Everything a run needs, loaded and checked.
struct SwingSetup {
  std::unique_ptr<ThesisLeg> controller_model;
  std::unique_ptr<SwingPlant> plant;
  swing::CircleParams circle;
  KneeBranch branch = KneeBranch::kBackward;
  swing::SwingParams law;
  std::string title;
};

swing::SwingParams law_params(const SwingLegConfig& c) {
  swing::SwingParams p;
  p.law = c.controller == "proposed" ? swing::SwingLaw::kProposed : swing::SwingLaw::kJacobianTranspose;
  p.proposed = {c.gains.kp_per_s2, c.gains.kd_per_s};
  const SwingJacobianTransposeConfig& jt = c.jacobian_transpose;
  p.jacobian_transpose = {jt.error_space == "joint" ? swing::ErrorSpace::kJoint : swing::ErrorSpace::kCartesian,
                          jt.kp_N_per_rad, jt.kd_Ns_per_rad, jt.kp_N_per_m, jt.kd_Ns_per_m};
  p.options.feedback_sign =
      c.feedback_sign == "corrected" ? swing::FeedbackSign::kCorrected : swing::FeedbackSign::kPrinted;
  p.options.feedforward = c.feedforward == "corrected" ? swing::Feedforward::kCorrected : swing::Feedforward::kPrinted;
  p.options.singular_sigma_m = c.singular_sigma_m;
  p.options.singular_damping = c.singular_damping;
  p.options.torque_limit_Nm = c.torque_limit_Nm;
  return p;
}

std::string law_name(const SwingLegConfig& c) {
  std::string s = c.controller == "proposed" ? "law (ii) proposed"
                                             : "law (i) J^T, " + c.jacobian_transpose.error_space + " errors";
  if (c.feedback_sign == "printed") s += ", printed sign";
  if (c.feedforward == "printed") s += ", printed J q''";
  return s;
}

// Every point of the circle must be reachable and off the singularities.
void check_reach(const SwingLegConfig& c, const SwingSetup& s, const std::string& file) {
  for (int i = 0; i < kReachSamples; ++i) {
    const double t = s.circle.period_s * i / kReachSamples;
    const swing::FootReference f = swing::circle_foot_reference(s.circle, t);
    try {
      swing::reference_from_foot(*s.controller_model, f, s.branch);
    } catch (const std::exception& e) {
      throw input_error(file, "swing_leg.reference",
                        "circle centre_m " + vec_text(c.reference.centre_m) + ", radius_m " +
                            std::to_string(c.reference.radius_m) + " passes " + vec_text(f.p_0) +
                            ", which the leg cannot follow (" + e.what() +
                            "); expected a circle inside the reach, away from the straight knee");
    }
  }
}

SwingSetup load_swing_setup(const RunConfig& config, const std::filesystem::path& config_file) {
  const SwingLegConfig& c = config.swing_leg;
  const std::string file = config_file.string();
  SwingSetup s;
  const ThesisDynamicsModel controller_dynamics =
      c.controller_dynamics == "exact" ? ThesisDynamicsModel::kExact : ThesisDynamicsModel::kAppendix;
  s.controller_model = std::make_unique<ThesisLeg>(leg_params(c.inertia, controller_dynamics));
  s.circle = {c.reference.centre_m, c.reference.radius_m, c.reference.period_s, c.reference.start_angle_rad};
  s.branch = c.reference.knee_branch == "backward" ? KneeBranch::kBackward : KneeBranch::kForward;
  s.law = law_params(c);
  check_reach(c, s, file);

  if (c.plant == "analytic") {
    // The plant is the exact rigid-body model (equal to the appendix model for isotropic inertias).
    s.plant = std::make_unique<AnalyticPlant>(leg_params(c.inertia, ThesisDynamicsModel::kExact), config.physics.dt_s);
  } else {
    if (c.urdf.path.empty())
      throw input_error(file, "swing_leg.urdf", "missing; plant bullet needs the leg's URDF (e.g. "
                                                "robots/thesis_leg/thesis_leg_isotropic.urdf)");
    const RobotDescription description = sim::load_urdf(c.urdf.path);
    sim::PhysicsOptions o = physics_options(config.physics);
    o.fixed_base = true;
    o.ground = false;
    o.gravity_W = kThesisGravity_0;
    if (c.joints.size() != kJointsPerLeg)
      throw input_error(file, "swing_leg.joints",
                        "has " + std::to_string(c.joints.size()) + " names; expected 3 (abduction, hip, knee)");
    const int foot = description.find_link(c.foot_link);
    if (foot < 0)
      throw input_error(file, "swing_leg.foot_link", "value '" + c.foot_link + "' is not a link of " + c.urdf.path.string());
    std::array<int, kJointsPerLeg> joints{};
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      joints[k] = movable_joint_index(description, c.joints[k]);
      if (joints[k] < 0)
        throw input_error(file, "swing_leg.joints[" + std::to_string(k) + "]",
                          "value '" + c.joints[k] + "' is not a movable joint of " + c.urdf.path.string());
    }
    s.plant = std::make_unique<BulletPlant>(description, o, joints, foot);
  }
  char title[256];
  std::snprintf(title, sizeof title, "%s: %s, %s plant, %s inertia, r = %.1f cm, T = %.2f s",
                std::filesystem::path(file).filename().c_str(), law_name(c).c_str(), c.plant.c_str(),
                c.inertia.c_str(), 100.0 * c.reference.radius_m, c.reference.period_s);
  s.title = title;
  return s;
}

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


// Figs. 3.15 / 3.27: the leg in its final pose and the path its foot traced, seen
// from -y (the X-Z plane of frame 0). Returns "" or what went wrong; the run goes on.
std::string render_leg_figure(const SwingLegConfig& c, const Vec3& q, const std::vector<Vec3>& path,
                              const std::filesystem::path& file) {
  constexpr int kWidth_px = 640, kHeight_px = 480;
  try {
    const std::filesystem::path urdf = c.urdf.path.empty()
                                           ? std::filesystem::path(QUADSIM_SOURCE_DIR) / "robots/thesis_leg/thesis_leg_isotropic.urdf"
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
    render::Camera camera;
    camera.target_W = Vec3(0.0, 0.0, -0.25);
    camera.eye_W = Vec3(0.25, -1.1, -0.15);
    camera.fov_deg = 35.0;
    render::write_png(file, render::render_robot_with_path(world.description(), render::link_poses(world), path, camera,
                                                           kWidth_px, kHeight_px));
    return "";
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadsim: leg figure skipped: %s\n", e.what());
    return e.what();
  }
}

}  // namespace

std::string validate_swing_leg(const RunConfig& config, const std::filesystem::path& config_file) {
  const SwingSetup s = load_swing_setup(config, config_file);
  return s.title;
}

RunResult run_swing_leg(const RunConfig& config, const RunOptions& options) {
  // Load everything that can fail on input before touching the out directory.
  const SwingLegConfig& c = config.swing_leg;
  SwingSetup setup = load_swing_setup(config, options.config_path);
  const LegModel& model = *setup.controller_model;
  SwingPlant& plant = *setup.plant;
  prepare_out_dir(config, options);
  CsvLog log(options.out_dir / "log.csv", swing_channels());

  // At rest at the first reference point.
  plant.reset(swing::circle_reference(model, setup.circle, setup.branch, 0.0).joint.q);
  const double dt = config.physics.dt_s;
  const long steps = std::lround(config.duration_s / dt);
  const long log_every = log_decimation(config.log.rate_hz, dt);
  const double stats_from_s = c.reference.period_s;  // after the first cycle

  double err_max = 0.0, err_max_all = 0.0, err_sq = 0.0, torque_max = 0.0;
  Vec3 joint_err_max = Vec3::Zero();
  long n_stats = 0, near_singular_steps = 0, saturated_steps = 0;
  double diverged_at = -1.0;
  std::string diverged_where;
  Vec3 qd_prev = Vec3::Zero();
  std::vector<double> row;
  std::vector<Vec3> foot_path;  // frame 0 = world of the fixed-base leg, at the log rate
  Progress progress(options.progress, config.duration_s);

  long step = 0;
  double t = 0.0;
  for (; step <= steps; ++step) {
    t = static_cast<double>(step) * dt;
    const swing::LegJointState x = plant.state();
    const Vec3 p_foot = plant.foot_position_0();
    const swing::SwingReference ref = swing::circle_reference(model, setup.circle, setup.branch, t);
    const double err = (p_foot - ref.foot.p_0).norm();
    // A non-finite or exploding state, or a foot far off the circle, ends the run.
    for (std::size_t k = 0; k < kJointsPerLeg && diverged_at < 0.0; ++k) {
      const int i = static_cast<int>(k);
      if (!std::isfinite(x.q[i]) || !std::isfinite(x.qd[i]) || std::abs(x.qd[i]) > kMaxJointRate_rps) {
        diverged_at = t;
        diverged_where = "joint " + std::string(kJointLabels[k]) + ": angle " + std::to_string(x.q[i]) + " rad, rate " +
                         std::to_string(x.qd[i]) + " rad/s";
      }
    }
    if (diverged_at < 0.0 && !(err <= c.diverged_foot_error_m)) {
      diverged_at = t;
      diverged_where = "foot " + std::to_string(err) + " m off the reference (limit " +
                       std::to_string(c.diverged_foot_error_m) + " m)";
    }
    if (diverged_at >= 0.0) break;

    swing::SwingInput in;
    in.q = x.q;
    in.qd = x.qd;
    in.ref = ref;
    in.g_0 = kThesisGravity_0;
    in.qdd_measured = step == 0 ? Vec3::Zero() : Vec3((x.qd - qd_prev) / dt);
    qd_prev = x.qd;
    const swing::SwingTorque u = swing::swing_torque(model, in, setup.law);

    err_max_all = std::max(err_max_all, err);
    if (t >= stats_from_s - 1e-12) {
      err_max = std::max(err_max, err);
      err_sq += err * err;
      ++n_stats;
      joint_err_max = joint_err_max.cwiseMax((ref.joint.q - x.q).cwiseAbs());
    }
    torque_max = std::max(torque_max, u.tau.cwiseAbs().maxCoeff());
    near_singular_steps += u.near_singular ? 1 : 0;
    saturated_steps += u.saturated ? 1 : 0;

    if (step % log_every == 0) {
      row.assign(1, t);
      for (int k = 0; k < 3; ++k)
        for (double v : {x.q[k], x.qd[k], u.tau[k], ref.joint.q[k], ref.joint.qd[k], ref.joint.qdd[k]}) row.push_back(v);
      for (int k = 0; k < 3; ++k) row.push_back(p_foot[k]);
      foot_path.push_back(p_foot);
      for (int k = 0; k < 3; ++k) row.push_back(ref.foot.p_0[k]);
      for (double v : {err, u.jacobian_sigma_min_m, u.near_singular ? 1.0 : 0.0, u.saturated ? 1.0 : 0.0})
        row.push_back(v);
      log.write(row);
    }
    if (step == steps) break;
    plant.step(u.tau);
    progress.update(t + dt);
  }
  progress.done();
  const double wall = progress.wall_s();

  RunResult result;
  result.diverged = diverged_at >= 0.0;
  nlohmann::json& s = result.summary;
  auto stat = [&](double v) { return n_stats > 0 ? nlohmann::json(v) : nlohmann::json(nullptr); };
  s["sim_time_s"] = t;
  s["wall_time_s"] = wall;
  s["real_time_factor"] = wall > 0.0 ? t / wall : 0.0;
  s["steps"] = step;
  s["controller"] = c.controller;
  s["law"] = law_name(c);
  s["plant"] = c.plant;
  s["foot_error_max_m"] = stat(err_max);
  s["foot_error_rms_m"] = stat(n_stats > 0 ? std::sqrt(err_sq / static_cast<double>(n_stats)) : 0.0);
  s["foot_error_max_whole_run_m"] = err_max_all;
  s["joint_error_max_rad"] = n_stats > 0 ? nlohmann::json({joint_err_max.x(), joint_err_max.y(), joint_err_max.z()})
                                         : nlohmann::json(nullptr);
  s["statistics_from_s"] = stats_from_s;
  s["torque_max_nm"] = torque_max;
  s["saturated_steps"] = saturated_steps;
  s["near_singular_steps"] = near_singular_steps;
  s["diverged"] = result.diverged;
  s["diverged_at_s"] = result.diverged ? nlohmann::json(diverged_at) : nlohmann::json(nullptr);
  s["diverged_where"] = diverged_where;
  s["fell"] = false;
  s["urdf_path"] = c.plant == "bullet" ? c.urdf.path.string() : "";
  s["inertia"] = c.inertia;
  s["controller_dynamics"] = c.controller_dynamics;
  s["state_source"] = c.plant == "bullet" ? "Bullet ground truth" : "analytic plant state";

  if (c.plots) {
    s["figure_error"] = render_leg_figure(c, plant.state().q, foot_path, options.out_dir / "leg_foot_path.png");
    const std::string problem = run_plot_script("plot_swing_leg.py", options.out_dir, setup.title, {"--stats-from-s", std::to_string(stats_from_s)});
    if (!problem.empty()) std::fprintf(stderr, "quadsim: plots skipped: %s\n", problem.c_str());
    s["plots_error"] = problem;
  }
  finish_summary(s, config, options);
  return result;
}

}  // namespace quadsim::app
