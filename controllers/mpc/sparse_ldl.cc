#include "controllers/mpc/sparse_ldl.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <mutex>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>

#include <coin/HSLLoader.h>

namespace quadsim::mpc {
namespace sparse_ldl {
namespace {

// MA27's INFO slots (0-based) that Ipopt reads.
constexpr int kInfoFlag = 0;
constexpr int kInfoError = 1;
constexpr int kInfoRealsNeeded = 4;
constexpr int kInfoIntsNeeded = 5;
constexpr int kInfoRealsUsed = 8;
constexpr int kInfoIntsUsed = 9;
constexpr int kInfoRealCompressions = 11;
constexpr int kInfoIntCompressions = 12;
constexpr int kInfoNegativePivots = 14;
constexpr int kInfoSize = 20;

constexpr int kFlagOk = 0;
constexpr int kFlagBadIndex = 1;
constexpr int kFlagRankDeficient = 3;
constexpr int kFlagIwTooSmall = -3;
constexpr int kFlagATooSmall = -4;

// A pivot this small against the magnitude of the terms it was computed from
// is all rounding: report it as singular so that Ipopt regularises.
constexpr double kPivotCancellation = 1e-14;

// Integer work array IW: a header, then the arrays, in this order.
struct IntLayout {
  static constexpr int kHeader = 3;  // n, nz, nnz(L)
  int n, nz, nnz_l;
  int order() const { return kHeader; }               // n: order[new] = old
  int col_ptr() const { return order() + n; }         // n+1: permuted upper CSC
  int row_idx() const { return col_ptr() + n + 1; }   // nz
  int l_ptr() const { return row_idx() + nz; }        // n+1
  int parent() const { return l_ptr() + n + 1; }      // n: elimination tree
  int l_count() const { return parent() + n; }        // n
  int flag() const { return l_count() + n; }          // n
  int pattern() const { return flag() + n; }          // n
  int l_idx() const { return pattern() + n; }         // nnz(L)
  int size() const { return l_idx() + nnz_l; }
};

// Real work array A: Ipopt's values first, then ours.
struct RealLayout {
  int n, nz, nnz_l, n_dense;  // n_dense: order of the dense trailing block
  int values() const { return nz; }                        // nz: permuted upper CSC
  int diag() const { return 2 * nz; }                      // n: D
  int work() const { return diag() + n; }                  // n
  int l_val() const { return work() + n; }                 // nnz(L)
  int dense() const { return l_val() + nnz_l; }            // n_dense^2, column-major
  int dense_work() const { return dense() + n_dense * n_dense; }  // 2 n_dense
  int size() const { return dense_work() + 2 * n_dense; }
};

// Below this order the trailing dense block is left to the sparse loop.
constexpr int kMinDenseBlock = 8;

// First column of the trailing block whose L columns are full (every row
// below the diagonal), or n if that block is too small to pay off.
int dense_block_begin(int n, const int* l_count) {
  int begin = n;
  while (begin > 0 && l_count[begin - 1] == n - begin) --begin;
  return n - begin >= kMinDenseBlock ? begin : n;
}

bool is_cancellation(double pivot, double magnitude) {
  return !std::isfinite(pivot) || pivot == 0.0 || std::abs(pivot) <= kPivotCancellation * magnitude;
}

// The permuted matrix's upper triangle as CSC (row <= column in the new
// numbering), from 1-based triplets; values summed later, duplicates kept.
void build_upper_csc(int n, int nz, const int* irn, const int* icn, const int* new_of_old, int* col_ptr,
                     int* row_idx, int* cursor, const double* a_in, double* a_out) {
  std::fill_n(col_ptr, n + 1, 0);
  for (int k = 0; k < nz; ++k) {
    const int i = new_of_old[irn[k] - 1], j = new_of_old[icn[k] - 1];
    ++col_ptr[std::max(i, j) + 1];
  }
  for (int j = 0; j < n; ++j) col_ptr[j + 1] += col_ptr[j];
  std::copy_n(col_ptr, n, cursor);
  for (int k = 0; k < nz; ++k) {
    const int i = new_of_old[irn[k] - 1], j = new_of_old[icn[k] - 1];
    const int p = cursor[std::max(i, j)]++;
    row_idx[p] = std::min(i, j);
    if (a_out != nullptr) a_out[p] = a_in[k];
  }
}

// Elimination tree and column counts of L (T. A. Davis's LDL, symbolic part).
void symbolic(int n, const int* col_ptr, const int* row_idx, int* l_ptr, int* parent, int* l_count, int* flag) {
  for (int k = 0; k < n; ++k) {
    parent[k] = -1;
    flag[k] = k;
    l_count[k] = 0;
    for (int p = col_ptr[k]; p < col_ptr[k + 1]; ++p) {
      for (int i = row_idx[p]; i < k && flag[i] != k; i = parent[i]) {
        if (parent[i] == -1) parent[i] = k;
        ++l_count[i];
        flag[i] = k;
      }
    }
  }
  l_ptr[0] = 0;
  for (int k = 0; k < n; ++k) l_ptr[k + 1] = l_ptr[k] + l_count[k];
}

// Left-looking LDL^T of the dense trailing block s (order m, lower triangle,
// column-major; L overwrites the strict lower part) with 1x1 pivots in
// order. magnitude[j] carries the size of the terms pivot j was already
// reduced by. Returns the number of pivots computed.
int dense_ldl(int m, double* s_data, double* d, double* magnitude, double* v_data) {
  Eigen::Map<Eigen::MatrixXd> s(s_data, m, m);
  Eigen::Map<Eigen::VectorXd> v(v_data, m);
  for (int j = 0; j < m; ++j) {
    v.head(j) = s.row(j).head(j).transpose().cwiseProduct(Eigen::Map<const Eigen::VectorXd>(d, j));
    const double dj = s(j, j) - s.row(j).head(j).dot(v.head(j));
    const double size = magnitude[j] + s.row(j).head(j).cwiseAbs().dot(v.head(j).cwiseAbs());
    if (is_cancellation(dj, size)) return j;
    d[j] = dj;
    const int below = m - j - 1;
    if (below > 0) {
      s.col(j).tail(below).noalias() -= s.block(j + 1, 0, below, j) * v.head(j);
      s.col(j).tail(below) /= dj;
    }
  }
  return m;
}

// Up-looking LDL^T, one row of L at a time (T. A. Davis's LDL), for the
// columns before dense_begin; the rows from dense_begin on only collect their
// Schur complement into the dense block, which dense_ldl factorises and which
// is then copied into L's columns. Returns the number of pivots computed;
// fewer than n means pivot k was (numerically) zero.
int numeric(int n, int dense_begin, const int* col_ptr, const int* row_idx, const double* values, const int* l_ptr,
            const int* parent, int* l_count, int* flag, int* pattern, int* l_idx, double* l_val, double* d,
            double* y, double* dense, double* dense_work) {
  const int m = n - dense_begin;
  std::fill_n(y, n, 0.0);
  std::fill_n(dense, m * m, 0.0);
  double* magnitude = dense_work;
  for (int k = 0; k < n; ++k) {
    int top = n;
    flag[k] = k;
    l_count[k] = 0;
    for (int p = col_ptr[k]; p < col_ptr[k + 1]; ++p) {
      int i = row_idx[p];
      y[i] += values[p];
      int len = 0;
      for (; i < dense_begin && flag[i] != k; i = parent[i]) {
        pattern[len++] = i;
        flag[i] = k;
      }
      while (len > 0) pattern[--top] = pattern[--len];
    }
    double dk = y[k];
    double size = std::abs(dk);
    y[k] = 0.0;
    for (; top < n; ++top) {
      const int i = pattern[top];
      const double yi = y[i];
      y[i] = 0.0;
      const int end = l_ptr[i] + l_count[i];
      for (int p = l_ptr[i]; p < end; ++p) y[l_idx[p]] -= l_val[p] * yi;
      const double l_ki = yi / d[i];
      dk -= l_ki * yi;
      size += std::abs(l_ki * yi);
      l_idx[end] = k;
      l_val[end] = l_ki;
      ++l_count[i];
    }
    if (k < dense_begin) {
      d[k] = dk;
      if (is_cancellation(dk, size)) return k;
      continue;
    }
    // Row k of the dense block: its Schur complement after the sparse columns.
    const int row = k - dense_begin;
    dense[row + row * m] = dk;
    magnitude[row] = size;
    for (int r = dense_begin; r < k; ++r) {
      dense[row + (r - dense_begin) * m] = y[r];
      y[r] = 0.0;
    }
  }
  if (m == 0) return n;
  const int dense_pivots = dense_ldl(m, dense, d + dense_begin, magnitude, dense_work + m);
  if (dense_pivots < m) return dense_begin + dense_pivots;
  for (int j = 0; j < m; ++j) {
    const int column = dense_begin + j, base = l_ptr[column];
    for (int r = j + 1; r < m; ++r) {
      l_idx[base + r - j - 1] = dense_begin + r;
      l_val[base + r - j - 1] = dense[r + j * m];
    }
    l_count[column] = m - j - 1;
  }
  return n;
}

}  // namespace

std::vector<int> elimination_order(int n, const std::vector<int>& rows, const std::vector<int>& cols) {
  std::vector<bool> has_diag(n, false);
  std::vector<std::vector<int>> neighbours(n);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(2 * rows.size() + n);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const int i = rows[k], j = cols[k];
    if (i == j) {
      has_diag[i] = true;
      continue;
    }
    entries.emplace_back(i, j, 1.0);
    entries.emplace_back(j, i, 1.0);
    neighbours[i].push_back(j);
    neighbours[j].push_back(i);
  }
  // Eigen's AMD returns the identity for a pattern without diagonal entries.
  for (int i = 0; i < n; ++i) entries.emplace_back(i, i, 1.0);
  Eigen::SparseMatrix<double> pattern(n, n);
  pattern.setFromTriplets(entries.begin(), entries.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> amd;
  Eigen::AMDOrdering<int>()(pattern, amd);  // amd.indices()[new] = old

  std::vector<int> order;
  order.reserve(n);
  std::vector<bool> placed(n, false), waiting(n, false);
  std::vector<int> released;
  const auto place = [&](int v) {
    released.assign(1, v);
    while (!released.empty()) {
      const int u = released.back();
      released.pop_back();
      placed[u] = true;
      waiting[u] = false;
      order.push_back(u);
      for (int w : neighbours[u]) {
        if (waiting[w]) {
          waiting[w] = false;
          released.push_back(w);
        }
      }
    }
  };
  for (int k = 0; k < n; ++k) {
    const int v = amd.indices()[k];
    if (placed[v] || waiting[v]) continue;
    const bool ready = has_diag[v] || std::any_of(neighbours[v].begin(), neighbours[v].end(),
                                                  [&](int w) { return placed[w]; });
    if (ready) {
      place(v);
    } else {
      waiting[v] = true;
    }
  }
  for (int v = 0; v < n; ++v) {
    if (!placed[v]) place(v);  // isolated zero rows: singular anyway
  }
  return order;
}

namespace {

// Ipopt redoes the analysis at every (Re)OptimizeTNLP, although a gait
// cycles through a handful of KKT patterns; the AMD order is a pure function
// of the pattern, so the last few are remembered (per thread, so no locks).
const std::vector<int>& cached_elimination_order(int n, std::vector<int> rows, std::vector<int> cols) {
  struct Entry {
    int n;
    std::vector<int> rows, cols, order;
  };
  constexpr std::size_t kCapacity = 16;
  thread_local std::vector<Entry> cache;
  thread_local std::size_t next_slot = 0;
  for (const Entry& e : cache) {
    if (e.n == n && e.rows == rows && e.cols == cols) return e.order;
  }
  Entry entry{n, std::move(rows), std::move(cols), {}};
  entry.order = elimination_order(n, entry.rows, entry.cols);
  if (cache.size() < kCapacity) {
    cache.push_back(std::move(entry));
    return cache.back().order;
  }
  Entry& slot = cache[next_slot];
  next_slot = (next_slot + 1) % kCapacity;
  slot = std::move(entry);
  return slot.order;
}

}  // namespace

void ma27id(int* icntl, double* cntl) {
  std::fill_n(icntl, 30, 0);
  std::fill_n(cntl, 5, 0.0);
}

void ma27ad(int* n, int* nz, const int* irn, const int* icn, int* /*iw*/, int* /*liw*/, int* ikeep, int* /*iw1*/,
            int* nsteps, int* /*iflag*/, int* /*icntl*/, double* /*cntl*/, int* info, double* ops) {
  std::fill_n(info, kInfoSize, 0);
  const int size = *n, count = *nz;
  std::vector<int> rows(count), cols(count);
  for (int k = 0; k < count; ++k) {
    if (irn[k] < 1 || irn[k] > size || icn[k] < 1 || icn[k] > size) {
      info[kInfoFlag] = kFlagBadIndex;
      info[kInfoError] = k + 1;
      return;
    }
    rows[k] = irn[k] - 1;
    cols[k] = icn[k] - 1;
  }
  const std::vector<int>& order = cached_elimination_order(size, std::move(rows), std::move(cols));
  int* new_of_old = ikeep + size;
  for (int k = 0; k < size; ++k) {
    ikeep[k] = order[k];
    new_of_old[order[k]] = k;
  }
  std::vector<int> col_ptr(size + 1), row_idx(count), l_ptr(size + 1), parent(size), l_count(size), flag(size);
  build_upper_csc(size, count, irn, icn, new_of_old, col_ptr.data(), row_idx.data(), flag.data(), nullptr, nullptr);
  symbolic(size, col_ptr.data(), row_idx.data(), l_ptr.data(), parent.data(), l_count.data(), flag.data());
  const int nnz_l = l_ptr[size];
  const int n_dense = size - dense_block_begin(size, l_count.data());
  info[kInfoRealsNeeded] = RealLayout{size, count, nnz_l, n_dense}.size();
  info[kInfoIntsNeeded] = IntLayout{size, count, nnz_l}.size();
  double flops = 0.0;
  for (int k = 0; k < size; ++k) flops += static_cast<double>(l_count[k]) * l_count[k];
  *ops = flops;
  *nsteps = 1;
}

void ma27bd(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw, int* liw, int* ikeep,
            int* /*nsteps*/, int* maxfrt, int* /*iw1*/, int* /*icntl*/, double* /*cntl*/, int* info) {
  std::fill_n(info, kInfoSize, 0);
  const int size = *n, count = *nz;
  const int* new_of_old = ikeep + size;
  // Everything before L's entries first; nnz(L) is known after the symbolic step.
  IntLayout ints{size, count, 0};
  RealLayout reals{size, count, 0, 0};
  if (*liw < ints.size() || *la < reals.size()) {
    info[kInfoFlag] = *liw < ints.size() ? kFlagIwTooSmall : kFlagATooSmall;
    info[kInfoError] = *liw < ints.size() ? ints.size() : reals.size();
    return;
  }
  build_upper_csc(size, count, irn, icn, new_of_old, iw + ints.col_ptr(), iw + ints.row_idx(), iw + ints.flag(), a,
                  a + reals.values());
  symbolic(size, iw + ints.col_ptr(), iw + ints.row_idx(), iw + ints.l_ptr(), iw + ints.parent(), iw + ints.l_count(),
           iw + ints.flag());
  ints.nnz_l = reals.nnz_l = iw[ints.l_ptr() + size];
  const int dense_begin = dense_block_begin(size, iw + ints.l_count());
  reals.n_dense = size - dense_begin;
  if (*liw < ints.size() || *la < reals.size()) {
    info[kInfoFlag] = *liw < ints.size() ? kFlagIwTooSmall : kFlagATooSmall;
    info[kInfoError] = *liw < ints.size() ? ints.size() : reals.size();
    return;
  }
  iw[0] = size;
  iw[1] = count;
  iw[2] = ints.nnz_l;
  std::copy_n(ikeep, size, iw + ints.order());
  const int pivots = numeric(size, dense_begin, iw + ints.col_ptr(), iw + ints.row_idx(), a + reals.values(),
                             iw + ints.l_ptr(), iw + ints.parent(), iw + ints.l_count(), iw + ints.flag(),
                             iw + ints.pattern(), iw + ints.l_idx(), a + reals.l_val(), a + reals.diag(),
                             a + reals.work(), a + reals.dense(), a + reals.dense_work());
  info[kInfoRealsUsed] = reals.size();
  info[kInfoIntsUsed] = ints.size();
  info[kInfoRealCompressions] = 0;
  info[kInfoIntCompressions] = 0;
  if (pivots < size) {
    info[kInfoFlag] = kFlagRankDeficient;
    info[kInfoError] = pivots;
    return;
  }
  const double* d = a + reals.diag();
  info[kInfoNegativePivots] = static_cast<int>(std::count_if(d, d + size, [](double v) { return v < 0.0; }));
  info[kInfoFlag] = kFlagOk;
  *maxfrt = size;  // Ipopt hands ma27cd a work vector of this length
}

void ma27cd(int* n, double* a, int* /*la*/, int* iw, int* /*liw*/, double* w, int* /*maxfrt*/, double* rhs,
            int* /*iw1*/, int* /*nsteps*/, int* /*icntl*/, double* /*cntl*/) {
  const IntLayout ints{iw[0], iw[1], iw[2]};
  const RealLayout reals{iw[0], iw[1], iw[2], 0};
  const int size = *n;
  const int* order = iw + ints.order();
  const int* l_ptr = iw + ints.l_ptr();
  const int* l_idx = iw + ints.l_idx();
  const double* l_val = a + reals.l_val();
  const double* d = a + reals.diag();
  // Columns whose rows are consecutive (the dense block) take the contiguous
  // loops, which the compiler vectorises.
  const auto consecutive = [&](int j) {
    const int begin = l_ptr[j], end = l_ptr[j + 1];
    return end > begin && l_idx[end - 1] - l_idx[begin] == end - 1 - begin;
  };
  for (int k = 0; k < size; ++k) w[k] = rhs[order[k]];
  for (int j = 0; j < size; ++j) {
    const int begin = l_ptr[j], end = l_ptr[j + 1];
    const double wj = w[j];
    if (consecutive(j)) {
      double* w_rows = w + l_idx[begin];
      for (int q = 0; q < end - begin; ++q) w_rows[q] -= l_val[begin + q] * wj;
    } else {
      for (int p = begin; p < end; ++p) w[l_idx[p]] -= l_val[p] * wj;
    }
  }
  for (int j = 0; j < size; ++j) w[j] /= d[j];
  for (int j = size - 1; j >= 0; --j) {
    const int begin = l_ptr[j], end = l_ptr[j + 1];
    double sum = 0.0;
    if (consecutive(j)) {
      const double* w_rows = w + l_idx[begin];
      for (int q = 0; q < end - begin; ++q) sum += l_val[begin + q] * w_rows[q];
    } else {
      for (int p = begin; p < end; ++p) sum += l_val[p] * w[l_idx[p]];
    }
    w[j] -= sum;
  }
  for (int k = 0; k < size; ++k) rhs[order[k]] = w[k];
}

}  // namespace sparse_ldl

namespace {
extern "C" {
void quadsim_ma27ad(int* n, int* nz, const int* irn, const int* icn, int* iw, int* liw, int* ikeep, int* iw1,
                    int* nsteps, int* iflag, int* icntl, double* cntl, int* info, double* ops) {
  sparse_ldl::ma27ad(n, nz, irn, icn, iw, liw, ikeep, iw1, nsteps, iflag, icntl, cntl, info, ops);
}
void quadsim_ma27bd(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw, int* liw,
                    int* ikeep, int* nsteps, int* maxfrt, int* iw1, int* icntl, double* cntl, int* info) {
  sparse_ldl::ma27bd(n, nz, irn, icn, a, la, iw, liw, ikeep, nsteps, maxfrt, iw1, icntl, cntl, info);
}
void quadsim_ma27cd(int* n, double* a, int* la, int* iw, int* liw, double* w, int* maxfrt, double* rhs, int* iw1,
                    int* nsteps, int* icntl, double* cntl) {
  sparse_ldl::ma27cd(n, a, la, iw, liw, w, maxfrt, rhs, iw1, nsteps, icntl, cntl);
}
void quadsim_ma27id(int* icntl, double* cntl) { sparse_ldl::ma27id(icntl, cntl); }
}
}  // namespace

void register_sparse_ldl_with_ipopt() {
  static std::once_flag once;
  std::call_once(once, [] { LSL_setMA27(&quadsim_ma27ad, &quadsim_ma27bd, &quadsim_ma27cd, &quadsim_ma27id); });
}

}  // namespace quadsim::mpc
