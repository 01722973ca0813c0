// A sparse LDL^T factorisation for Ipopt's KKT systems, plugged into Ipopt
// as its "ma27" linear solver through the HSL loader's LSL_setMA27 hook.
//
// Why: with MUMPS, 84 % of an MPC solve went into MUMPS's fixed per-call
// costs (docs/design/mpc.md). Ipopt's KKT matrices for the condensed MPC QP are
// quasi-definite once the slack rows are eliminated first, so a fill-reducing
// ordering (Eigen's AMD) and 1x1 pivots in that order give an exact LDL^T and,
// by Sylvester's law, the inertia Ipopt needs. Ipopt's interior-point
// algorithm, its inertia correction and all its options stay as they are.
//
// The factor lives in the work arrays Ipopt owns (A, IW); besides them there
// is only a per-thread memo of pattern analyses (each a pure function of the
// pattern), so the solver is safe on any thread. A pivot that is zero, not
// finite, or lost to cancellation is reported as rank deficiency (MA27's
// IFLAG 3), upon which Ipopt regularises the matrix and factorises again.
#pragma once

#include <vector>

namespace quadsim::mpc {

// Makes Ipopt's linear_solver "ma27" use this factorisation. Idempotent and
// thread-safe; must run before the IpoptApplication is initialised.
void register_sparse_ldl_with_ipopt();

namespace sparse_ldl {

// Elimination order (order[new] = old) for a symmetric n x n pattern given as
// 0-based triplets (either triangle, duplicates allowed): Eigen's AMD order,
// except that a node with no diagonal entry waits until one of its neighbours
// is eliminated, so that its pivot is a Schur complement and not a zero.
std::vector<int> elimination_order(int n, const std::vector<int>& rows, const std::vector<int>& cols);

// MA27's calling convention (1-based triplets, Fortran-style pointers), as
// Ipopt's Ma27TSolverInterface calls it. INFO entries set: 1 (flag: 0 ok, 1 index out of range,
// 3 rank deficient, -3/-4 IW/A too small), 2 (rank or required size),
// 5 and 6 (A and IW sizes needed, from the analysis), 9, 10, 12, 13, 15
// (negative pivots).
void ma27id(int* icntl, double* cntl);
void ma27ad(int* n, int* nz, const int* irn, const int* icn, int* iw, int* liw, int* ikeep, int* iw1, int* nsteps,
            int* iflag, int* icntl, double* cntl, int* info, double* ops);
void ma27bd(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw, int* liw, int* ikeep,
            int* nsteps, int* maxfrt, int* iw1, int* icntl, double* cntl, int* info);
void ma27cd(int* n, double* a, int* la, int* iw, int* liw, double* w, int* maxfrt, double* rhs, int* iw1,
            int* nsteps, int* icntl, double* cntl);

// The dense trailing-block kernel, compiled twice from one source: for
// baseline x86-64 (SSE2) and for AVX2 (without FMA). Every element is the
// same sequence of multiplies and subtractions in both (no reassociated
// sums), so the factors are bit-identical; the solver picks AVX2 once, at
// its first factorisation, where the CPU has it.
enum class DenseKernel { kBaseline, kAvx2 };
bool dense_kernel_supported(DenseKernel kernel);
DenseKernel dense_kernel_in_use();

// Doubles of work space dense_ldl needs for a block of order m.
int dense_ldl_work_size(int m);

// LDL^T with 1x1 pivots in order of the symmetric m x m block s (column-major;
// only its lower triangle is read or written): L's strict lower part
// overwrites s's, D goes to d. magnitude[j] is
// the size of the terms pivot j was already reduced by (0 for a plain matrix):
// a pivot that is zero, not finite or at most 1e-14 of its terms is a
// cancellation. Returns the number of pivots computed (m, or the index of the
// cancelled one). kernel must be supported.
int dense_ldl(DenseKernel kernel, int m, double* s, double* d, const double* magnitude, double* work);

}  // namespace sparse_ldl
}  // namespace quadsim::mpc
