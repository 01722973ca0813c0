// The locomotion scenario: the Laikago walks under the gait scheduler, the
// MPC in stance and the proposed swing law, through a command schedule,
// pushes and terrain.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "app/csv_log.h"
#include "app/locomotion_config.h"
#include "app/render/recorder.h"
#include "app/run_common.h"
#include "app/scenarios.h"
#include "core/rotation.h"
#include "sim/quadruped.h"

namespace quadsim::app {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A seeded height field of bumps up to amplitude_m, smoothed over neighbours,
// flat around the start.
sim::Terrain make_terrain(const TerrainConfig& tc, unsigned seed) {
  sim::Terrain t;
  t.friction = tc.friction;
  if (tc.type == "flat") return t;
  if (tc.type == "step") {
    t.type = sim::Terrain::Type::kStep;
    t.step_x_m = tc.step_x_m;
    t.step_height_m = tc.step_height_m;
    return t;
  }
  t.type = sim::Terrain::Type::kHeightField;
  t.spacing_m = tc.spacing_m;
  t.rows = t.cols = static_cast<int>(std::lround(tc.size_m / tc.spacing_m)) + 1;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, tc.amplitude_m);
  std::vector<double> raw(static_cast<std::size_t>(t.rows) * t.cols);
  for (double& h : raw) h = u(rng);
  t.heights_m.assign(raw.size(), 0.0);
  const double half = (t.cols - 1) / 2.0;
  for (int r = 0; r < t.rows; ++r) {
    for (int c = 0; c < t.cols; ++c) {
      const double x = (c - half) * t.spacing_m, y = (r - half) * t.spacing_m;
      if (std::hypot(x, y) < tc.flat_radius_m) continue;
      double sum = 0.0;
      int n = 0;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const int rr = std::clamp(r + dr, 0, t.rows - 1), cc = std::clamp(c + dc, 0, t.cols - 1);
          sum += raw[static_cast<std::size_t>(rr) * t.cols + cc];
          ++n;
        }
      // Smoothing shrinks the peaks; rescale so bumps still reach the amplitude.
      t.heights_m[static_cast<std::size_t>(r) * t.cols + c] = std::min(tc.amplitude_m, 1.5 * sum / n);
    }
  }
  return t;
}

LocomotionParams make_params(const LocomotionConfig& lc, const sim::RobotConfig& robot,
                             const std::filesystem::path& file) {
  LocomotionParams p;
  p.body_height_m = lc.body_height_m;
  mpc::MpcParams& m = p.mpc;
  m.mass_kg = lc.mpc.mass_kg;
  m.inertia_B = lc.mpc.inertia_diag_kgm2.asDiagonal();
  m.horizon_steps = lc.mpc.horizon_steps;
  m.dt_s = lc.mpc.dt_s;
  if (lc.mpc.state_weights.size() != static_cast<std::size_t>(mpc::kStateDim))
    throw input_error(file.string(), "locomotion.mpc.state_weights",
                      "has " + std::to_string(lc.mpc.state_weights.size()) + " entries; expected 13 (roll..vz, gravity)");
  for (int i = 0; i < mpc::kStateDim; ++i) m.state_weights[i] = lc.mpc.state_weights[i];
  m.force_weight = lc.mpc.force_weight;
  m.mu = lc.mpc.mu;
  m.fz_min_N = lc.mpc.fz_min_N;
  m.fz_max_N = lc.mpc.fz_max_N;
  if (!(m.fz_min_N < m.fz_max_N))
    throw input_error(file.string(), "locomotion.mpc.fz_min_N", "expected fz_min_N < fz_max_N");
  m.solver.tol = lc.mpc.tol;
  m.solver.max_iter = lc.mpc.max_iter;
  m.solver.wall_time_budget_s = lc.mpc.wall_time_budget_s;
  m.solver.tuning.sparse_ldl = lc.mpc.linear_solver == "sparse_ldl";
  p.mpc_rate_hz = lc.mpc.rate_hz;
  p.mpc_async = lc.mpc.async;
  p.mpc_async_latency_s = lc.mpc.async_latency_s;
  if (lc.mpc.async_latency_s > 1.0 / lc.mpc.rate_hz + 1e-12)
    throw input_error(file.string(), "locomotion.mpc.async_latency_s",
                      "longer than one MPC period; expected <= 1 / locomotion.mpc.rate_hz");
  p.swing_gains.kp_per_s2 = lc.swing_kp_per_s2;
  p.swing_gains.kd_per_s = lc.swing_kd_per_s;
  p.swing_apex_m = lc.swing_apex_m;
  p.foothold.velocity_gain_s = lc.foothold_velocity_gain_s;
  p.foothold.max_step_m = lc.foothold_max_step_m;
  p.early_contact_progress = lc.early_contact_progress;
  p.lost_contact_grace_s = lc.lost_contact_grace_s;
  p.search_speed_mps = lc.search_speed_mps;
  p.search_depth_m = lc.search_depth_m;
  p.stance_kd_Nms_per_rad = lc.stance_kd_Nms_per_rad;
  p.stance_leg_gravity_compensation = lc.stance_leg_gravity_compensation;
  p.torque_limit_Nm = robot.torque_limit_Nm;
  p.foot_radius_m = robot.foot_radius_m;
  return p;
}

// The segment in force at t (a default one before the first).
CommandSegment segment_at(const std::vector<CommandSegment>& commands, double t) {
  CommandSegment c;
  for (const CommandSegment& s : commands) {
    if (s.t_s > t + 1e-12) break;
    c = s;
  }
  return c;
}

// Gaussian noise on what the controller sees; the simulator's state is untouched.
RobotState estimate(const RobotState& truth, const EstimationConfig& e, std::mt19937_64& rng) {
  RobotState s = truth;
  std::normal_distribution<double> n(0.0, 1.0);
  auto noisy = [&](Vec3& v, double sd) {
    if (sd > 0.0)
      for (int i = 0; i < 3; ++i) v[i] += sd * n(rng);
  };
  noisy(s.base.p_W, e.position_noise_m);
  noisy(s.base.v_W, e.velocity_noise_mps);
  noisy(s.base.omega_W, e.angular_velocity_noise_rps);
  if (e.orientation_noise_rad > 0.0) {
    Vec3 d(n(rng), n(rng), n(rng));
    d *= e.orientation_noise_rad;
    s.base.R_WB = (Quat(Eigen::AngleAxisd(d.norm(), d.norm() > 0 ? Vec3(d.normalized()) : Vec3::UnitX())) * s.base.R_WB)
                      .normalized();
  }
  for (LegState& ls : s.legs) {
    noisy(ls.q, e.joint_angle_noise_rad);
    noisy(ls.qd, e.joint_rate_noise_rps);
  }
  return s;
}

struct GaitChange {
  double t_s;
  Gait gait;
};

std::vector<std::string> locomotion_channels() {
  std::vector<std::string> c = state_channels();
  for (const char* k : {"cmd_vx_mps", "cmd_vy_mps", "cmd_wz_rps", "height_ref_m", "pitch_ref_rad", "mpc_iterations_count"}) c.emplace_back(k);
  // What the controller was given: the truth unless `estimation` adds noise.
  for (const char* k : {"seen_base_z_m", "seen_base_roll_rad", "seen_base_pitch_rad", "seen_base_vx_mps",
                        "seen_base_vy_mps", "seen_base_vz_mps"})
    c.emplace_back(k);
  for (Leg leg : kAllLegs) {
    const std::string l(name(leg));
    for (const char* k : {"_stance_bool", "_scheduled_stance_bool", "_searching_bool", "_early_contact_bool",
                          "_lost_contact_bool"})
      c.push_back(l + k);
    for (const char* axis : {"x", "y", "z"}) c.push_back(l + "_f_mpc_" + axis + "_N");
    for (const char* axis : {"x", "y", "z"}) c.push_back(l + "_foot_ref_" + axis + "_m");
    for (const char* axis : {"x", "y", "z"}) c.push_back(l + "_foothold_" + axis + "_m");
    for (const char* j : {"abduction", "hip", "knee"}) c.push_back(l + "_" + j + "_q_ref_rad");
  }
  return c;
}

void append_seen_state(const RobotState& seen, std::vector<double>& row) {
  const Vec3 rpy = rpy_from_rotation(seen.base.R_WB.toRotationMatrix());
  row.push_back(seen.base.p_W.z());
  row.push_back(rpy.x());
  row.push_back(rpy.y());
  for (int i = 0; i < 3; ++i) row.push_back(seen.base.v_W[i]);
}

void append_diagnostics(const Command& cmd, const RobotState& seen, const LocomotionDiagnostics& d,
                        std::vector<double>& row) {
  row.push_back(cmd.vx_mps);
  row.push_back(cmd.vy_mps);
  row.push_back(cmd.wz_rps);
  row.push_back(d.height_ref_m);
  row.push_back(d.pitch_ref_rad);
  row.push_back(d.mpc_solved_this_step ? d.mpc_iterations : 0.0);
  append_seen_state(seen, row);
  for (const LegDiagnostics& l : d.legs) {
    row.push_back(l.phase == LegPhase::kStance);
    row.push_back(l.scheduled == LegPhase::kStance);
    row.push_back(l.searching);
    row.push_back(l.early_contact_event);
    row.push_back(l.lost_contact_event);
    for (int i = 0; i < 3; ++i) row.push_back(l.f_W[i]);
    for (int i = 0; i < 3; ++i) row.push_back(l.p_ref_W[i]);
    for (int i = 0; i < 3; ++i) row.push_back(l.foothold_W[i]);
    for (int i = 0; i < 3; ++i) row.push_back(l.q_ref[i]);
  }
}

}  // namespace

Gait load_gait(const std::filesystem::path& file) {
  GaitFile gf;
  config::ConfigReader::read_file(file, gf, config::load_yaml(file));
  const std::string f = file.string();
  auto check4 = [&](std::size_t n, const char* key) {
    if (n != kNumLegs) throw input_error(f, key, "has " + std::to_string(n) + " entries; expected 4 (FR, FL, RR, RL)");
  };
  check4(gf.duty_factor.size(), "duty_factor");
  check4(gf.initial_phase.size(), "initial_phase");
  check4(gf.initial_state.size(), "initial_state");
  Gait g;
  g.name = file.stem().string();
  g.stance_duration_s = gf.stance_duration_s;
  for (Leg leg : kAllLegs) {
    const std::size_t i = index(leg);
    g.duty_factor[i] = gf.duty_factor[i];
    g.initial_phase[i] = gf.initial_phase[i];
    const std::string& s = gf.initial_state[i];
    if (s != "swing" && s != "stance")
      throw input_error(f, "initial_state[" + std::to_string(i) + "]", "value '" + s + "', expected swing or stance");
    g.initial_state[i] = s == "swing" ? LegPhase::kSwing : LegPhase::kStance;
  }
  if (!next_all_stance(g, 0.0, 0.0))
    throw input_error(f, "duty_factor", "no instant has all four legs in stance; gait changes need one");
  return g;
}

namespace {

// Every input of a locomotion run, loaded and checked (throws InputError).
struct LocomotionSetup {
  sim::RobotConfig robot;
  std::unique_ptr<sim::Quadruped> quadruped;
  std::vector<GaitChange> gait_changes;
  std::unique_ptr<LocomotionController> controller;
};

LocomotionSetup load_locomotion(const RunConfig& config, const std::filesystem::path& config_path) {
  const LocomotionConfig& lc = config.locomotion;
  const std::string file = config_path.string();
  LocomotionSetup s;
  s.robot = load_robot(config.robot.path);
  sim::PhysicsOptions physics = physics_options(config.physics);
  physics.terrain = make_terrain(config.terrain, config.seed);
  s.quadruped = std::make_unique<sim::Quadruped>(sim::load_urdf(s.robot.urdf), s.robot, physics);
  if (lc.gaits.empty() || lc.gaits.front().t_s != 0.0)
    throw input_error(file, "locomotion.gaits", "expected a list whose first entry has t_s 0");
  for (const GaitSegment& g : lc.gaits) s.gait_changes.push_back({g.t_s, load_gait(g.gait.path)});
  for (std::size_t i = 1; i < s.gait_changes.size(); ++i)
    if (!(s.gait_changes[i].t_s > s.gait_changes[i - 1].t_s))
      throw input_error(file, "locomotion.gaits[" + std::to_string(i) + "].t_s", "expected increasing times");
  for (std::size_t i = 1; i < lc.commands.size(); ++i)
    if (!(lc.commands[i].t_s > lc.commands[i - 1].t_s))
      throw input_error(file, "locomotion.commands[" + std::to_string(i) + "].t_s", "expected increasing times");
  s.controller = std::make_unique<LocomotionController>(make_params(lc, s.robot, config_path),
                                                        s.gait_changes.front().gait);
  return s;
}

}  // namespace

std::string validate_locomotion(const RunConfig& config, const std::filesystem::path& config_path) {
  const LocomotionSetup s = load_locomotion(config, config_path);
  std::string gaits;
  for (const GaitChange& g : s.gait_changes) gaits += (gaits.empty() ? "" : " -> ") + g.gait.name;
  return "robot " + s.robot.source.string() + ", gaits " + gaits + ", " +
         std::to_string(config.locomotion.commands.size()) + " command segments, " +
         std::to_string(config.locomotion.pushes.size()) + " pushes, terrain " + config.terrain.type;
}

RunResult run_locomotion(const RunConfig& config, const RunOptions& options) {
  const LocomotionConfig& lc = config.locomotion;
  // Load and check every input before touching the out directory.
  LocomotionSetup setup = load_locomotion(config, options.config_path);
  const sim::RobotConfig& robot = setup.robot;
  sim::Quadruped& quadruped = *setup.quadruped;
  LocomotionController& controller = *setup.controller;
  const std::vector<GaitChange>& gait_changes = setup.gait_changes;

  prepare_out_dir(config, options);
  CsvLog log(options.out_dir / "log.csv", locomotion_channels());
  render::Recorder recorder(config.video, options.out_dir, quadruped.physics(), config.duration_s);
  std::string gait_name = gait_changes.front().gait.name;  // for the video's text overlay

  const Vec3 start(0.0, 0.0, quadruped.physics().terrain_height(0.0, 0.0) + config.initial.base_height_m);
  quadruped.reset(start, robot.standing_pose_rad);
  const double dt = config.physics.dt_s;
  const long steps = std::lround(config.duration_s / dt);
  const long log_every = log_decimation(config.log.rate_hz, dt);
  std::mt19937_64 noise_rng(config.seed);

  Progress progress(options.progress, config.duration_s);
  double physics_s = 0.0, controller_s = 0.0, logging_s = 0.0;
  std::size_t next_gait = 1;
  const double eval_from = std::max(0.0, config.duration_s - lc.evaluation_window_s);
  Stats vx, vx_cmd, yaw_rate, yaw_rate_cmd, height, height_ref;
  double vx_sq_err = 0.0;
  double max_tilt = 0.0, fell_at = -1.0, diverged_at = -1.0;
  std::string diverged_where;
  std::vector<double> row;
  double yaw_unwrapped = 0.0, last_yaw = 0.0;

  RobotState state = quadruped.state();
  long step = 0;
  for (; step <= steps; ++step) {
    const double t = state.time_s;
    if (auto where = find_divergence(state, robot)) {
      diverged_at = t;
      diverged_where = *where;
      break;
    }
    const Mat3 R = state.base.R_WB.toRotationMatrix();
    const Vec3 rpy = rpy_from_rotation(R);
    double dyaw = rpy.z() - last_yaw;
    dyaw -= 2.0 * M_PI * std::round(dyaw / (2.0 * M_PI));
    yaw_unwrapped += dyaw;
    last_yaw = rpy.z();
    const double ground = quadruped.physics().terrain_height(state.base.p_W.x(), state.base.p_W.y());
    if (fell_at < 0.0 && (state.base.p_W.z() - ground < config.evaluation.min_base_height_m ||
                          tilt(R) > config.evaluation.max_tilt_rad)) {
      fell_at = t;
      if (config.evaluation.stop_on_fall) break;
    }
    if (step == steps) break;

    while (next_gait < gait_changes.size() && gait_changes[next_gait].t_s <= t + 1e-12) {
      gait_name = gait_changes[next_gait].gait.name;
      controller.request_gait(gait_changes[next_gait++].gait, t);
    }
    const CommandSegment segment = segment_at(lc.commands, t);
    const Command cmd{segment.vx_mps, segment.vy_mps, segment.wz_rps};
    controller.set_body_height(segment.body_height_m > 0.0 ? segment.body_height_m : lc.body_height_m);
    controller.set_body_pitch(segment.body_pitch_rad);

    auto c0 = Clock::now();
    const RobotState seen = estimate(state, config.estimation, noise_rng);
    const RobotCommand torques = controller.compute(seen, cmd, t);
    controller_s += seconds_since(c0);
    const LocomotionDiagnostics& diag = controller.diagnostics();
    if (recorder.due(t)) {
      render::OverlayInfo info;
      info.gait = gait_name;
      info.command = cmd;
      for (const LegDiagnostics& l : diag.legs)
        if (l.phase == LegPhase::kSwing) info.footholds_W.push_back(l.foothold_W);
      recorder.on_step(t, quadruped, info);
    }

    if (t >= config.evaluation.settle_s) max_tilt = std::max(max_tilt, tilt(R));
    if (t >= eval_from) {
      // Velocity in the heading frame, as commanded.
      const Vec3 v_h = Eigen::AngleAxisd(-rpy.z(), Vec3::UnitZ()) * state.base.v_W;
      vx.add(v_h.x());
      vx_cmd.add(cmd.vx_mps);
      vx_sq_err += (v_h.x() - cmd.vx_mps) * (v_h.x() - cmd.vx_mps);
      yaw_rate.add(state.base.omega_W.z());
      yaw_rate_cmd.add(cmd.wz_rps);
      height.add(state.base.p_W.z());
      height_ref.add(diag.height_ref_m);
    }
    c0 = Clock::now();
    if (step % log_every == 0) {
      row.clear();
      append_state(state, row);
      append_diagnostics(cmd, seen, diag, row);
      log.write(row);
    }
    logging_s += seconds_since(c0);

    c0 = Clock::now();
    for (const PushConfig& p : lc.pushes)
      if (t >= p.t_s - 1e-12 && t < p.t_s + p.duration_s - 1e-12) quadruped.push(p.force_N, p.point_B_m);
    quadruped.step(torques);
    state = quadruped.state();
    physics_s += seconds_since(c0);
    progress.update(state.time_s);
  }
  progress.done();
  const double wall = progress.wall_s();
  const LocomotionDiagnostics& diag = controller.diagnostics();
  const mpc::MpcStats mpc_stats = controller.mpc_stats();

  RunResult result;
  const double sim_s = state.time_s;
  record_outcome({sim_s, wall, step, fell_at, diverged_at, diverged_where}, result);
  nlohmann::json& s = result.summary;
  s["evaluation_from_s"] = eval_from;
  s["vx_mean_mps"] = vx.mean;
  s["vx_cmd_mps"] = vx_cmd.mean;
  s["vx_rms_error_mps"] = vx.n > 0 ? std::sqrt(vx_sq_err / static_cast<double>(vx.n)) : 0.0;
  s["yaw_rate_mean_rps"] = yaw_rate.mean;
  s["yaw_rate_cmd_rps"] = yaw_rate_cmd.mean;
  s["yaw_change_rad"] = yaw_unwrapped;
  s["base_height_mean_m"] = height.mean;
  s["base_height_std_m"] = height.stddev();
  s["height_ref_mean_m"] = height_ref.mean;
  s["max_tilt_rad"] = max_tilt;
  s["early_contacts"] = diag.early_contacts;
  s["lost_contacts"] = diag.lost_contacts;
  s["swing_targets_out_of_reach"] = diag.swing_ik_clamped;
  s["mpc_solves"] = mpc_stats.solves;
  s["mpc_solve_ms_p50"] = 1e3 * percentile(diag.mpc_solve_times_s, 0.5);
  s["mpc_solve_ms_p99"] = 1e3 * percentile(diag.mpc_solve_times_s, 0.99);
  s["mpc_fallbacks"] = mpc_stats.fallbacks;
  s["mpc_failures"] = mpc_stats.failures;
  s["mpc_budget_overruns"] = mpc_stats.budget_overruns;
  s["mpc_iterations_mean"] = mpc_stats.solves > 0 ? static_cast<double>(mpc_stats.total_iterations) / mpc_stats.solves : 0.0;
  s["mpc_linear_solver"] = lc.mpc.linear_solver;
  s["mpc_rate_hz"] = lc.mpc.rate_hz;
  s["mpc_async"] = lc.mpc.async;
  const double per_sim_s = sim_s > 0.0 ? 1.0 / sim_s : 0.0;
  s["wall_s_per_sim_s"] = {{"physics", physics_s * per_sim_s},
                           {"controller", controller_s * per_sim_s},
                           {"mpc", [&] {
                              double total = 0.0;
                              for (double x : diag.mpc_solve_times_s) total += x;
                              return total * per_sim_s;
                            }()},
                           {"logging", logging_s * per_sim_s}};
  s["final_position_m"] = {state.base.p_W.x(), state.base.p_W.y(), state.base.p_W.z()};
  s["terrain"] = config.terrain.type;
  s["robot_path"] = robot.source.string();
  s["state_source"] = config.estimation.position_noise_m > 0 || config.estimation.velocity_noise_mps > 0 ||
                              config.estimation.orientation_noise_rad > 0 ||
                              config.estimation.angular_velocity_noise_rps > 0 ||
                              config.estimation.joint_angle_noise_rad > 0 || config.estimation.joint_rate_noise_rps > 0
                          ? "simulator ground truth plus Gaussian noise (estimation section)"
                          : "simulator ground truth";
  if (lc.plots) {
    const std::string title = options.config_path.filename().string() + " @ " + git_revision();
    const std::string problem = run_plot_script("plot_locomotion.py", options.out_dir, title);
    if (!problem.empty()) std::fprintf(stderr, "quadsim: plots skipped: %s\n", problem.c_str());
    s["plots_error"] = problem;
  }
  s["video"] = recorder.finish();
  result.video_failed = recorder.video_failed();
  finish_summary(s, config, options);
  return result;
}

}  // namespace quadsim::app
