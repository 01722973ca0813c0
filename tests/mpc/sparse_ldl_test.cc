// The sparse LDL^T behind Ipopt's "ma27": solutions, inertia, ordering and
// error reports, called the way Ipopt's Ma27TSolverInterface calls it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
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

TEST_CASE("Sparse LDL: duplicates are summed in the order they are given, in the dense block too", "[mpc][sparse_ldl]") {
  // Each H entry gets three more terms whose floating-point sum depends on the
  // order: (x + 1e16) + 1 - 1e16 loses or rounds the 1, which any other order
  // keeps. The factorisation must be of the matrix summed term by term in the
  // triplets' order (Triplets::dense), what the logs' bits rest on; a sum in
  // another order factorises a matrix that differs by about 1 in those
  // entries, and its backward error against this one is about 1e-2.
  std::mt19937 rng(11);
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 12 + 6 * trial, m = 4 * n / 3;
    Triplets t = ipopt_kkt(n, m, rng);
    for (int j = 0; j < n; j += 3) {
      for (int i = j; i < n; i += 5) {
        t.add(i, j, 1e16);
        t.add(i, j, 1.0);
        t.add(i, j, -1e16);
      }
    }
    const Eigen::MatrixXd k = t.dense();
    const Eigen::VectorXd b = Eigen::VectorXd::Random(t.n);
    const Ma27Run run = factor_and_solve(t, b);
    INFO("trial " << trial << ", n " << n);
    REQUIRE(run.flag == 0);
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
  // Needed reals: Ipopt's nz values + D + work + L; L has n - 1 entries with the hub last.
  const Ma27Run run = factor_and_solve(t, Eigen::VectorXd::Ones(n));
  CHECK(run.reals_needed == static_cast<int>(t.val.size()) + 2 * n + (n - 1));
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

namespace {

// A dense block as the solver hands it to its kernel: column-major, lower
// triangle set, the upper triangle filled with a value the kernel must not read.
struct DenseBlock {
  int m = 0;
  std::vector<double> s;
  explicit DenseBlock(const Eigen::MatrixXd& k) : m(static_cast<int>(k.rows())), s(m * m, kUnread) {
    for (int j = 0; j < m; ++j) {
      for (int i = j; i < m; ++i) s[i + j * m] = k(i, j);
    }
  }
  static constexpr double kUnread = std::numeric_limits<double>::quiet_NaN();
};

struct DenseFactor {
  int pivots = 0;
  std::vector<double> s, d;
};

DenseFactor dense_factor(sparse_ldl::DenseKernel kernel, const Eigen::MatrixXd& k,
                         const std::vector<double>& magnitude = {}) {
  DenseBlock block(k);
  DenseFactor f;
  f.d.assign(block.m, 0.0);
  std::vector<double> mag = magnitude.empty() ? std::vector<double>(block.m, 0.0) : magnitude;
  std::vector<double> work(sparse_ldl::dense_ldl_work_size(block.m));
  f.pivots = sparse_ldl::dense_ldl(kernel, block.m, block.s.data(), f.d.data(), mag.data(), work.data());
  f.s = block.s;
  return f;
}

// Textbook LDL^T in long double, the reference.
void reference_ldl(const Eigen::MatrixXd& k, Eigen::MatrixXd& l, Eigen::VectorXd& d) {
  const int m = static_cast<int>(k.rows());
  std::vector<long double> a(m * m), dd(m);
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < m; ++i) a[i + j * m] = k(i, j);
  }
  for (int j = 0; j < m; ++j) {
    long double dj = a[j + j * m];
    for (int p = 0; p < j; ++p) dj -= a[j + p * m] * a[j + p * m] * dd[p];
    dd[j] = dj;
    for (int i = j + 1; i < m; ++i) {
      long double t = a[i + j * m];
      for (int p = 0; p < j; ++p) t -= a[i + p * m] * a[j + p * m] * dd[p];
      a[i + j * m] = t / dj;
    }
  }
  l = Eigen::MatrixXd::Identity(m, m);
  d.resize(m);
  for (int j = 0; j < m; ++j) {
    d[j] = static_cast<double>(dd[j]);
    for (int i = j + 1; i < m; ++i) l(i, j) = static_cast<double>(a[i + j * m]);
  }
}

// Quasi-definite [A B; B^T -C] (A, C positive definite, the KKT shape after
// the slacks) or, with `indefinite`, a dominant diagonal of mixed signs.
Eigen::MatrixXd random_block(int m, bool indefinite, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::MatrixXd r = Eigen::MatrixXd::NullaryExpr(m, m, [&] { return u(rng); });
  if (indefinite) {
    Eigen::MatrixXd k = 0.5 * (r + r.transpose());
    for (int i = 0; i < m; ++i) k(i, i) = (i % 3 == 1 ? -1.0 : 1.0) * (m + 2.0 * u(rng));
    return k;
  }
  const int p = (2 * m + 2) / 3;
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(m, m);
  const Eigen::MatrixXd ra = r.topLeftCorner(p, p);
  k.topLeftCorner(p, p) = ra * ra.transpose() + Eigen::MatrixXd::Identity(p, p);
  if (m > p) {
    const Eigen::MatrixXd rc = r.bottomRightCorner(m - p, m - p);
    k.bottomRightCorner(m - p, m - p) = -(rc * rc.transpose() + Eigen::MatrixXd::Identity(m - p, m - p));
    k.topRightCorner(p, m - p) = r.topRightCorner(p, m - p);
    k.bottomLeftCorner(m - p, p) = k.topRightCorner(p, m - p).transpose();
  }
  return k;
}

// Orders around every panel (4) and tile (8 and 4 rows) remainder, and the MPC's ~72.
const std::vector<int> kDenseOrders = {1, 2, 3, 4, 5, 7, 8, 9, 12, 13, 16, 17, 31, 33, 47, 64, 72, 73, 75, 97};

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// The lower triangle of a factor (L and the diagonal slots), for comparison:
// the upper one is never written.
std::vector<double> lower(const DenseFactor& f, int m) {
  std::vector<double> out;
  for (int j = 0; j < m; ++j) {
    for (int i = j; i < m; ++i) out.push_back(f.s[i + j * m]);
  }
  return out;
}

}  // namespace

TEST_CASE("Dense LDL: the AVX2 and baseline kernels give bit-identical L and D", "[mpc][sparse_ldl]") {
  using sparse_ldl::DenseKernel;
  REQUIRE(sparse_ldl::dense_kernel_supported(DenseKernel::kBaseline));
  if (!sparse_ldl::dense_kernel_supported(DenseKernel::kAvx2)) {
    WARN("this CPU has no AVX2: only the baseline kernel runs here");
    CHECK(sparse_ldl::dense_kernel_in_use() == DenseKernel::kBaseline);
    return;
  }
  CHECK(sparse_ldl::dense_kernel_in_use() == DenseKernel::kAvx2);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> log_mag(-3.0, 3.0);
  for (const int m : kDenseOrders) {
    for (const bool indefinite : {false, true}) {
      const Eigen::MatrixXd k = random_block(m, indefinite, rng);
      std::vector<double> magnitude(m);
      for (double& x : magnitude) x = std::pow(10.0, log_mag(rng));
      const DenseFactor base = dense_factor(DenseKernel::kBaseline, k, magnitude);
      const DenseFactor avx2 = dense_factor(DenseKernel::kAvx2, k, magnitude);
      INFO("order " << m << (indefinite ? ", indefinite" : ", quasi-definite"));
      REQUIRE(base.pivots == m);
      CHECK(avx2.pivots == base.pivots);
      CHECK(same_bits(base.d, avx2.d));
      CHECK(same_bits(lower(base, m), lower(avx2, m)));
    }
  }
}

TEST_CASE("Dense LDL: L and D match a reference LDL^T on quasi-definite and indefinite blocks", "[mpc][sparse_ldl]") {
  // These blocks have condition numbers below 1e4 and no pivot growth beyond
  // the order, so L and D agree with a long-double LDL^T to this relative
  // error (a few hundred roundings of 1.1e-16, times the growth).
  constexpr double kFactorTol = 1e-11;
  std::mt19937 rng(29);
  for (const int m : kDenseOrders) {
    for (const bool indefinite : {false, true}) {
      const Eigen::MatrixXd k = random_block(m, indefinite, rng);
      Eigen::MatrixXd l_ref;
      Eigen::VectorXd d_ref;
      reference_ldl(k, l_ref, d_ref);
      const DenseFactor f = dense_factor(sparse_ldl::dense_kernel_in_use(), k);
      INFO("order " << m << (indefinite ? ", indefinite" : ", quasi-definite"));
      REQUIRE(f.pivots == m);
      double l_err = 0.0, d_err = 0.0;
      for (int j = 0; j < m; ++j) {
        d_err = std::max(d_err, std::abs(f.d[j] - d_ref[j]) / std::abs(d_ref[j]));
        for (int i = j + 1; i < m; ++i) l_err = std::max(l_err, std::abs(f.s[i + j * m] - l_ref(i, j)));
      }
      CHECK(l_err < kFactorTol * std::max(1.0, l_ref.cwiseAbs().maxCoeff()));
      CHECK(d_err < kFactorTol);
      const int negative = static_cast<int>(std::count_if(f.d.begin(), f.d.end(), [](double x) { return x < 0.0; }));
      CHECK(negative == negative_eigenvalues(k));
      for (int j = 0; j < m; ++j) {
        for (int i = 0; i < j; ++i) CHECK(std::isnan(f.s[i + j * m]));  // the upper triangle untouched
      }
    }
  }
}

TEST_CASE("Dense LDL: a cancelled pivot is reported at its index by every kernel", "[mpc][sparse_ldl]") {
  using sparse_ldl::DenseKernel;
  std::vector<DenseKernel> kernels = {DenseKernel::kBaseline};
  if (sparse_ldl::dense_kernel_supported(DenseKernel::kAvx2)) kernels.push_back(DenseKernel::kAvx2);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> entry(-3, 3);
  SECTION("rank r: pivot r is all rounding") {
    const int m = 20, rank = 13;
    const Eigen::MatrixXd b = Eigen::MatrixXd::NullaryExpr(m, rank, [&] { return double(entry(rng)); });
    const Eigen::MatrixXd k = b * b.transpose();  // integers: exact
    for (const DenseKernel kernel : kernels) CHECK(dense_factor(kernel, k).pivots == rank);
  }
  SECTION("a pivot below 1e-14 of the terms the sparse columns reduced it by") {
    const int m = 12, small = 9;
    Eigen::MatrixXd k = Eigen::MatrixXd::Identity(m, m);
    k(small, small) = 1e-3;
    std::vector<double> magnitude(m, 1.0);
    magnitude[small] = 5e10;  // 1e-3 > 1e-14 * 5e10: kept
    for (const DenseKernel kernel : kernels) CHECK(dense_factor(kernel, k, magnitude).pivots == m);
    magnitude[small] = 2e11;  // 1e-3 <= 1e-14 * 2e11: cancelled
    for (const DenseKernel kernel : kernels) CHECK(dense_factor(kernel, k, magnitude).pivots == small);
  }
  SECTION("through ma27bd: a rank-deficient full matrix is IFLAG 3 with its rank") {
    const int m = 16, rank = 11;
    const Eigen::MatrixXd b = Eigen::MatrixXd::NullaryExpr(m, rank, [&] { return double(entry(rng)); });
    const Eigen::MatrixXd k = b * b.transpose();
    Triplets t;
    t.n = m;
    for (int j = 0; j < m; ++j) {
      for (int i = j; i < m; ++i) t.add(i, j, k(i, j));
    }
    const Ma27Run run = factor_and_solve(t, Eigen::VectorXd::Ones(m));
    CHECK(run.flag == 3);
    CHECK(run.info2 == rank);
  }
}
