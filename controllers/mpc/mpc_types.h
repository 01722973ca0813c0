// Inputs, outputs and parameters of the convex MPC, independent of any simulator.
//
// Sign convention: every force here is the ground reaction force ON the robot
// at a foot, world axes, N. The foot pushes on the ground with -f; the
// locomotion layer maps f to joint torques with tau = -J^T f.
#pragma once

#include <array>
#include <limits>
#include <string_view>
#include <vector>

#include "controllers/mpc/ipopt_qp.h"
#include "controllers/mpc/srb_model.h"
#include "core/schema.h"
#include "core/types.h"

namespace quadsim::mpc {

// What to do when a solve exceeds MpcSolverOptions::wall_time_budget_s.
enum class BudgetPolicy {
  // Count the overrun, keep the solution. Results depend only on the inputs,
  // so simulated runs stay bit-identical (the default: simulated time does not
  // advance while the MPC solves).
  kCountOnly,
  // Stop Ipopt at the budget and use the fallback plan (a real-time loop).
  // Results then depend on the machine's speed.
  kFallBack,
};

// How the friction pyramid enters the QP handed to Ipopt. Both are exact and
// the same barrier problem: Ipopt takes the same iterates in either, but the
// second hands it half the rows (docs/design/mpc.md, "The QP").
enum class QpFormulation {
  // Variables (fx, fy, fz) per stance foot; fz bounds as variable bounds;
  // 4 rows +-fx - mu fz <= 0, +-fy - mu fz <= 0.
  kPyramidRows,
  // Variables (a, b, fz) = (mu fz - fx, mu fz - fy, fz) per stance foot: the
  // faces fx <= mu fz and fy <= mu fz as the bounds a, b >= 0, fz bounds as
  // variable bounds; 2 rows a - 2 mu fz <= 0, b - 2 mu fz <= 0 (the faces
  // fx >= -mu fz, fy >= -mu fz).
  kPyramidBounds,
};

struct MpcSolverOptions {
  double tol = 1e-7;                  // Ipopt tol; 1e-4 gave wrong optima here (REFERENCE.md)
  int max_iter = 100;                 // Ipopt max_iter; reaching it counts as a failure
  double wall_time_budget_s = 0.020;  // wall time allowed for one solve, s
  BudgetPolicy budget_policy = BudgetPolicy::kCountOnly;
  QpFormulation formulation = QpFormulation::kPyramidBounds;
  bool warm_start = true;             // start from the previous solution, shifted
  // With the warm start: when none of the warm start's multipliers is above
  // kActiveMultiplier (the previous solution touched no constraint), start
  // from this problem's unconstrained minimiser instead of the shifted
  // previous forces (docs/design/mpc.md, "Warm start").
  bool unconstrained_start = true;
  // A solve from the unconstrained minimiser that has not converged after this
  // many iterations starts again from the shifted previous solution (Ipopt's
  // Mehrotra mode can cycle); the locomotion runs' take at most 14.
  int unconstrained_start_max_iter = 25;
  // Planning steps between two solves: the shift of the warm start and of the
  // fallback plan. 1 when the MPC runs every dt (40 Hz); 0 at 100 Hz with dt 25 ms.
  int shift_steps = 1;
  IpoptTuning tuning;                 // Ipopt options, measured best by default
};

// Defaults are the reference controller's (motion_imitation convex MPC).
// visit() lists the fields a config sets (core/schema.h), each range within what
// validate() accepts (tests/mpc checks every field at its bounds). The rigid
// body's mass and inertia and the normal-force bounds belong to the robot: they
// are unset (NaN) here, validate() refuses them until whoever builds the MPC
// sets them from its robot model (LocomotionController: mpc_body_params).
struct MpcParams {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
  double mass_kg = kUnset;
  Mat3 inertia_B = Mat3::Constant(kUnset);  // about the COM, body axes, kg m^2
  int horizon_steps = 10;   // N (ERRATA item 10: 10 x 0.025 s, not 0.25 s)
  double dt_s = 0.025;      // planning step, s
  // Weights on the squared state error, in state order (roll..vz, gravity state).
  Vector13 state_weights = (Vector13() << 5, 5, 0.2, 0, 0, 10, 0, 0, 1, 1, 1, 0, 0).finished();
  double force_weight = 1e-5;  // weight on the squared forces, 1/N^2
  double mu = 0.45;            // friction coefficient of the four-sided pyramid
  double fz_min_N = kUnset;  // normal force bounds of a stance foot, N (from the robot's weight)
  double fz_max_N = kUnset;
  MpcSolverOptions solver;
  template <class V> void visit(V& v) {
    using namespace config;
    v("horizon_steps", horizon_steps, between(1, 50), "planning horizon N, in steps");
    v("dt_s", dt_s, between(0.001, 0.5), "planning step");
    v("state_weights", state_weights, non_negative(), "weights on the squared state error: roll, pitch, yaw, x, y, z, wx, wy, wz, vx, vy, vz, gravity");
    v("force_weight", force_weight, positive(), "weight on the squared forces, 1/N^2");  // 0 would leave the forces unbounded in the cost (validate)
    // mu is the locomotion config's (it follows the ground unless set: LocomotionParams).
    v("tol", solver.tol, between(1e-12, 1e-2), "Ipopt convergence tolerance");
    v("max_iter", solver.max_iter, between(1, 10000), "Ipopt iteration limit per solve");
    v("wall_time_budget_s", solver.wall_time_budget_s, positive(), "a solve longer than this is a budget overrun");
    v("linear_solver", solver.tuning.linear_solver,
      Names<LinearSolver>{{{LinearSolver::kSparseLdl, "sparse_ldl"}, {LinearSolver::kMumps, "mumps"}}}, "Ipopt's linear solver: sparse_ldl (ours) or mumps");
  }
};

// Throws std::invalid_argument naming the field and value if a parameter is out
// of range, or naming the robot's field left unset.
void validate(const MpcParams& params);

// `params` with the robot's part set: its rigid body (mass, inertia about the
// COM, body axes) and a stance foot's normal-force bounds as multiples of its
// weight m g (the reference controller's are 0.1 and 10).
inline MpcParams with_robot_body(MpcParams params, double mass_kg, const Mat3& inertia_B, double fz_min_weights,
                                 double fz_max_weights) {
  params.mass_kg = mass_kg;
  params.inertia_B = inertia_B;
  params.fz_min_N = fz_min_weights * mass_kg * kGravity;
  params.fz_max_N = fz_max_weights * mass_kg * kGravity;
  return params;
}

using ForcePlan = std::vector<PerLeg<Vec3>>;  // per horizon step, per leg, N

struct MpcInput {
  Vector13 x0 = Vector13::Zero();           // current state (see srb_model.h)
  std::vector<Vector13> x_ref;              // N entries: desired state at steps 1..N
  std::vector<PerLeg<bool>> contact;        // N entries: stance at steps 0..N-1
  std::vector<PerLeg<Vec3>> r_foot_W;       // N entries: foot minus COM, world axes, m
};

enum class MpcStatus {
  kSolved,                 // Ipopt converged; plan is its solution
  kNoStance,               // no foot in stance at step 0..N-1: zero forces, nothing to solve
  kFallbackSolverFailed,   // Ipopt returned an error or hit max_iter
  kFallbackBudget,         // stopped at the wall-time budget (BudgetPolicy::kFallBack)
  kFallbackInvalid,        // non-finite or constraint-violating solution
  kFallbackBadInput,       // malformed input (sizes, NaN); forces from the fallback
};
std::string_view to_string(MpcStatus status);
inline bool is_fallback(MpcStatus s) { return s != MpcStatus::kSolved && s != MpcStatus::kNoStance; }

struct MpcResult {
  PerLeg<Vec3> f_W = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};  // step 0, N; zero for swing
  ForcePlan plan;           // N entries, the whole force plan
  MpcStatus status = MpcStatus::kFallbackBadInput;
  int iterations = 0;       // Ipopt iterations (0 when Ipopt did not run)
  double solve_time_s = 0;  // wall time of solve(), s (informative only)
  double objective = 0;     // cost of the plan (state error + force terms)
};

struct MpcStats {
  long solves = 0;            // calls to solve()
  long solved = 0;            // kSolved results
  long failures = 0;          // solver failures, invalid solutions and bad inputs
  long fallbacks = 0;         // results taken from the fallback plan
  long budget_overruns = 0;   // solves longer than the wall-time budget (any policy)
  long reoptimizations = 0;   // solves that reused the previous problem structure
  long unconstrained_starts = 0;    // solves started from the unconstrained minimiser (unconstrained_start)
  long unconstrained_restarts = 0;  // of those, solves started again from the previous solution
  long total_iterations = 0;
  double max_solve_time_s = 0;
};

}  // namespace quadsim::mpc
