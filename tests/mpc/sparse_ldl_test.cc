// The sparse LDL^T behind Ipopt's "ma27": solutions, inertia, ordering and
// error reports, called the way Ipopt's Ma27TSolverInterface calls it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "controllers/mpc/sparse_ldl.h"

using namespace quadsim::mpc;

namespace {

// Backward error |K x - b| / (|K| |x| + |b|) of a stable factorisation: a
// few hundred rounding errors at most, even with interior-point scaling.
constexpr double kBackwardErrorTol = 1e-13;
// Forward error on well-conditioned systems (condition number below 1e4).
constexpr double kSolutionTol = 1e-10;

// A symmetric matrix as 1-based lower-triangle triplets, duplicates allowed
// (Ipopt passes the Hessian and its diagonal perturbation as separate entries).
struct Triplets {
  int n = 0;
  std::vector<int> irn, icn;
  std::vector<double> val;
  void add(int i, int j, double v) {  // 0-based in, any triangle
    irn.push_back(std::max(i, j) + 1);
    icn.push_back(std::min(i, j) + 1);
    val.push_back(v);
  }
  std::vector<int> elimination_order() const {  // of the pattern, 0-based as the API takes it
    std::vector<int> rows, cols;
    for (std::size_t e = 0; e < val.size(); ++e) {
      rows.push_back(irn[e] - 1);
      cols.push_back(icn[e] - 1);
    }
    return sparse_ldl::elimination_order(n, rows, cols);
  }
  Eigen::MatrixXd dense() const {
    Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n, n);
    for (std::size_t e = 0; e < val.size(); ++e) {
      const int i = irn[e] - 1, j = icn[e] - 1;
      k(i, j) += val[e];
      if (i != j) k(j, i) += val[e];
    }
    return k;
  }
};

struct Ma27Run {
  int flag = 0;
  int info2 = 0;
  int negative_pivots = -1;
  int reals_needed = 0;
  Eigen::VectorXd x;
};

// Analysis, factorisation and one solve, with Ipopt's array sizes
// (ma27_la_init_factor and ma27_liw_init_factor 5) unless la / liw are given.
Ma27Run factor_and_solve(const Triplets& t, const Eigen::VectorXd& b, int la = 0, int liw = 0) {
  Ma27Run run;
  int n = t.n, nz = static_cast<int>(t.val.size());
  int icntl[30];
  double cntl[5];
  sparse_ldl::ma27id(icntl, cntl);
  int liw_analysis = 2 * (2 * nz + 3 * n + 1);
  std::vector<int> iw(liw_analysis), ikeep(3 * n), iw1(2 * n);
  int nsteps = 0, iflag = 0, info[20];
  double ops = 0.0;
  sparse_ldl::ma27ad(&n, &nz, t.irn.data(), t.icn.data(), iw.data(), &liw_analysis, ikeep.data(), iw1.data(), &nsteps,
                     &iflag, icntl, cntl, info, &ops);
  run.flag = info[0];
  run.info2 = info[1];
  run.reals_needed = info[4];
  if (run.flag != 0) return run;
  if (la == 0) la = std::max(5 * info[4], nz);
  if (liw == 0) liw = 5 * info[5];
  std::vector<double> a(la);
  std::copy(t.val.begin(), t.val.end(), a.begin());
  iw.assign(liw, 0);
  int maxfrt = 0;
  sparse_ldl::ma27bd(&n, &nz, t.irn.data(), t.icn.data(), a.data(), &la, iw.data(), &liw, ikeep.data(), &nsteps,
                     &maxfrt, iw1.data(), icntl, cntl, info);
  run.flag = info[0];
  run.info2 = info[1];
  if (run.flag != 0) return run;
  run.negative_pivots = info[14];
  std::vector<double> w(maxfrt);
  std::vector<int> iw1_solve(nsteps);
  run.x = b;
  sparse_ldl::ma27cd(&n, a.data(), &la, iw.data(), &liw, w.data(), &maxfrt, run.x.data(), iw1_solve.data(), &nsteps,
                     icntl, cntl);
  return run;
}

double backward_error(const Eigen::MatrixXd& k, const Eigen::VectorXd& x, const Eigen::VectorXd& b) {
  return (k * x - b).norm() / (k.norm() * x.norm() + b.norm());
}

int negative_eigenvalues(const Eigen::MatrixXd& k) {
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(k).eigenvalues();
  return static_cast<int>((ev.array() < 0.0).count());
}

// Ipopt's KKT matrix for min 0.5 x'Hx s.t. d(x) = J x - s, bounds on s:
// [H + D_x, 0, J^T; 0, Sigma_s, -I; J, -I, 0] on (x, s, y). J has rows of
// two entries, as the friction pyramid's, and is rank-deficient (four rows
// on three variables); Sigma_s spans 1e-8..1e8 as near an interior-point optimum.
Triplets ipopt_kkt(int n, int m, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> var(0, n - 1);
  std::uniform_real_distribution<double> log_sigma(-8.0, 8.0);
  Triplets t;
  t.n = n + 2 * m;
  Eigen::MatrixXd r = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return u(rng); });
  const Eigen::MatrixXd h = r * r.transpose() + 1e-3 * Eigen::MatrixXd::Identity(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = j; i < n; ++i) t.add(i, j, h(i, j));
    t.add(j, j, 1e-4 * (1.0 + u(rng)));  // D_x, a separate (duplicate) entry
  }
  for (int k = 0; k < m; ++k) {
    const int s = n + k, y = n + m + k;
    t.add(s, s, std::pow(10.0, log_sigma(rng)));
    t.add(y, s, -1.0);
    const int a = var(rng);
    int b = var(rng);
    if (b == a) b = (a + 1) % n;
    t.add(y, a, u(rng));
    t.add(y, b, u(rng));
  }
  return t;
}

}  // namespace

TEST_CASE("Sparse LDL: Ipopt-shaped KKT systems are solved with the right inertia", "[mpc][sparse_ldl]") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 6 + 6 * (trial % 5), m = 4 * n / 3;
    const Triplets t = ipopt_kkt(n, m, rng);
    const Eigen::MatrixXd k = t.dense();
    const Eigen::VectorXd b = Eigen::VectorXd::Random(t.n);
    const Ma27Run run = factor_and_solve(t, b);
    INFO("trial " << trial << ", n " << n << ", m " << m);
    REQUIRE(run.flag == 0);
    CHECK(run.negative_pivots == m);
    CHECK(run.negative_pivots == negative_eigenvalues(k));
    CHECK(backward_error(k, run.x, b) < kBackwardErrorTol);
  }
}

TEST_CASE("Sparse LDL: equality saddle points (no diagonal on the multipliers)", "[mpc][sparse_ldl]") {
  // [H J^T; J 0]: a multiplier eliminated first would be a zero pivot, so the
  // order must wait for one of its variables.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 12, m = 5;
  Triplets t;
  t.n = n + m;
  for (int i = 0; i < n; ++i) t.add(i, i, 2.0 + u(rng));
  for (int i = 0; i + 1 < n; ++i) t.add(i + 1, i, 0.3 * u(rng));
  for (int k = 0; k < m; ++k) {
    t.add(n + k, 2 * k, 1.0);
    t.add(n + k, 2 * k + 1, -1.0 + 0.2 * u(rng));
  }
  const Eigen::MatrixXd k = t.dense();
  const Eigen::VectorXd b = Eigen::VectorXd::Random(t.n);
  const Ma27Run run = factor_and_solve(t, b);
  REQUIRE(run.flag == 0);
  CHECK(run.negative_pivots == m);
  const Eigen::VectorXd exact = k.fullPivLu().solve(b);
  CHECK((run.x - exact).norm() < kSolutionTol * exact.norm());

  const std::vector<int> order0 = t.elimination_order();
  std::vector<int> position(t.n);
  for (int p = 0; p < t.n; ++p) position[order0[p]] = p;
  for (int c = 0; c < m; ++c) {
    INFO("constraint " << c);
    CHECK(position[n + c] > std::min(position[2 * c], position[2 * c + 1]));
  }
}

TEST_CASE("Sparse LDL: the elimination order reduces fill", "[mpc][sparse_ldl]") {
  // Arrow matrix: the hub first fills everything, the hub last fills nothing.
  const int n = 40;
  Triplets t;
  t.n = n;
  for (int i = 0; i < n; ++i) t.add(i, i, 4.0);
  for (int i = 1; i < n; ++i) t.add(i, 0, 1.0);
  const std::vector<int> order = t.elimination_order();
  CHECK(order.back() == 0);
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < n; ++i) CHECK(sorted[i] == i);
  // Needed reals: 2 nz values + D + work + L; L has n - 1 entries with the hub last.
  const Ma27Run run = factor_and_solve(t, Eigen::VectorXd::Ones(n));
  CHECK(run.reals_needed == 2 * static_cast<int>(t.val.size()) + 2 * n + (n - 1));
  const Eigen::VectorXd exact = t.dense().fullPivLu().solve(Eigen::VectorXd::Ones(n));  // indefinite: 4 - sqrt(39) < 0
  CHECK((run.x - exact).norm() < kSolutionTol * exact.norm());
}

TEST_CASE("Sparse LDL: indefinite diagonal pivots give the inertia", "[mpc][sparse_ldl]") {
  Triplets t;
  t.n = 4;
  t.add(0, 0, -1.0);
  t.add(1, 1, 2.0);
  t.add(2, 2, -3.0);
  t.add(3, 3, 5.0);
  t.add(1, 0, 0.5);
  t.add(3, 2, 0.25);
  const Eigen::VectorXd b = Eigen::Vector4d(1.0, -2.0, 3.0, 0.5);
  const Ma27Run run = factor_and_solve(t, b);
  REQUIRE(run.flag == 0);
  CHECK(run.negative_pivots == negative_eigenvalues(t.dense()));
  CHECK(run.negative_pivots == 2);
  CHECK((run.x - t.dense().fullPivLu().solve(b)).norm() < kSolutionTol);
}

TEST_CASE("Sparse LDL: a dense indefinite block keeps its inertia", "[mpc][sparse_ldl]") {
  // A full symmetric matrix goes through the dense trailing-block path whole.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 24;
  Triplets t;
  t.n = n;
  for (int j = 0; j < n; ++j) {
    t.add(j, j, (j % 3 == 0 ? -1.0 : 1.0) * (n + 4.0 * u(rng)));  // dominant, mixed signs
    for (int i = j + 1; i < n; ++i) t.add(i, j, u(rng));
  }
  const Eigen::MatrixXd k = t.dense();
  const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
  const Ma27Run run = factor_and_solve(t, b);
  REQUIRE(run.flag == 0);
  CHECK(run.negative_pivots == negative_eigenvalues(k));
  CHECK(run.negative_pivots == n / 3);
  CHECK(backward_error(k, run.x, b) < kBackwardErrorTol);
}

TEST_CASE("Sparse LDL: singular matrices are reported as rank deficient", "[mpc][sparse_ldl]") {
  SECTION("a zero row") {
    Triplets t;
    t.n = 3;
    t.add(0, 0, 1.0);
    t.add(1, 1, 0.0);
    t.add(2, 2, 1.0);
    t.add(2, 0, 0.5);
    CHECK(factor_and_solve(t, Eigen::Vector3d::Ones()).flag == 3);
  }
  SECTION("a rank-one block: the second pivot cancels") {
    Triplets t;
    t.n = 2;
    t.add(0, 0, 1.0);
    t.add(1, 1, 1.0);
    t.add(1, 0, 1.0);
    const Ma27Run run = factor_and_solve(t, Eigen::Vector2d::Ones());
    CHECK(run.flag == 3);
    CHECK(run.info2 == 1);  // rank found before the failing pivot
  }
}

TEST_CASE("Sparse LDL: bad indices and short work arrays are reported", "[mpc][sparse_ldl]") {
  Triplets t;
  t.n = 3;
  t.add(0, 0, 2.0);
  t.add(1, 1, 2.0);
  t.add(2, 2, 2.0);
  t.add(1, 0, 1.0);
  SECTION("index out of range") {
    Triplets bad = t;
    bad.irn.back() = 4;
    const Ma27Run run = factor_and_solve(bad, Eigen::Vector3d::Ones());
    CHECK(run.flag == 1);
    CHECK(run.info2 == 4);  // the offending entry, 1-based
  }
  SECTION("real work array too small: the needed size is returned") {
    const Ma27Run run = factor_and_solve(t, Eigen::Vector3d::Ones(), 6, 0);
    CHECK(run.flag == -4);
    CHECK(run.info2 > 6);
  }
  SECTION("integer work array too small") {
    const Ma27Run run = factor_and_solve(t, Eigen::Vector3d::Ones(), 0, 5);
    CHECK(run.flag == -3);
    CHECK(run.info2 > 5);
  }
}
