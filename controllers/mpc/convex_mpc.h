// Convex MPC stance controller (thesis Sect. 3.1), solved with Ipopt.
//
// Cost over the horizon (steps k = 0..N-1, x_{k+1} = A_d x_k + B_d,k u_k):
//   J = sum_k (x_{k+1} - x_ref,k)^T diag(w) (x_{k+1} - x_ref,k) + force_weight |u_k|^2
// subject to, for each foot in stance at step k:
//   fz_min <= fz <= fz_max,  |fx| <= mu fz,  |fy| <= mu fz   (four-sided pyramid)
// and zero force on swing feet. The states are eliminated (condensed QP:
// X = Aqp x0 + Bqp U) and only stance-foot forces are decision variables.
// The model is linearised about the yaw of x0 for the whole horizon; the foot
// positions may change from step to step (B_d,k = Gamma B_c(r_k)).
//
// solve() never throws on bad data and never returns NaN: when Ipopt fails,
// returns garbage or overruns the budget (BudgetPolicy::kFallBack), the forces
// come from the previous plan shifted (solver.shift_steps), clamped to the constraints
// (or, with no previous plan, the weight shared equally by the stance feet).
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "controllers/mpc/ipopt_qp.h"
#include "controllers/mpc/mpc_types.h"

namespace quadsim::mpc {

// One decision-variable block: the force of `leg` at horizon step `step`.
struct ForceVariable {
  int step = 0;
  Leg leg = Leg::FR;
};

// The condensed QP: cost = 0.5 u^T H u + g^T u + constant, u = stacked
// stance-foot forces in the order of `vars` (steps ascending, legs in order).
struct CondensedQp {
  // Rows of a foot's B_c that are not zero (omega, then v) and their blocks.
  static constexpr int kInputRows = 6;
  using Response = Eigen::Matrix<double, kStateDim, kInputRows>;
  using Block6 = Eigen::Matrix<double, kInputRows, kInputRows>;
  using FootInput = Eigen::Matrix<double, kInputRows, kForceDim>;

  std::vector<ForceVariable> vars;
  Eigen::MatrixXd H;  // symmetric; only the lower triangle is filled
  Eigen::VectorXd g;
  double constant = 0.0;
  // Workspace kept between calls to avoid reallocation.
  std::vector<int> step_begin;              // vars of step k: [step_begin[k], step_begin[k + 1])
  std::vector<Response> powers;             // (A_d^d Gamma)(:, omega v), d = 0..N-1
  std::vector<Response> weighted_powers;    // Q times the above
  std::vector<Vector13> free_error;         // A_d^{k+1} x0 - x_ref,k
  std::vector<Block6> step_pairs;           // S(a, b), index a N + b, b <= a
  std::vector<Eigen::Matrix<double, kInputRows, 1>> step_gradients;  // r(a)
  std::vector<FootInput> foot_inputs;       // B_c(omega v rows) of each force
};

// Builds the condensed QP; out's storage is reused. Input must be valid.
void condense(const MpcParams& params, const MpcInput& input, CondensedQp* out);
// Turns it into Ipopt's form (params.solver.formulation): 3 variables per
// force block, the forces themselves (kPyramidRows) or T^-1 f
// (kPyramidBounds, with H' = T^T H T and g' = T^T g).
void to_qp_problem(const MpcParams& params, const CondensedQp& condensed, QpProblem* out);
// Pyramid rows per stance foot of a formulation (4 or 2).
int rows_per_foot(QpFormulation formulation);
// kPyramidBounds's change of variables for one foot, f = T (a, b, fz) with
// a = mu fz - fx and b = mu fz - fy: T = [-1 0 mu; 0 -1 mu; 0 0 1].
Mat3 pyramid_bounds_transform(double mu);
// The unconstrained minimiser u = -H^-1 g of a condensed QP, by the sparse
// LDL^T's dense kernel (sparse_ldl.h); the storage is kept between calls.
struct UnconstrainedSolve {
  Eigen::MatrixXd factor;  // L below the diagonal
  Eigen::VectorXd d, magnitude, work, u;
};
// False (u unusable) unless H, of which only the lower triangle is read, has a
// positive LDL^T pivot for every variable and u is finite.
bool solve_unconstrained(const Eigen::MatrixXd& H_lower, const Eigen::VectorXd& g, UnconstrainedSolve* out);
// The force of foot block i of a QP solution x.
Vec3 force_from_solution(const MpcParams& params, const Eigen::VectorXd& x, int i);
// The QP variables of foot block i that give the force f (force_from_solution's inverse).
Vec3 solution_from_force(const MpcParams& params, const Vec3& f);

// The cost J of a force plan, by forward simulation of the discrete model
// (independent of the condensing; used for fallback plans and in tests).
double plan_cost(const MpcParams& params, const MpcInput& input, const ForcePlan& plan);

// Largest violation of the plan's constraints, N (0 when feasible).
double constraint_violation(const MpcParams& params, const std::vector<PerLeg<bool>>& contact,
                            const ForcePlan& plan);
// Clamps a force into a stance foot's constraints: fz into [fz_min, fz_max],
// then fx and fy into [-mu fz, mu fz]. Non-finite components become the
// nearest safe value (fz_min, 0).
Vec3 clamp_stance_force(const MpcParams& params, const Vec3& f);
// Weight shared equally by the stance feet (clamped); zero for swing feet.
PerLeg<Vec3> static_weight_distribution(const MpcParams& params, const PerLeg<bool>& contact);
// The previous plan shifted params.solver.shift_steps steps (last step repeated), clamped to the new
// contacts; stance feet without a previous force get the static share.
ForcePlan shifted_fallback_plan(const MpcParams& params, const ForcePlan& previous,
                                const std::vector<PerLeg<bool>>& contact);

// Test hook: a fault injected into the raw outcome of one solve. The
// normal validation and fallback code then handles it.
enum class InjectedFault {
  kNone,
  kSolverFailure,   // Ipopt's status is replaced by a failure
  kBudgetOverrun,   // the wall clock seen by the budget check is advanced past the budget
  kGarbage,         // the solution is overwritten with NaN
};

class ConvexMpc {
 public:
  explicit ConvexMpc(const MpcParams& params);  // throws std::invalid_argument (validate)
  ~ConvexMpc();
  ConvexMpc(const ConvexMpc&) = delete;
  ConvexMpc& operator=(const ConvexMpc&) = delete;

  MpcResult solve(const MpcInput& input);

  const MpcParams& params() const { return params_; }
  const MpcStats& stats() const { return stats_; }
  // Forgets the previous plan (next solve starts cold).
  void reset();

  // Test hook, see InjectedFault; called with the 0-based solve index.
  void set_fault_injector(std::function<InjectedFault(long solve_index)> injector);
  // The last QP handed to Ipopt and its primal-dual solution (for KKT tests).
  const QpProblem& last_qp() const { return qp_; }
  const CondensedQp& last_condensed() const { return condensed_; }
  const QpSolveResult& last_qp_result() const { return qp_result_; }

 private:
  // One foot block of the last QP solution, in the formulation's layout.
  struct WarmEntry {
    bool valid = false;
    std::array<double, kForceDim> x{}, z_l{}, z_u{};
    std::array<double, 4> lambda{};
  };
  MpcResult fallback(const MpcInput& input, const std::vector<PerLeg<bool>>& contact, MpcStatus status);
  // start_ from the previous solution; true if its forces are the unconstrained minimiser's.
  bool build_warm_start(const MpcInput& input);
  // The warm start's forces replaced by this QP's unconstrained minimiser, when
  // the start's multipliers say no constraint is active; false if not used.
  bool start_from_unconstrained_minimiser();
  // The warm start's forces: the previous solution's, moved off its constraints.
  void start_from_previous_solution();
  void store_warm_start();

  MpcParams params_;
  MpcStats stats_;
  std::unique_ptr<IpoptQpSolver> solver_;
  std::function<InjectedFault(long)> injector_;
  ForcePlan previous_plan_;                      // empty: none yet
  std::vector<PerLeg<WarmEntry>> warm_;          // per step, per leg: last solution
  CondensedQp condensed_;
  UnconstrainedSolve unconstrained_;  // for the unconstrained start (storage kept)
  std::vector<Vec3> warm_forces_;    // per force variable: the start's force before it is moved inside
  std::vector<bool> from_previous_;  // per force variable: taken from the previous solution
  QpProblem qp_;
  QpPoint start_;
  QpSolveResult qp_result_;
};

}  // namespace quadsim::mpc
