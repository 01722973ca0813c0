#include "controllers/mpc/convex_mpc.h"

#include "controllers/mpc/sparse_ldl.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace quadsim::mpc {
namespace {

// A solution may violate its constraints by Ipopt's bound relaxation
// (bound_relax_factor 1e-8 of the bound, about 2e-5 N at fz_max); anything
// beyond this is treated as garbage, N.
constexpr double kAcceptedViolation_N = 1e-3;
// Warm start of a foot block with no previous solution: multipliers of its
// bounds and rows. Benchmark iterations (mpc_bench, 300 problems, seeds 1/2):
// 1e-1: 5.03, 1e-3: 4.68, 3e-5: 4.47/4.43, 3e-6: 4.52 (with the 3 N push below).
constexpr double kDefaultMultiplier = 3e-5;

// Warm start: the shifted previous solution sits on its active constraints,
// which makes Ipopt's first steps short; keep this slack from each of them.
// Iterations: 0 N: 5.40, 0.1 N: 5.31, 1 N: 4.81, 3 N: 4.45, 10 N: 4.88, 20 N: 5.02.
constexpr double kWarmSlackPush_N = 3.0;

// The unconstrained start (MpcSolverOptions::unconstrained_start): a
// multiplier above this marks a constraint active in the previous solution
// (Ipopt ends near mu = 1e-11, so an inactive one's is about 1e-9).
constexpr double kActiveMultiplier = 1e-3;
// Its forces are kept this far inside each constraint (`bench mpc` iterations,
// Laikago / A1: 0.5 N: 2.48 / 3.46, 1 N: 2.38 / 3.50, 2 N: 2.36 / 3.82, 3 N: 2.42 / 4.05).
constexpr double kUnconstrainedSlackPush_N = 1.0;
// It is not used when it moves a force by more than this many robot weights
// from the shifted previous plan: a near-singular direction of H (forces the
// feet exert on each other) then dominates, as in a pronk's touchdown.
constexpr double kUnconstrainedMaxMoveWeights = 1.0;

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

int count_stance(const PerLeg<bool>& contact) {
  return static_cast<int>(std::count(contact.begin(), contact.end(), true));
}

[[noreturn]] void bad_param(const std::string& field, double value, const std::string& allowed) {
  std::ostringstream s;
  s << "MpcParams." << field << " = " << value << " is out of range (allowed: " << allowed << ")";
  throw std::invalid_argument(s.str());
}

}  // namespace

void validate(const MpcParams& p) {
  // The robot's fields have no default (mpc_types.h): name the one left unset.
  for (const auto& [field, unset] : {std::pair{"mass_kg", std::isnan(p.mass_kg)}, std::pair{"inertia_B", p.inertia_B.hasNaN()},
                                     std::pair{"fz_min_N", std::isnan(p.fz_min_N)}, std::pair{"fz_max_N", std::isnan(p.fz_max_N)}})
    if (unset)
      throw std::invalid_argument(std::string("MpcParams.") + field +
                                  " is unset: it is the robot's, set from its model by whoever builds the MPC (with_robot_body)");
  if (!(p.mass_kg > 0 && std::isfinite(p.mass_kg))) bad_param("mass_kg", p.mass_kg, "> 0");
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(p.inertia_B);
  if (!p.inertia_B.allFinite() || !p.inertia_B.isApprox(p.inertia_B.transpose()) || eig.eigenvalues().minCoeff() <= 0) {
    bad_param("inertia_B (smallest eigenvalue)", eig.eigenvalues().minCoeff(), "symmetric positive definite");
  }
  if (p.horizon_steps < 1 || p.horizon_steps > 100) bad_param("horizon_steps", p.horizon_steps, "1..100");
  if (!(p.dt_s > 0 && p.dt_s <= 1)) bad_param("dt_s", p.dt_s, "(0, 1] s");
  for (int i = 0; i < kStateDim; ++i) {
    if (!(p.state_weights[i] >= 0 && std::isfinite(p.state_weights[i]))) {
      bad_param("state_weights[" + std::to_string(i) + "]", p.state_weights[i], ">= 0");
    }
  }
  if (!(p.force_weight > 0 && std::isfinite(p.force_weight))) bad_param("force_weight", p.force_weight, "> 0");
  if (!(p.mu > 0 && std::isfinite(p.mu))) bad_param("mu", p.mu, "> 0");
  if (!(p.fz_min_N >= 0)) bad_param("fz_min_N", p.fz_min_N, ">= 0");
  if (!(p.fz_max_N > p.fz_min_N && std::isfinite(p.fz_max_N))) bad_param("fz_max_N", p.fz_max_N, "> fz_min_N");
  if (!(p.solver.tol > 0)) bad_param("solver.tol", p.solver.tol, "> 0");
  if (p.solver.max_iter < 1) bad_param("solver.max_iter", p.solver.max_iter, ">= 1");
  if (p.solver.unconstrained_start_max_iter < 1) {
    bad_param("solver.unconstrained_start_max_iter", p.solver.unconstrained_start_max_iter, ">= 1");
  }
  if (p.solver.shift_steps < 0 || p.solver.shift_steps > p.horizon_steps) {
    bad_param("solver.shift_steps", p.solver.shift_steps, "0..horizon_steps");
  }
  if (!(p.solver.wall_time_budget_s > 0)) bad_param("solver.wall_time_budget_s", p.solver.wall_time_budget_s, "> 0 s");
}

std::string_view to_string(MpcStatus status) {
  switch (status) {
    case MpcStatus::kSolved: return "solved";
    case MpcStatus::kNoStance: return "no_stance";
    case MpcStatus::kFallbackSolverFailed: return "fallback_solver_failed";
    case MpcStatus::kFallbackBudget: return "fallback_budget";
    case MpcStatus::kFallbackInvalid: return "fallback_invalid";
    case MpcStatus::kFallbackBadInput: return "fallback_bad_input";
  }
  return "unknown";
}

void condense(const MpcParams& p, const MpcInput& in, CondensedQp* out) {
  constexpr int kInputRows = CondensedQp::kInputRows;
  using Response = CondensedQp::Response;
  using Block6 = CondensedQp::Block6;
  using FootInput = CondensedQp::FootInput;
  const int N = p.horizon_steps;
  const double yaw = in.x0[kYaw];
  const DiscreteFlow flow = discretise_flow(continuous_A(yaw), p.dt_s);
  const Vector13& w = p.state_weights;

  out->vars.clear();
  out->step_begin.assign(N + 1, 0);
  for (int k = 0; k < N; ++k) {
    out->step_begin[k] = static_cast<int>(out->vars.size());
    for (Leg leg : kAllLegs) {
      if (in.contact[k][index(leg)]) out->vars.push_back({k, leg});
    }
  }
  out->step_begin[N] = static_cast<int>(out->vars.size());
  const int nf = static_cast<int>(out->vars.size());
  const int n = kForceDim * nf;

  // B_c of a foot is zero outside the omega and v rows, so only those six
  // columns of the responses are needed: P[d] = (A_d^d Gamma)(:, omega v),
  // the response of x_{k+1} to an omega/v input at step k - d; QP[d] = Q P[d].
  std::vector<Response>& P = out->powers;
  std::vector<Response>& QP = out->weighted_powers;
  P.resize(N);
  QP.resize(N);
  P[0] = flow.Gamma.middleCols<kInputRows>(kWx);
  // lazyProduct: coefficient-wise and unrolled; Eigen sends products this size to its blocked GEMM.
  for (int d = 1; d < N; ++d) P[d].noalias() = flow.A_d.lazyProduct(P[d - 1]);
  for (int d = 0; d < N; ++d) QP[d] = w.asDiagonal() * P[d];

  // Free response error err_k = A_d^{k+1} x0 - x_ref,k, and the constant term.
  std::vector<Vector13>& err = out->free_error;
  err.resize(N);
  Vector13 x_free = in.x0;
  out->constant = 0.0;
  for (int k = 0; k < N; ++k) {
    x_free = flow.A_d * x_free;
    err[k] = x_free - in.x_ref[k];
    out->constant += err[k].dot(w.cwiseProduct(err[k]));
  }

  // With X = Bqp U + e, J = sum_k |x_{k+1} - x_ref,k|^2_Q + alpha |u|^2 gives
  // H(i, j) = 2 B_i^T S(a, b) B_j + 2 alpha I for forces at steps a >= b, where
  // S(a, b) = sum_{k >= a} P[k - a]^T Q P[k - b] depends only on the two steps
  // (a backward sum over k for each lag a - b), and g_i = 2 B_i^T r(a) with
  // r(a) = sum_{k >= a} P[k - a]^T Q err_k. N^2 / 2 products of 6 x 13 x 6
  // instead of the full M^T M over the 13 x 12 blocks of every foot pair.
  std::vector<Block6>& S = out->step_pairs;
  S.resize(static_cast<std::size_t>(N) * N);
  for (int lag = 0; lag < N; ++lag) {
    Block6 sum = Block6::Zero();
    for (int t = 0; t + lag < N; ++t) {
      sum.noalias() += P[t].transpose().lazyProduct(QP[t + lag]);
      const int a = N - 1 - t;  // sum over k = a..N-1 of P[k - a]^T Q P[k - a + lag]
      if (a - lag >= 0) S[a * N + (a - lag)] = sum;
    }
  }
  std::vector<Eigen::Matrix<double, kInputRows, 1>>& r = out->step_gradients;
  r.resize(N);
  for (int a = 0; a < N; ++a) {
    r[a].setZero();
    for (int k = a; k < N; ++k) r[a].noalias() += QP[k - a].transpose() * err[k];
  }

  // B of each force, omega and v rows: [I_W^-1 [r_i]x; I / m] (as continuous_B_foot).
  const SrbModel model{p.mass_kg, p.inertia_B};
  std::vector<FootInput>& B = out->foot_inputs;
  B.resize(nf);
  for (int i = 0; i < nf; ++i) {
    const ForceVariable& var = out->vars[i];
    B[i] = continuous_B_foot(model, in.r_foot_W[var.step][index(var.leg)], yaw).middleRows<kInputRows>(kWx);
  }

  out->H.resize(n, n);
  out->g.resize(n);
  for (int i = 0; i < nf; ++i) {
    const int a = out->vars[i].step;
    out->g.segment<kForceDim>(kForceDim * i).noalias() = 2.0 * B[i].transpose() * r[a];
    for (int b = 0; b <= a; ++b) {
      const int j_end = b == a ? i + 1 : out->step_begin[b + 1];
      if (out->step_begin[b] == j_end) continue;
      const Eigen::Matrix<double, kForceDim, kInputRows> U = 2.0 * B[i].transpose() * S[a * N + b];
      for (int j = out->step_begin[b]; j < j_end; ++j) {
        out->H.block<kForceDim, kForceDim>(kForceDim * i, kForceDim * j).noalias() = U * B[j];
      }
    }
  }
  out->H.diagonal().array() += 2.0 * p.force_weight;
}

int rows_per_foot(QpFormulation f) { return f == QpFormulation::kPyramidBounds ? 2 : 4; }

Mat3 pyramid_bounds_transform(double mu) {
  Mat3 T;
  T << -1, 0, mu, 0, -1, mu, 0, 0, 1;
  return T;
}

namespace {

// T v for kPyramidBounds's T, which is its own inverse (T T = I): the force
// of a block's variables and the variables of a force alike.
Vec3 pyramid_bounds_map(const MpcParams& p, const Vec3& v) {
  if (p.solver.formulation != QpFormulation::kPyramidBounds) return v;
  return {p.mu * v.z() - v.x(), p.mu * v.z() - v.y(), v.z()};
}

}  // namespace

Vec3 force_from_solution(const MpcParams& p, const Eigen::VectorXd& x, int i) {
  return pyramid_bounds_map(p, x.segment<3>(kForceDim * i));
}

Vec3 solution_from_force(const MpcParams& p, const Vec3& f) { return pyramid_bounds_map(p, f); }

namespace {

// H' = T^T H T for kPyramidBounds, straight into the lower-triangle triplets
// (column-major, as the pattern lists them), 3 x 3 block by 3 x 3 block: T is
// block diagonal. With G a block of H: (G T) has columns -g0, -g1 and
// g2 + mu (g0 + g1); T^T (G T) does the same to its rows.
void write_pyramid_bounds_hessian(double mu, const Eigen::MatrixXd& H_lower, int nf, std::vector<double>* h_val) {
  const std::size_t n = static_cast<std::size_t>(kForceDim) * nf;
  const auto column_start = [n](std::size_t col) { return col * n - col * (col - 1) / 2; };
  for (int j = 0; j < nf; ++j) {
    for (int i = j; i < nf; ++i) {
      double G[3][3];
      for (int r = 0; r < 3; ++r) {
        for (int q = 0; q < 3; ++q) {
          const int row = kForceDim * i + r, col = kForceDim * j + q;
          G[r][q] = row >= col ? H_lower(row, col) : H_lower(col, row);
        }
      }
      double GT[3][3], TGT[3][3];
      for (int r = 0; r < 3; ++r) {
        GT[r][0] = -G[r][0];
        GT[r][1] = -G[r][1];
        GT[r][2] = G[r][2] + mu * (G[r][0] + G[r][1]);
      }
      for (int q = 0; q < 3; ++q) {
        TGT[0][q] = -GT[0][q];
        TGT[1][q] = -GT[1][q];
        TGT[2][q] = GT[2][q] + mu * (GT[0][q] + GT[1][q]);
      }
      for (int q = 0; q < kForceDim; ++q) {
        const std::size_t col = static_cast<std::size_t>(kForceDim) * j + q;
        for (int r = i > j ? 0 : q; r < kForceDim; ++r) {
          (*h_val)[column_start(col) + (static_cast<std::size_t>(kForceDim) * i + r - col)] = TGT[r][q];
        }
      }
    }
  }
}

// f moved inside a stance foot's constraints with this slack from each (at
// most a quarter of the fz range): fz first, then fx and fy within mu fz.
Vec3 inside_constraints(const MpcParams& p, Vec3 f, double slack_N) {
  const double push = std::min(slack_N, 0.25 * (p.fz_max_N - p.fz_min_N));
  f.z() = std::clamp(f.z(), p.fz_min_N + push, p.fz_max_N - push);
  const double lim = std::max(0.0, p.mu * f.z() - push);
  f.x() = std::clamp(f.x(), -lim, lim);
  f.y() = std::clamp(f.y(), -lim, lim);
  return f;
}

}  // namespace

bool solve_unconstrained(const Eigen::MatrixXd& H_lower, const Eigen::VectorXd& g, UnconstrainedSolve* out) {
  const int n = static_cast<int>(g.size());
  out->factor = H_lower;
  out->d.resize(n);
  out->magnitude.setZero(n);
  out->work.resize(sparse_ldl::dense_ldl_work_size(n));
  double* L = out->factor.data();
  const int pivots = sparse_ldl::dense_ldl(sparse_ldl::dense_kernel_in_use(), n, L, out->d.data(),
                                           out->magnitude.data(), out->work.data());
  if (pivots < n || (out->d.array() <= 0.0).any()) return false;  // H is positive definite, or else
  // u = -(L D L^T)^-1 g: forward by columns of L, D, backward by dot products.
  Eigen::VectorXd& u = out->u;
  u = -g;
  for (int j = 0; j < n; ++j) {
    const double uj = u[j];
    const double* column = L + static_cast<std::ptrdiff_t>(j) * n;
    for (int i = j + 1; i < n; ++i) u[i] -= column[i] * uj;
  }
  u.array() /= out->d.array();
  for (int j = n - 1; j >= 0; --j) {
    const double* column = L + static_cast<std::ptrdiff_t>(j) * n;
    double sum = 0.0;
    for (int i = j + 1; i < n; ++i) sum += column[i] * u[i];
    u[j] -= sum;
  }
  return u.allFinite();
}

void to_qp_problem(const MpcParams& p, const CondensedQp& c, QpProblem* out) {
  const QpFormulation form = p.solver.formulation;
  const int nf = static_cast<int>(c.vars.size());
  const int n = kForceDim * nf;
  const int m = rows_per_foot(form) * nf;
  const std::size_t nnz_h = static_cast<std::size_t>(n) * (n + 1) / 2;
  // The pattern depends only on n and the formulation: rebuild it only when n changes.
  if (out->n != n || out->h_row.size() != nnz_h) {
    out->h_row.clear();
    out->h_col.clear();
    for (int col = 0; col < n; ++col) {
      for (int row = col; row < n; ++row) {
        out->h_row.push_back(row);
        out->h_col.push_back(col);
      }
    }
    out->h_val.resize(nnz_h);
    out->a_row.clear();
    out->a_col.clear();
    out->a_val.clear();
    out->x_l.resize(n);
    out->x_u.resize(n);
    out->c_l.setConstant(m, -kIpoptInfinity);
    out->c_u.setZero(m);
    if (form == QpFormulation::kPyramidBounds) {
      // Rows of foot i: a - 2 mu fz <= 0 (fx >= -mu fz), b - 2 mu fz <= 0 (fy >= -mu fz).
      for (int i = 0; i < nf; ++i) {
        for (int axis = 0; axis < 2; ++axis) {
          out->a_row.push_back(2 * i + axis);
          out->a_col.push_back(kForceDim * i + axis);
          out->a_val.push_back(1.0);
          out->a_row.push_back(2 * i + axis);
          out->a_col.push_back(kForceDim * i + 2);
          out->a_val.push_back(-2.0 * p.mu);
        }
        out->x_l.segment<3>(kForceDim * i) << 0.0, 0.0, p.fz_min_N;
        out->x_u.segment<3>(kForceDim * i) << kIpoptInfinity, kIpoptInfinity, p.fz_max_N;
      }
    } else {
      // Pyramid rows of foot i: +-fx - mu fz <= 0, +-fy - mu fz <= 0.
      for (int i = 0; i < nf; ++i) {
        for (int axis = 0; axis < 2; ++axis) {
          for (double sign : {1.0, -1.0}) {
            const int row = 4 * i + 2 * axis + (sign > 0 ? 0 : 1);
            out->a_row.push_back(row);
            out->a_col.push_back(kForceDim * i + axis);
            out->a_val.push_back(sign);
            out->a_row.push_back(row);
            out->a_col.push_back(kForceDim * i + 2);
            out->a_val.push_back(-p.mu);
          }
        }
      }
      for (int i = 0; i < nf; ++i) {
        out->x_l.segment<3>(kForceDim * i) << -kIpoptInfinity, -kIpoptInfinity, p.fz_min_N;
        out->x_u.segment<3>(kForceDim * i) << kIpoptInfinity, kIpoptInfinity, p.fz_max_N;
      }
    }
    out->n = n;
    out->m = m;
  }
  out->g.resize(n);
  if (form == QpFormulation::kPyramidBounds) {
    write_pyramid_bounds_hessian(p.mu, c.H, nf, &out->h_val);
    const Mat3 T = pyramid_bounds_transform(p.mu);
    for (int i = 0; i < nf; ++i) out->g.segment<3>(kForceDim * i) = T.transpose() * c.g.segment<3>(kForceDim * i);
  } else {
    std::size_t k = 0;
    for (int col = 0; col < n; ++col) {
      for (int row = col; row < n; ++row) out->h_val[k++] = c.H(row, col);
    }
    out->g = c.g;
  }
  out->objective_constant = c.constant;
}

double plan_cost(const MpcParams& p, const MpcInput& in, const ForcePlan& plan) {
  const double yaw = in.x0[kYaw];
  const SrbModel model{p.mass_kg, p.inertia_B};
  const DiscreteFlow flow = discretise_flow(continuous_A(yaw), p.dt_s);
  Vector13 x = in.x0;
  double J = 0.0;
  for (int k = 0; k < p.horizon_steps; ++k) {
    InputVector u;
    for (Leg leg : kAllLegs) u.segment<3>(kForceDim * index(leg)) = plan[k][index(leg)];
    x = flow.A_d * x + flow.Gamma * (continuous_B(model, in.r_foot_W[k], yaw) * u);
    const Vector13 err = x - in.x_ref[k];
    J += err.dot(p.state_weights.cwiseProduct(err)) + p.force_weight * u.squaredNorm();
  }
  return J;
}

double constraint_violation(const MpcParams& p, const std::vector<PerLeg<bool>>& contact, const ForcePlan& plan) {
  double worst = 0.0;
  for (std::size_t k = 0; k < contact.size(); ++k) {
    for (Leg leg : kAllLegs) {
      const Vec3& f = plan[k][index(leg)];
      if (!f.allFinite()) return std::numeric_limits<double>::infinity();
      if (!contact[k][index(leg)]) {
        worst = std::max(worst, f.cwiseAbs().maxCoeff());
      } else {
        worst = std::max({worst, p.fz_min_N - f.z(), f.z() - p.fz_max_N, std::abs(f.x()) - p.mu * f.z(),
                          std::abs(f.y()) - p.mu * f.z()});
      }
    }
  }
  return worst;
}

Vec3 clamp_stance_force(const MpcParams& p, const Vec3& f) {
  const double fz = std::isfinite(f.z()) ? std::clamp(f.z(), p.fz_min_N, p.fz_max_N) : p.fz_min_N;
  const double lim = p.mu * fz;
  const double fx = std::isfinite(f.x()) ? std::clamp(f.x(), -lim, lim) : 0.0;
  const double fy = std::isfinite(f.y()) ? std::clamp(f.y(), -lim, lim) : 0.0;
  return {fx, fy, fz};
}

PerLeg<Vec3> static_weight_distribution(const MpcParams& p, const PerLeg<bool>& contact) {
  PerLeg<Vec3> f{};
  const int n = count_stance(contact);
  for (Leg leg : kAllLegs) {
    f[index(leg)] = contact[index(leg)] ? clamp_stance_force(p, Vec3(0, 0, p.mass_kg * kGravity / n)) : Vec3::Zero();
  }
  return f;
}

ForcePlan shifted_fallback_plan(const MpcParams& p, const ForcePlan& previous,
                                const std::vector<PerLeg<bool>>& contact) {
  ForcePlan plan(contact.size());
  for (std::size_t k = 0; k < contact.size(); ++k) {
    const PerLeg<Vec3> share = static_weight_distribution(p, contact[k]);
    for (Leg leg : kAllLegs) {
      const std::size_t l = index(leg);
      if (!contact[k][l]) {
        plan[k][l] = Vec3::Zero();
        continue;
      }
      Vec3 f = share[l];
      if (!previous.empty()) {
        const Vec3& old = previous[std::min(k + static_cast<std::size_t>(p.solver.shift_steps), previous.size() - 1)][l];
        // A foot that was in swing in the old plan has no force to keep.
        if (old.allFinite() && old.z() > 0) f = old;
      }
      plan[k][l] = clamp_stance_force(p, f);
    }
  }
  return plan;
}

ConvexMpc::ConvexMpc(const MpcParams& params) : params_(params) {
  validate(params_);
  IpoptQpOptions options;
  options.tol = params_.solver.tol;
  options.max_iter = params_.solver.max_iter;
  options.warm_start = params_.solver.warm_start;
  options.tuning = params_.solver.tuning;
  solver_ = std::make_unique<IpoptQpSolver>(options);
}

ConvexMpc::~ConvexMpc() = default;

void ConvexMpc::reset() {
  previous_plan_.clear();
  warm_.clear();
}

void ConvexMpc::set_fault_injector(std::function<InjectedFault(long)> injector) { injector_ = std::move(injector); }

bool ConvexMpc::build_warm_start(const MpcInput& in) {
  const int N = params_.horizon_steps;
  const bool bounds = params_.solver.formulation == QpFormulation::kPyramidBounds;
  const int rpf = rows_per_foot(params_.solver.formulation);
  const std::size_t nf = condensed_.vars.size();
  start_.x.resize(qp_.n);
  start_.z_l.setZero(qp_.n);
  start_.z_u.setZero(qp_.n);
  start_.lambda.resize(qp_.m);
  warm_forces_.resize(nf);
  from_previous_.assign(nf, false);
  const bool have_warm = static_cast<int>(warm_.size()) == N;
  for (std::size_t i = 0; i < nf; ++i) {
    const ForceVariable& var = condensed_.vars[i];
    // Step k of this plan is step k + shift of the previous one; the last step repeats.
    const int src = std::min(var.step + params_.solver.shift_steps, N - 1);
    const WarmEntry* w = have_warm && warm_[src][index(var.leg)].valid ? &warm_[src][index(var.leg)] : nullptr;
    if (w != nullptr) {
      for (int j = 0; j < kForceDim; ++j) {
        start_.x[kForceDim * i + j] = w->x[j];
        start_.z_l[kForceDim * i + j] = w->z_l[j];
        start_.z_u[kForceDim * i + j] = w->z_u[j];
      }
      for (int r = 0; r < rpf; ++r) start_.lambda[rpf * i + r] = w->lambda[r];
      warm_forces_[i] = force_from_solution(params_, start_.x, static_cast<int>(i));
      from_previous_[i] = true;
      continue;
    }
    warm_forces_[i] = static_weight_distribution(params_, in.contact[var.step])[index(var.leg)];
    start_.x.segment<3>(kForceDim * i) = solution_from_force(params_, warm_forces_[i]);
    // The bounds of fz, and with kPyramidBounds those of a and b.
    start_.z_l[kForceDim * i + 2] = kDefaultMultiplier;
    start_.z_u[kForceDim * i + 2] = kDefaultMultiplier;
    if (bounds) start_.z_l.segment<2>(kForceDim * i).setConstant(kDefaultMultiplier);
    for (int r = 0; r < rpf; ++r) start_.lambda[rpf * i + r] = kDefaultMultiplier;
  }
  if (params_.solver.unconstrained_start && have_warm && start_from_unconstrained_minimiser()) {
    ++stats_.unconstrained_starts;
    return true;
  }
  start_from_previous_solution();
  return false;
}

void ConvexMpc::start_from_previous_solution() {
  // Move the previous solution's forces off the constraints they were sitting on.
  for (std::size_t i = 0; i < warm_forces_.size(); ++i) {
    start_.x.segment<3>(kForceDim * i) = solution_from_force(
        params_, from_previous_[i] ? inside_constraints(params_, warm_forces_[i], kWarmSlackPush_N) : warm_forces_[i]);
  }
}

// The shifted previous solution is a good start only where the new problem's
// optimum is near it: when its initial state differs from the one the previous
// plan predicted (the model's error, a push), the start is off the optimum in
// every step of the horizon, most in the first, and Ipopt spends iterations
// getting there. When no constraint was active, the new optimum is likely the
// unconstrained minimiser -H^-1 g, one LDL^T factorisation of H away.
bool ConvexMpc::start_from_unconstrained_minimiser() {
  const auto any_active = [](const Eigen::VectorXd& multipliers) {
    return (multipliers.array() > kActiveMultiplier).any();
  };
  if (any_active(start_.z_l) || any_active(start_.z_u) || any_active(start_.lambda)) return false;
  if (!solve_unconstrained(condensed_.H, condensed_.g, &unconstrained_)) return false;
  const Eigen::VectorXd& u = unconstrained_.u;
  const double max_move_N = kUnconstrainedMaxMoveWeights * params_.mass_kg * kGravity;
  for (std::size_t i = 0; i < warm_forces_.size(); ++i) {
    const Vec3 move = u.segment<3>(kForceDim * i) - warm_forces_[i];
    if (!move.allFinite() || move.cwiseAbs().maxCoeff() > max_move_N) return false;
  }
  for (std::size_t i = 0; i < warm_forces_.size(); ++i) {
    const Vec3 f = inside_constraints(params_, u.segment<3>(kForceDim * i), kUnconstrainedSlackPush_N);
    start_.x.segment<3>(kForceDim * i) = solution_from_force(params_, f);
  }
  return true;
}

void ConvexMpc::store_warm_start() {
  const int rpf = rows_per_foot(params_.solver.formulation);
  warm_.assign(params_.horizon_steps, PerLeg<WarmEntry>{});
  const QpPoint& s = qp_result_.solution;
  for (std::size_t i = 0; i < condensed_.vars.size(); ++i) {
    const ForceVariable& var = condensed_.vars[i];
    WarmEntry& w = warm_[var.step][index(var.leg)];
    w.valid = true;
    for (int j = 0; j < kForceDim; ++j) {
      w.x[j] = s.x[kForceDim * i + j];
      w.z_l[j] = s.z_l[kForceDim * i + j];
      w.z_u[j] = s.z_u[kForceDim * i + j];
    }
    for (int r = 0; r < rpf; ++r) w.lambda[r] = s.lambda[rpf * i + r];
  }
}

MpcResult ConvexMpc::fallback(const MpcInput& in, const std::vector<PerLeg<bool>>& contact, MpcStatus status) {
  MpcResult result;
  result.status = status;
  result.plan = shifted_fallback_plan(params_, previous_plan_, contact);
  previous_plan_ = result.plan;
  warm_.clear();  // multipliers of an older solve would mislead the next warm start
  ++stats_.fallbacks;
  return result;
}

MpcResult ConvexMpc::solve(const MpcInput& in) {
  const Clock::time_point t0 = Clock::now();
  const long solve_index = stats_.solves++;
  const InjectedFault fault = injector_ ? injector_(solve_index) : InjectedFault::kNone;
  const int N = params_.horizon_steps;
  const double budget_s = params_.solver.wall_time_budget_s;
  // An injected overrun moves the clock seen by the budget check past the budget.
  const double clock_offset_s = fault == InjectedFault::kBudgetOverrun ? 2.0 * budget_s : 0.0;
  const auto elapsed_s = [&] { return seconds_since(t0) + clock_offset_s; };
  const auto finish = [&](MpcResult r) {
    for (Leg leg : kAllLegs) r.f_W[index(leg)] = r.plan[0][index(leg)];
    r.solve_time_s = seconds_since(t0);
    if (elapsed_s() > budget_s) ++stats_.budget_overruns;
    if (r.status == MpcStatus::kSolved) ++stats_.solved;
    stats_.total_iterations += r.iterations;
    stats_.max_solve_time_s = std::max(stats_.max_solve_time_s, r.solve_time_s);
    return r;
  };

  // Validate at the boundary: sizes and finiteness.
  const auto sized = [N](const auto& v) { return static_cast<int>(v.size()) == N; };
  bool valid = sized(in.x_ref) && sized(in.contact) && sized(in.r_foot_W) && in.x0.allFinite();
  for (int k = 0; valid && k < N; ++k) {
    valid = in.x_ref[k].allFinite();
    for (Leg leg : kAllLegs) valid = valid && in.r_foot_W[k][index(leg)].allFinite();
  }
  if (!valid) {
    ++stats_.failures;
    // Without a usable contact plan, assume every foot is down (safest when standing).
    const std::vector<PerLeg<bool>> contact =
        sized(in.contact) ? in.contact : std::vector<PerLeg<bool>>(N, PerLeg<bool>{true, true, true, true});
    return finish(fallback(in, contact, MpcStatus::kFallbackBadInput));
  }

  bool any_stance = false;
  for (const PerLeg<bool>& c : in.contact) any_stance = any_stance || count_stance(c) > 0;
  if (!any_stance) {
    MpcResult r;
    r.status = MpcStatus::kNoStance;
    r.plan.assign(N, PerLeg<Vec3>{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()});
    r.objective = plan_cost(params_, in, r.plan);
    previous_plan_ = r.plan;
    warm_.clear();
    return finish(r);
  }

  condense(params_, in, &condensed_);
  to_qp_problem(params_, condensed_, &qp_);
  // Without warm start only the primal point (static weight share) is used.
  if (!params_.solver.warm_start) warm_.clear();
  const bool unconstrained = build_warm_start(in);
  std::function<bool()> keep_going;
  if (params_.solver.budget_policy == BudgetPolicy::kFallBack) keep_going = [&] { return elapsed_s() <= budget_s; };
  // Ipopt's Mehrotra mode has no globalisation and can cycle from a start
  // (one of the 8300 solves of the 26 locomotion runs, 8 s each, did from the
  // unconstrained one): a solve from it that has not converged within
  // unconstrained_start_max_iter starts again from the shifted previous solution.
  int callbacks = 0;
  bool capped = false;
  const std::function<bool()> capped_keep_going = [&] {
    capped = ++callbacks > params_.solver.unconstrained_start_max_iter;  // the first callback is iteration 0
    return !capped && (!keep_going || keep_going());
  };
  qp_result_ = solver_->solve(qp_, start_, unconstrained ? capped_keep_going : keep_going);
  if (unconstrained && qp_result_.status != QpSolveStatus::kSolved &&
      (capped || qp_result_.status == QpSolveStatus::kFailed)) {
    ++stats_.unconstrained_restarts;
    const int first_iterations = qp_result_.iterations;
    start_from_previous_solution();
    qp_result_ = solver_->solve(qp_, start_, keep_going);
    qp_result_.iterations += first_iterations;
  }
  if (qp_result_.reoptimized) ++stats_.reoptimizations;

  if (fault == InjectedFault::kSolverFailure) qp_result_.status = QpSolveStatus::kFailed;
  if (fault == InjectedFault::kGarbage) qp_result_.solution.x.setConstant(qp_.n, std::numeric_limits<double>::quiet_NaN());

  MpcStatus status = MpcStatus::kSolved;
  ForcePlan plan;
  if (qp_result_.status == QpSolveStatus::kStoppedByCallback) {
    status = MpcStatus::kFallbackBudget;
  } else if (qp_result_.status == QpSolveStatus::kFailed) {
    status = MpcStatus::kFallbackSolverFailed;
  } else if (qp_result_.solution.x.size() != qp_.n || !qp_result_.solution.x.allFinite()) {
    status = MpcStatus::kFallbackInvalid;
  } else {
    plan.assign(N, PerLeg<Vec3>{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()});
    for (std::size_t i = 0; i < condensed_.vars.size(); ++i) {
      const ForceVariable& var = condensed_.vars[i];
      plan[var.step][index(var.leg)] = force_from_solution(params_, qp_result_.solution.x, static_cast<int>(i));
    }
    if (constraint_violation(params_, in.contact, plan) > kAcceptedViolation_N) status = MpcStatus::kFallbackInvalid;
  }

  if (status != MpcStatus::kSolved) {
    if (status != MpcStatus::kFallbackBudget) ++stats_.failures;
    MpcResult r = fallback(in, in.contact, status);
    r.iterations = qp_result_.iterations;
    r.objective = plan_cost(params_, in, r.plan);
    return finish(r);
  }
  // Remove Ipopt's bound relaxation so the plan satisfies its constraints exactly.
  for (int k = 0; k < N; ++k) {
    for (Leg leg : kAllLegs) {
      if (in.contact[k][index(leg)]) plan[k][index(leg)] = clamp_stance_force(params_, plan[k][index(leg)]);
    }
  }
  store_warm_start();
  previous_plan_ = plan;
  MpcResult r;
  r.status = MpcStatus::kSolved;
  r.plan = std::move(plan);
  r.iterations = qp_result_.iterations;
  r.objective = qp_result_.objective;
  return finish(r);
}

}  // namespace quadsim::mpc
