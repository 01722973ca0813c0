// The locomotion controller: a gait scheduler switches each leg between the
// convex MPC in stance (forces mapped to torques through the leg Jacobian)
// and the thesis's proposed swing law (eqs. 3.4-3.6, corrected) in swing, on
// the robot's analytic leg models. Early touch-down and lost contact are
// handled and reported.
//
// Per leg, the actual phase follows the schedule except:
//   - early touch-down: contact in the second part of a swing -> stance at once;
//   - lost contact: no contact when stance is due (or for a while during
//     stance) -> the foot is driven down to search for the ground until it
//     touches, then stance.
// The MPC's contact plan takes the actual phases at step 0 and the schedule
// after, with footholds predicted for feet that land inside the horizon.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "controllers/controller.h"
#include "controllers/leg/chain_leg.h"
#include "controllers/locomotion/contact_phase.h"
#include "controllers/locomotion/gait.h"
#include "controllers/locomotion/swing_trajectory.h"
#include "controllers/mpc/async_mpc.h"
#include "controllers/mpc/convex_mpc.h"
#include "controllers/swing/swing_controller.h"

namespace quadsim {

// The MPC's defaults in the locomotion controller: the reference controller's
// (mpc::MpcParams) except these, measured on the project's Laikago
// (docs/design/locomotion.md): height weight 50 and vertical velocity weight 1
// (reference 10 and 0: 1.1 cm standing offset, 2.5 mm in trot), force weight
// 1e-6 (reference 1e-5: 2-3 cm sag in trot; 1e-7 made Ipopt fail at times),
// horizontal velocity weights 50 (reference 1: the MPC trades velocity error
// against roll and pitch error; at 10 the trot ran 1 % fast and sideways 5.9 %)
// and yaw weight 5 (reference 0.2: with the heading held, 0.2 let it drift
// 0.042 rad per 10 s sideways).
inline mpc::MpcParams locomotion_mpc_defaults() {
  mpc::MpcParams m;
  m.state_weights[2] = 5.0;
  m.state_weights[5] = 50.0;
  m.state_weights[9] = 50.0;
  m.state_weights[10] = 50.0;
  m.state_weights[11] = 1.0;
  m.force_weight = 1e-6;
  return m;
}

// The swing law's gains in locomotion: Table 3.4's (the single-leg experiment's)
// put a closed-loop pole at -3.7 rad/s (e'' + 190 e' + 700 e = 0 on the hip),
// too slow to correct anything within a 0.2 s swing: feet landed 40 ms late at
// 1.5 m/s. These make every joint's error critically damped at 60 rad/s.
inline swing::ProposedGains locomotion_swing_gains() {
  return {Vec3::Constant(3600.0), Vec3::Constant(120.0)};
}

// The MPC's friction coefficient on ground of Coulomb coefficient mu_ground:
// mu_ground / sqrt(2), so that the four-sided pyramid |fx|, |fy| <= mu fz lies
// inside the true cone (its corners reach sqrt(2) mu fz), capped at the
// reference controller's 0.45 (the default ground has 1.0).
constexpr double kReferenceMpcMu = 0.45;
inline double mpc_mu_for_ground(double mu_ground) { return std::min(kReferenceMpcMu, mu_ground / std::sqrt(2.0)); }

// What the controller takes from the robot model (sim::RobotModel): the legs'
// chains, the MPC's rigid body, and the joint limits. The MPC's body has the
// whole robot's mass (gravity acts on all of it) and the trunk's inertia: in
// stance the legs pivot about their feet rather than turn with the base, and
// the rigid composite's roll inertia (0.63 vs the trunk's 0.22 kg m^2 on the
// Laikago) made the standing MPC over-correct and tip over (docs/design/locomotion.md).
struct LocomotionRobot {
  PerLeg<LegChainParams> legs{};     // each leg's chain at q = 0, base axes
  double mass_kg = 0.0;                // the whole robot
  Vec3 com_B = Vec3::Zero();           // its centre of mass at the standing pose, base frame, m
  Mat3 inertia_B = Mat3::Zero();       // the trunk's, about its COM, base axes, kg m^2
  Vec3 torque_limit_Nm = Vec3::Constant(100.0);
  double foot_radius_m = 0.0;          // toe sphere: foot points are its centre
  // The foot-ground Coulomb coefficient the simulator applies (Bullet: the
  // foot's times the terrain's).
  double ground_friction = 1.0;
  // The trunk (base link and what is fixed to it): with the legs' chains it
  // gives the whole robot's centre of mass at any pose.
  // 0: the whole robot as one rigid body at its standing pose (com_B).
  double trunk_mass_kg = 0.0;
  Vec3 trunk_com_B = Vec3::Zero();     // m, base frame
  // The whole robot's inertia as one rigid body at the standing pose, about
  // com_B, base axes, kg m^2; zero when not given (then the trunk's serves).
  Mat3 composite_inertia_B = Mat3::Zero();
};

// Tuning of the controller, read from a config by visit() (core/schema.h).
// The body height and pitch and the gait come with each step's Command.
// Which of the robot model's inertias the MPC's rigid body takes.
enum class MpcBodyInertia {
  kTrunk,      // the base link and what is fixed to it
  kComposite,  // the whole robot, rigid at its standing pose
};
inline const config::Names<MpcBodyInertia> kMpcBodyInertiaNames{
    {{MpcBodyInertia::kTrunk, "trunk"}, {MpcBodyInertia::kComposite, "composite"}}};

struct LocomotionParams {
  mpc::MpcParams mpc = locomotion_mpc_defaults();  // its mass and inertia: see mpc_mass_kg
  // The MPC's rigid body; unset, the robot's whole mass and the inertia that
  // mpc_body_inertia names. Set on purpose, they override the robot model (and
  // show in the resolved config).
  MpcBodyInertia mpc_body_inertia = MpcBodyInertia::kTrunk;
  std::optional<double> mpc_mass_kg;
  std::optional<Mat3> mpc_inertia_kgm2;
  // The MPC's friction coefficient; unset, mpc_mu_for_ground(robot.ground_friction).
  std::optional<double> mpc_mu;
  // A stance foot's normal force bounds, in multiples of the MPC body's weight
  // m g (the reference controller's [0.1 m g, 10 m g]).
  double mpc_fz_min_weights = 0.1;
  double mpc_fz_max_weights = 10.0;
  double mpc_rate_hz = 40.0;           // one solve per planning step by default
  // Solve on a second thread while physics continues and apply the forces
  // mpc_async_latency_s later in simulated time: both cores work, runs stay
  // bit-identical, and a real robot's compute latency is modelled. A full
  // 40 Hz period (25 ms) of latency made the standing robot pitch over.
  bool mpc_async = false;
  double mpc_async_latency_s = 0.01;
  // Solve each plan its latency ahead of its planning instant, from the state
  // extrapolated to that instant at the accelerations of the last latency, so
  // that plans act on the synchronous grid; otherwise solve on the grid from
  // the state then, mpc_async_latency_s old when the plan acts.
  bool mpc_async_predict = true;
  swing::ProposedGains swing_gains = locomotion_swing_gains();
  double swing_apex_m = 0.10;          // above the higher end of the swing
  FootholdParams foothold;
  double early_contact_progress = 0.5; // contact after this swing fraction counts as touch-down
  double lost_contact_grace_s = 0.02;  // stance without contact this long -> lost contact
  // A touch-down this close to its scheduled time is nominal, s: 2.5 mm of
  // height at the landing speed (the loaded toe's sinkage is 3.1 +- 0.3 mm
  // and the swing law tracks height to ~1 mm at touch-down), and 4 % of a
  // 0.25 s swing. Earlier is early; later is late (a search from the foothold).
  double touchdown_tolerance_s = 0.01;
  // A late foot whose search goes this far below the planned foothold without
  // contact has lost the ground (at the search speed: 40 ms of search). Gaits
  // whose feet land 10-20 ms late (pronk, pace at 1.5 m/s) are late, not lost.
  double lost_contact_depth_m = 0.02;
  // A swing foot lands moving down at this speed, so that the moment of contact
  // is sharp: at rest it would touch whenever a millimetre of height said so.
  double touchdown_speed_mps = 0.25;
  // How far a loaded toe sinks into the ground (Bullet's rigid contact lets
  // it penetrate; measured 3.1 mm in a flat trot, docs/design/locomotion.md). The
  // ground is estimated as the stance toes' lowest point plus this.
  double foot_sinkage_m = 0.003;
  // The controller follows a command change at most this fast (the MPC's
  // reference and the footholds): a step from 0 to 1.5 m/s taken at once
  // tripped the trot, and at 2 m/s^2 with velocity weights 50 a foot landed
  // 11 ms early at the end of the ramp (docs/design/locomotion.md). 0: at once.
  double command_accel_mps2 = 1.5;
  double command_yaw_accel_rps2 = 4.0;
  // The controller holds a heading, the yaw-rate command integrated, and the
  // MPC's yaw reference starts from it rather than from the current yaw, which
  // left a persistent yaw moment uncorrected (sideways: 0.055 rad per 10 s).
  // The heading stays within this of the yaw (anti-windup: a robot held or
  // pushed round turns back by at most this much). 0: the current yaw.
  double max_heading_error_rad = 0.2;
  // The MPC's horizontal velocity reference stays within this of the present
  // velocity: with velocity weights 50, a 375 N push (0.1 s, 1.5 m/s sideways)
  // asked back at once tipped the trot; 0.2 m/s survives 450 N both ways, and
  // it never binds in steady walking (the step's sway is +-0.03 m/s).
  double max_velocity_error_mps = 0.2;
  double search_speed_mps = 0.5;       // how fast a searching foot descends
  double search_depth_m = 0.15;        // how far below the expected ground it searches
  Vec3 stance_kd_Nms_per_rad = Vec3::Constant(0.0);  // optional joint damping in stance
  bool stance_leg_gravity_compensation = true;        // add the stance leg's own G(q)

  template <class V> void visit(V& v) {
    using namespace config;
    v("swing_kp_per_s2", swing_gains.kp_per_s2, non_negative(), "swing law position gains per joint (law ii)");
    v("swing_kd_per_s", swing_gains.kd_per_s, non_negative(), "swing law velocity gains per joint");
    v("swing_apex_m", swing_apex_m, between(0.0, 0.3), "swing height above the higher end of the swing");
    v("foothold_velocity_gain_s", foothold.velocity_gain_s, between(0.0, 1.0), "foothold shift per unit of velocity error (Raibert gain)");
    v("foothold_max_step_m", foothold.max_step_m, between(0.0, 1.0), "largest foothold shift from the nominal");
    v("early_contact_progress", early_contact_progress, between(0.0, 1.0), "a contact after this fraction of a swing counts as touch-down");
    v("lost_contact_grace_s", lost_contact_grace_s, between(0.0, 1.0), "stance without contact this long is a lost contact");
    v("touchdown_tolerance_s", touchdown_tolerance_s, between(0.0, 0.1), "a touch-down this close to its scheduled time is nominal");
    v("lost_contact_depth_m", lost_contact_depth_m, between(0.001, 0.5), "a late foot searching this far below its foothold has lost the ground");
    v("touchdown_speed_mps", touchdown_speed_mps, between(0.0, 2.0), "a swing foot lands moving down at this speed");
    v("foot_sinkage_m", foot_sinkage_m, between(0.0, 0.02), "how far a loaded toe sinks into the ground");
    v("command_accel_mps2", command_accel_mps2, between(0.0, 100.0), "the controller follows a velocity command change at most this fast; 0: at once");
    v("command_yaw_accel_rps2", command_yaw_accel_rps2, between(0.0, 100.0), "the same for the yaw rate command");
    v("max_heading_error_rad", max_heading_error_rad, between(0.0, 1.0), "the held heading stays within this of the yaw; 0: the current yaw");
    v("max_velocity_error_mps", max_velocity_error_mps, between(0.01, 10.0), "the MPC's velocity reference stays within this of the present velocity");
    v("search_speed_mps", search_speed_mps, between(0.01, 5.0), "how fast a searching foot descends");
    v("search_depth_m", search_depth_m, between(0.0, 0.5), "how far below the expected ground it searches");
    v("stance_kd_Nms_per_rad", stance_kd_Nms_per_rad, non_negative(), "joint damping in stance, per joint");
    v("stance_leg_gravity_compensation", stance_leg_gravity_compensation, "add the stance leg's own gravity torque G(q)");
    MpcSection section{*this};
    v("mpc", section, "the MPC: its parameters, schedule and rigid body");
  }

 private:
  // The config's `mpc` section: the MPC's own parameters, how the controller
  // schedules it, and the rigid-body overrides.
  struct MpcSection {
    LocomotionParams& p;
    template <class V> void visit(V& v) {
      using namespace config;
      v("body_inertia", p.mpc_body_inertia, kMpcBodyInertiaNames, "the MPC body's inertia: trunk, or composite (the whole robot at its standing pose)");
      v("mass_kg", p.mpc_mass_kg, positive(), "the MPC body's mass; unset: the robot's whole mass");
      v("inertia_kgm2", p.mpc_inertia_kgm2, "the MPC body's inertia, body frame; unset: as body_inertia says");
      v("mu", p.mpc_mu, between(0.01, 2.0), "the MPC's friction coefficient; unset: from the ground's friction");
      p.mpc.visit(v);
      v("fz_min_weights", p.mpc_fz_min_weights, non_negative(), "a stance foot's least normal force");
      v("fz_max_weights", p.mpc_fz_max_weights, positive(), "a stance foot's largest normal force");
      v("rate_hz", p.mpc_rate_hz, between(1.0, 1000.0), "MPC solves per simulated second");
      v("async", p.mpc_async, "solve on a second thread, the plan applied async_latency_s later");
      v("async_latency_s", p.mpc_async_latency_s, between(0.0, 1.0), "async: simulated latency of a solve");
      v("async_predict", p.mpc_async_predict, "async: solve from the state extrapolated to the plan's instant");
    }
  };
};

// The inertia of the MPC's rigid body before any mpc_inertia_kgm2 override:
// the robot's trunk or composite inertia, as params.mpc_body_inertia says.
Mat3 mpc_body_inertia(const LocomotionParams& params, const LocomotionRobot& robot);

// The MPC's parameters as the controller builds them: params.mpc with the
// robot model's rigid body (or the config's overrides), the normal-force
// bounds from its weight and the friction from the ground.
mpc::MpcParams mpc_body_params(const LocomotionParams& params, const LocomotionRobot& robot);

// Per-leg and whole-robot diagnostics of one compute(), for the observers.
struct LegDiagnostics {
  LegPhase phase = LegPhase::kStance;           // actual
  LegPhase scheduled = LegPhase::kStance;
  bool searching = false;                       // lost contact, searching for ground
  bool early_contact_event = false;             // happened in this step
  bool lost_contact_event = false;              // happened in this step: the foot did not find the ground
  Vec3 f_W = Vec3::Zero();                      // MPC force in use (stance), N
  Vec3 p_ref_W = Vec3::Zero();                  // foot reference (swing), m
  Vec3 foothold_W = Vec3::Zero();               // planned touch-down point, m
  Vec3 q_ref = Vec3::Zero();                    // joint reference (swing), rad
  bool near_singular = false;
};

struct LocomotionDiagnostics {
  PerLeg<LegDiagnostics> legs;
  double height_ref_m = 0.0;
  double pitch_ref_rad = 0.0;
  double heading_ref_rad = 0.0;  // the heading held (yaw reference at the present), in [-pi, pi]
  long early_contacts = 0;
  long lost_contacts = 0;   // stance without contact for the grace time, or a late foot's search in vain
  // Touch-downs that ended a scheduled swing, and their timing error
  // (contact minus schedule; a found ground after a missed one counts late), s.
  long touchdowns = 0;
  long late_touchdowns = 0;  // of those, found by a search after the tolerance (lost ones too, if found later)
  double touchdown_error_sum_s = 0.0;      // signed
  double touchdown_error_abs_sum_s = 0.0;
  double touchdown_error_abs_max_s = 0.0;
  long swing_ik_clamped = 0;       // swing targets out of reach, pulled in
  bool mpc_solved_this_step = false;  // a plan was applied at this step
  int mpc_iterations = 0;          // Ipopt iterations of that plan's solve
  double mpc_solve_time_s = 0.0;   // its wall time (informative only: logs stay bit-identical)
  mpc::MpcStats mpc;               // over the plans applied so far
  std::string gait;
};

struct LocomotionOutput {
  RobotCommand torques;
  LocomotionDiagnostics diagnostics;
};

// One leg in swing as a swing law sees it: the leg, its phase (0 at lift-off,
// 1 at the scheduled touch-down, beyond while searching for the ground), the
// reference the swing trajectory asks for (foot and joints, hip frame), and
// the state.
struct SwingLawInput {
  Leg leg = Leg::FR;
  double phase = 0.0;
  swing::SwingReference ref;
  Vec3 g_0 = Vec3::Zero();         // gravity in the hip frame's axes, m/s^2
  Vec3 p_ref_W = Vec3::Zero();     // the foot reference in world, m
  Vec3 foothold_W = Vec3::Zero();  // where the swing ends, m
};

// The law that turns a swing leg's reference into its torques. The built-in
// one is the thesis's proposed law (ProposedSwingLaw); set_swing_law puts
// another in its place.
class SwingLaw {
 public:
  virtual ~SwingLaw() = default;
  virtual Vec3 torque(const ChainLeg& model, const SwingLawInput& in, const RobotState& state) = 0;
};

// Eqs. 3.4-3.6 (corrected), with the controller's gains and torque limit.
class ProposedSwingLaw final : public SwingLaw {
 public:
  ProposedSwingLaw(const swing::ProposedGains& gains, const Vec3& torque_limit_Nm) : gains_(gains), torque_limit_Nm_(torque_limit_Nm) {}
  Vec3 torque(const ChainLeg& model, const SwingLawInput& in, const RobotState& state) override;
  bool near_singular = false;  // of the last torque()

 private:
  swing::ProposedGains gains_;
  Vec3 torque_limit_Nm_;
};

class LocomotionController {
 public:
  // The schedule starts with initial_gait at t = 0. Throws
  // std::invalid_argument for parameters out of range (mpc::validate).
  LocomotionController(const LocomotionParams& params, const LocomotionRobot& robot, const Gait& initial_gait);
  ~LocomotionController();

  // When the command's gait (if set) differs from the last one commanded, the
  // switch is made in phase (GaitScheduler::request).
  LocomotionOutput compute(const RobotState& state, const Command& command);
  // Puts `law` in place of the proposed swing law (nullptr: back to it); it outlives its use.
  void set_swing_law(SwingLaw* law) { swing_law_ = law; }
  // Sees each problem the MPC solves and its result, in the loop's order, at
  // the planning time t_s (`bench mpc` records a trot with it); empty: none.
  // The synchronous MPC only: throws std::logic_error with mpc_async.
  using MpcHook = std::function<void(double t_s, const mpc::MpcInput&, const mpc::MpcResult&)>;
  void set_mpc_hook(MpcHook hook);
  // The MPC's parameters in use: the robot's rigid body and bounds included (mpc_body_params).
  const mpc::MpcParams& mpc_params() const { return params_.mpc; }
  // Where the asynchronous MPC's solves ran (its worker, or this thread when
  // no core was free: mpc::AsyncMpc); zeros with the synchronous MPC.
  mpc::AsyncMpc::SolveCounts async_solve_counts() const;

 private:
  // The contact state machine's per-leg value plus what the controller keeps beside it.
  struct LegControl : ContactPhase {
    LegPhase last_scheduled = LegPhase::kStance;  // lift-off happens on the schedule's stance -> swing edge
    Vec3 foothold_W = Vec3::Zero();
  };

  // The command as the controller follows it: velocities rate-limited towards
  // `command`; and the heading it holds, advanced with it (heading_rad_).
  Command follow_command(const Command& command, double t, double yaw);
  void update_phases(const RobotState& state, const Command& command, double t);
  void follow_gait(const Command& command, double t);
  void plan_mpc(const RobotState& state, const Command& command, double t);
  void collect_async(double t);
  // Puts `result` in force at time t.
  void apply(const mpc::MpcResult& result, double latency_s, double t);
  Vec3 nominal_foot_W(Leg leg, const Vec3& p_com_W, double yaw) const;
  Vec3 foothold(Leg leg, const RobotState& state, const Command& command, double t_touchdown) const;
  Vec3 stance_torque(Leg leg, const RobotState& state) const;
  Vec3 swing_torque(Leg leg, const RobotState& state, const FootSample& ref_W, double phase);
  Vec3 command_velocity_W(const Command& command, double yaw) const;
  // The whole robot's centre of mass and its velocity, world frame, from the
  // base state and the legs' joint angles and rates (the MPC's body state).
  BaseState center_of_mass(const RobotState& state) const;
  // Keeps the states the last lead spans (history_), for predict().
  void remember(const RobotState& state, double t);
  // The centre of mass `com` lead_s ahead, at the accelerations of the last
  // lead_s; `com` is that of the state remember() was last given (the present).
  BaseState predict(const BaseState& com, double lead_s) const;
  // How far ahead of the present the MPC's plan starts: the async latency when predicting.
  double plan_lead_s() const;

  LocomotionParams params_;  // params_.mpc carries the rigid body in use
  LocomotionRobot robot_;
  GaitScheduler scheduler_;
  const Gait* gait_ = nullptr;  // the gait last commanded
  PerLeg<ChainLeg> legs_;
  PerLeg<LegControl> control_;
  std::unique_ptr<mpc::ConvexMpc> mpc_;
  ProposedSwingLaw proposed_swing_;
  SwingLaw* swing_law_ = nullptr;  // the user's, else proposed_swing_
  MpcHook mpc_hook_;
  std::unique_ptr<mpc::AsyncMpc> async_mpc_;
  PerLeg<Vec3> forces_W_{};
  double next_mpc_s_ = 0.0;
  double ground_height_m_ = 0.0;
  Command followed_;           // follow_command's state
  double followed_at_s_ = 0.0;
  double heading_rad_ = 0.0;   // the heading held, within max_heading_error_rad of the yaw
  bool started_ = false;
  bool started_async_ = false;
  // The states since the later of plan_started_s_ and plan_lead_s() ago, for
  // predict(), which reads the oldest and the newest: a ring that grows to the
  // longest it has been, so that a step allocates nothing. The centre of
  // mass's velocity is computed for those two only, not at every step.
  struct StateSample {
    double t_s = 0.0;
    RobotState state;
  };
  std::vector<StateSample> history_;
  std::size_t history_oldest_ = 0, history_count_ = 0;
  const StateSample& history(std::size_t i) const { return history_[(history_oldest_ + i) % history_.size()]; }
  double plan_started_s_ = 0.0;         // when the plan in force began to act
  LocomotionDiagnostics diag_;
};

}  // namespace quadsim
