#include "mpc_test_problems.h"

#include "controllers/mpc/reference_trajectory.h"

namespace quadsim::mpc::testing {

MpcParams laikago_params() {
  constexpr double kLaikagoMass_kg = 21.94;
  const Mat3 kLaikagoTrunkInertia_kgm2 = Vec3(0.07335, 0.25068, 0.25447).asDiagonal();
  constexpr double kFzMinWeights = 0.1, kFzMaxWeights = 10.0;
  return with_robot_body(MpcParams{}, kLaikagoMass_kg, kLaikagoTrunkInertia_kgm2, kFzMinWeights, kFzMaxWeights);
}

PerLeg<Vec3> nominal_feet_W(double height_m) {
  return {Vec3(0.199, -0.13, -height_m), Vec3(0.199, 0.13, -height_m), Vec3(-0.238, -0.13, -height_m),
          Vec3(-0.238, 0.13, -height_m)};
}

MpcInput standing_problem(const MpcParams& params) {
  const int N = params.horizon_steps;
  MpcInput in;
  in.x0 = make_state(Vec3::Zero(), Vec3(0, 0, 0.42), Vec3::Zero(), Vec3::Zero());
  in.x_ref.assign(N, in.x0);
  in.contact.assign(N, PerLeg<bool>{true, true, true, true});
  in.r_foot_W.assign(N, nominal_feet_W());
  return in;
}

MpcInput random_problem(const MpcParams& params, std::mt19937& rng) {
  const int N = params.horizon_steps;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::bernoulli_distribution coin(0.6);
  MpcInput in;
  in.x0 = make_state(Vec3(0.1 * u(rng), 0.1 * u(rng), 3.0 * u(rng)), Vec3(u(rng), u(rng), 0.42 + 0.04 * u(rng)),
                     Vec3(0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng)), Vec3(0.5 * u(rng), 0.3 * u(rng), 0.2 * u(rng)));
  const Command cmd{0.8 * u(rng), 0.3 * u(rng), 0.8 * u(rng)};
  in.x_ref = make_reference(in.x0, cmd, 0.42, N, params.dt_s);
  const Mat3 Rz = rot_z(in.x0[kYaw]);
  PerLeg<Vec3> feet = nominal_feet_W(in.x0[kPz]);
  for (Vec3& f : feet) f = Rz * (f + Vec3(0.05 * u(rng), 0.03 * u(rng), 0.01 * u(rng)));
  for (int k = 0; k < N; ++k) {
    PerLeg<bool> c{};
    do {
      for (bool& b : c) b = coin(rng);
    } while (!(c[0] || c[1] || c[2] || c[3]));
    in.contact.push_back(c);
    in.r_foot_W.push_back(feet);
  }
  return in;
}

std::vector<MpcInput> trot_sequence(const MpcParams& params, int count, unsigned seed) {
  const int N = params.horizon_steps;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<MpcInput> seq;
  Vector13 x = make_state(Vec3::Zero(), Vec3(0, 0, 0.42), Vec3::Zero(), Vec3(0.3, 0, 0));
  const Command cmd{0.5, 0.0, 0.0};
  // 20-step trot cycle: both pairs down for 2 steps, one pair for 8.
  const auto stance = [](Leg leg, int step) {
    const int phase = step % 20;
    const bool pair_a = leg == Leg::FR || leg == Leg::RL;
    return pair_a ? (phase < 12) : (phase >= 10 || phase < 2);
  };
  for (int i = 0; i < count; ++i) {
    MpcInput in;
    x[kRoll] = 0.02 * u(rng);
    x[kPitch] = 0.02 * u(rng);
    x[kWx] = 0.2 * u(rng);
    x[kWy] = 0.2 * u(rng);
    x[kPz] = 0.42 + 0.01 * u(rng);
    x[kPx] += 0.5 * params.dt_s;
    in.x0 = x;
    in.x_ref = make_reference(x, cmd, 0.42, N, params.dt_s);
    for (int k = 0; k < N; ++k) {
      PerLeg<bool> c;
      for (Leg leg : kAllLegs) c[index(leg)] = stance(leg, i + k);
      in.contact.push_back(c);
      PerLeg<Vec3> feet = nominal_feet_W();
      for (Vec3& f : feet) f.x() += 0.05 * u(rng);
      in.r_foot_W.push_back(feet);
    }
    seq.push_back(std::move(in));
  }
  return seq;
}

void dense_qp_matrices(const QpProblem& qp, Eigen::MatrixXd* H, Eigen::MatrixXd* A) {
  H->setZero(qp.n, qp.n);
  A->setZero(qp.m, qp.n);
  for (std::size_t k = 0; k < qp.h_val.size(); ++k) {
    (*H)(qp.h_row[k], qp.h_col[k]) = qp.h_val[k];
    (*H)(qp.h_col[k], qp.h_row[k]) = qp.h_val[k];
  }
  for (std::size_t k = 0; k < qp.a_val.size(); ++k) (*A)(qp.a_row[k], qp.a_col[k]) += qp.a_val[k];
}

SparseSolution solve_sparse_formulation(const MpcParams& p, const MpcInput& in) {
  const int N = p.horizon_steps;
  const double yaw = in.x0[kYaw];
  const SrbModel model{p.mass_kg, p.inertia_B};
  const DiscreteFlow flow = discretise_flow(continuous_A(yaw), p.dt_s);

  // Variables: stance forces (in ConvexMpc's order), then x_1..x_N.
  std::vector<ForceVariable> vars;
  for (int k = 0; k < N; ++k) {
    for (Leg leg : kAllLegs) {
      if (in.contact[k][index(leg)]) vars.push_back({k, leg});
    }
  }
  const int nu = kForceDim * static_cast<int>(vars.size());
  const int n = nu + kStateDim * N;
  const auto xi = [&](int k, int i) { return nu + kStateDim * k + i; };  // index of x_{k+1}[i]
  QpProblem qp;
  qp.n = n;
  qp.g = Eigen::VectorXd::Zero(n);
  qp.x_l = Eigen::VectorXd::Constant(n, -kIpoptInfinity);
  qp.x_u = Eigen::VectorXd::Constant(n, kIpoptInfinity);
  for (int v = 0; v < nu; ++v) {
    qp.h_row.push_back(v);
    qp.h_col.push_back(v);
    qp.h_val.push_back(2.0 * p.force_weight);
  }
  for (std::size_t v = 0; v < vars.size(); ++v) {
    qp.x_l[kForceDim * v + 2] = p.fz_min_N;
    qp.x_u[kForceDim * v + 2] = p.fz_max_N;
  }
  for (int k = 0; k < N; ++k) {
    for (int i = 0; i < kStateDim; ++i) {
      const double w = p.state_weights[i];
      qp.objective_constant += w * in.x_ref[k][i] * in.x_ref[k][i];
      if (w == 0) continue;
      qp.h_row.push_back(xi(k, i));
      qp.h_col.push_back(xi(k, i));
      qp.h_val.push_back(2.0 * w);
      qp.g[xi(k, i)] = -2.0 * w * in.x_ref[k][i];
    }
  }
  // Dynamics rows: x_{k+1} - A_d x_k - Gamma B_c,k u_k = (A_d x0 for k = 0, else 0).
  int row = 0;
  std::vector<double> rhs;
  for (int k = 0; k < N; ++k) {
    const Vector13 free = k == 0 ? Vector13(flow.A_d * in.x0) : Vector13::Zero();
    for (int i = 0; i < kStateDim; ++i, ++row) {
      qp.a_row.push_back(row);
      qp.a_col.push_back(xi(k, i));
      qp.a_val.push_back(1.0);
      if (k > 0) {
        for (int j = 0; j < kStateDim; ++j) {
          if (flow.A_d(i, j) == 0) continue;
          qp.a_row.push_back(row);
          qp.a_col.push_back(xi(k - 1, j));
          qp.a_val.push_back(-flow.A_d(i, j));
        }
      }
      for (std::size_t v = 0; v < vars.size(); ++v) {
        if (vars[v].step != k) continue;
        const Eigen::Matrix<double, kStateDim, kForceDim> Bd =
            flow.Gamma * continuous_B_foot(model, in.r_foot_W[k][index(vars[v].leg)], yaw);
        for (int c = 0; c < kForceDim; ++c) {
          if (Bd(i, c) == 0) continue;
          qp.a_row.push_back(row);
          qp.a_col.push_back(kForceDim * static_cast<int>(v) + c);
          qp.a_val.push_back(-Bd(i, c));
        }
      }
      rhs.push_back(free[i]);
    }
  }
  // Pyramid rows, as in ConvexMpc.
  for (std::size_t v = 0; v < vars.size(); ++v) {
    for (int axis = 0; axis < 2; ++axis) {
      for (double sign : {1.0, -1.0}) {
        qp.a_row.insert(qp.a_row.end(), {row, row});
        qp.a_col.insert(qp.a_col.end(), {kForceDim * static_cast<int>(v) + axis, kForceDim * static_cast<int>(v) + 2});
        qp.a_val.insert(qp.a_val.end(), {sign, -p.mu});
        rhs.push_back(-kIpoptInfinity);  // marker: inequality
        ++row;
      }
    }
  }
  qp.m = row;
  qp.c_l.resize(row);
  qp.c_u.resize(row);
  for (int r = 0; r < row; ++r) {
    if (rhs[r] == -kIpoptInfinity) {
      qp.c_l[r] = -kIpoptInfinity;
      qp.c_u[r] = 0.0;
    } else {
      qp.c_l[r] = qp.c_u[r] = rhs[r];
    }
  }

  IpoptQpOptions options;
  options.warm_start = false;
  IpoptQpSolver solver(options);
  QpPoint start;
  start.x = Eigen::VectorXd::Zero(n);
  for (std::size_t v = 0; v < vars.size(); ++v) start.x[kForceDim * v + 2] = p.mass_kg * kGravity / 2;
  const QpSolveResult r = solver.solve(qp, start, {});
  SparseSolution out;
  out.solved = r.status == QpSolveStatus::kSolved;
  out.objective = r.objective;
  out.plan.assign(N, PerLeg<Vec3>{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()});
  if (out.solved) {
    for (std::size_t v = 0; v < vars.size(); ++v) {
      out.plan[vars[v].step][index(vars[v].leg)] = r.solution.x.segment<3>(kForceDim * v);
    }
  }
  return out;
}

}  // namespace quadsim::mpc::testing
