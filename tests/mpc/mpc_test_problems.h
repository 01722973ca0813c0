// Problems and a second, independent QP formulation shared by the MPC tests.
#pragma once

#include <random>
#include <vector>

#include "controllers/mpc/convex_mpc.h"

namespace quadsim::mpc::testing {

// The MPC these tests pin on purpose: the reference controller's on the
// PyBullet Laikago (whole mass 21.94 kg, trunk inertia, fz in [0.1, 10] m g).
MpcParams laikago_params();

// Laikago-like foot positions relative to the COM, body = world axes, m.
PerLeg<Vec3> nominal_feet_W(double height_m = 0.42);

// Standing on four feet at rest, x_ref = x0 for the whole horizon.
MpcInput standing_problem(const MpcParams& params);

// A random but plausible problem: state near standing, random contact plan
// (every step has at least one stance foot), feet near nominal, reference
// from a random velocity command.
MpcInput random_problem(const MpcParams& params, std::mt19937& rng);

// A trot-like sequence: diagonal pairs, contact plan shifted by one step per problem.
std::vector<MpcInput> trot_sequence(const MpcParams& params, int count, unsigned seed);

// The dense H (both triangles) and A of a QP from the triplets handed to Ipopt.
void dense_qp_matrices(const QpProblem& qp, Eigen::MatrixXd* H, Eigen::MatrixXd* A);

// Second formulation of the same MPC: states kept as variables with the
// dynamics as equality constraints (sparse Hessian), solved with a fresh
// Ipopt application. Returns the step-0..N-1 plan and the cost J.
struct SparseSolution {
  bool solved = false;
  ForcePlan plan;
  double objective = 0.0;
};
SparseSolution solve_sparse_formulation(const MpcParams& params, const MpcInput& input);

}  // namespace quadsim::mpc::testing
