#include "controllers/mpc/sparse_ldl.h"

#include "controllers/mpc/cpu_affinity.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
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

// Columns the dense kernel factorises together (its panel width).
constexpr int kPanel = 4;

// Integer work array IW: a header, then the arrays ma27bd fills for ma27cd.
struct IntLayout {
  static constexpr int kHeader = 4;  // n, nz, nnz(L), order of the dense block
  int n, nz, nnz_l;
  int order() const { return kHeader; }            // n: order[new] = old
  int l_ptr() const { return order() + n; }        // n+1
  int l_count() const { return l_ptr() + n + 1; }  // n
  int flag() const { return l_count() + n; }       // n
  int pattern() const { return flag() + n; }       // n
  int l_idx() const { return pattern() + n; }      // nnz(L)
  int size() const { return l_idx() + nnz_l; }
};

// Real work array A: Ipopt's values first (read in CSC order through
// Analysis::source, the dense block's through Analysis::block_source), then ours.
struct RealLayout {
  int n, nz, nnz_l, n_dense;  // n_dense: order of the dense trailing block
  int diag() const { return nz; }                          // n: D
  int work() const { return diag() + n; }                  // n
  int l_val() const { return work() + n; }                 // nnz(L)
  int dense() const { return l_val() + nnz_l; }            // n_dense^2, column-major
  int dense_work() const { return dense() + n_dense * n_dense; }  // n_dense magnitudes, then the kernel's
  int size() const { return dense_work() + n_dense + kPanel * n_dense; }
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

// Everything that depends on the pattern alone (1-based triplets, either
// triangle, duplicates allowed).
struct Analysis {
  int n = 0, nz = 0;
  std::vector<int> irn, icn;          // the pattern itself: the memo's key
  std::vector<int> order;             // order[new] = old
  std::vector<int> col_ptr, row_idx;  // the permuted upper triangle (row <= column), CSC
  std::vector<int> source;            // source[p]: the triplet at position p of that CSC
  std::vector<int> dense_rows;        // dense_rows[k]: where column k's rows from dense_begin on start
  // The triplets inside the dense block, by ascending triplet: each one's
  // position in the column-major block (its lower triangle) and in Ipopt's values.
  std::vector<int> block_dest, block_source;
  std::vector<int> l_ptr, parent;     // column starts of L, elimination tree
  int dense_begin = 0;                // first column of the dense trailing block
  double ops = 0.0;                   // MA27's operation estimate: sum of squared column counts
  int nnz_l() const { return l_ptr[n]; }
  int n_dense() const { return n - dense_begin; }
};

Analysis analyse(int n, int nz, const int* irn, const int* icn) {
  Analysis a;
  a.n = n;
  a.nz = nz;
  a.irn.assign(irn, irn + nz);
  a.icn.assign(icn, icn + nz);
  std::vector<int> rows(nz), cols(nz);
  for (int k = 0; k < nz; ++k) {
    rows[k] = irn[k] - 1;
    cols[k] = icn[k] - 1;
  }
  a.order = elimination_order(n, rows, cols);
  std::vector<int> new_of_old(n);
  for (int k = 0; k < n; ++k) new_of_old[a.order[k]] = k;

  // Permuted upper CSC by a counting sort; duplicates keep their own slots
  // and are summed by the factorisation.
  a.col_ptr.assign(n + 1, 0);
  for (int k = 0; k < nz; ++k) ++a.col_ptr[std::max(new_of_old[rows[k]], new_of_old[cols[k]]) + 1];
  for (int j = 0; j < n; ++j) a.col_ptr[j + 1] += a.col_ptr[j];
  std::vector<int> cursor(a.col_ptr.begin(), a.col_ptr.end() - 1);
  a.row_idx.resize(nz);
  a.source.resize(nz);
  for (int k = 0; k < nz; ++k) {
    const int i = new_of_old[rows[k]], j = new_of_old[cols[k]];
    const int p = cursor[std::max(i, j)]++;
    a.row_idx[p] = std::min(i, j);
    a.source[p] = k;
  }

  // Elimination tree and column counts of L (T. A. Davis's LDL, symbolic part).
  a.parent.assign(n, -1);
  std::vector<int> flag(n), l_count(n, 0);
  for (int k = 0; k < n; ++k) {
    flag[k] = k;
    for (int p = a.col_ptr[k]; p < a.col_ptr[k + 1]; ++p) {
      for (int i = a.row_idx[p]; i < k && flag[i] != k; i = a.parent[i]) {
        if (a.parent[i] == -1) a.parent[i] = k;
        ++l_count[i];
        flag[i] = k;
      }
    }
  }
  a.l_ptr.assign(n + 1, 0);
  for (int k = 0; k < n; ++k) a.l_ptr[k + 1] = a.l_ptr[k] + l_count[k];
  a.dense_begin = dense_block_begin(n, l_count.data());
  // Each column's rows in the dense block go last (a stable partition: the
  // other rows, and each row's duplicates, keep their order), so that the
  // factorisation's pass over a column stops before them: they are gathered
  // into the block beforehand (block_dest, block_source below).
  a.dense_rows.resize(n);
  std::vector<std::pair<int, int>> entries;
  for (int k = 0; k < n; ++k) {
    entries.clear();
    for (int p = a.col_ptr[k]; p < a.col_ptr[k + 1]; ++p) entries.emplace_back(a.row_idx[p], a.source[p]);
    const auto split = std::stable_partition(entries.begin(), entries.end(),
                                             [&](const std::pair<int, int>& e) { return e.first < a.dense_begin; });
    a.dense_rows[k] = a.col_ptr[k] + static_cast<int>(split - entries.begin());
    for (std::size_t e = 0; e < entries.size(); ++e) {
      a.row_idx[a.col_ptr[k] + e] = entries[e].first;
      a.source[a.col_ptr[k] + e] = entries[e].second;
    }
  }
  // The block's triplets, gathered straight into it by numeric(); by ascending
  // triplet, so that duplicates are summed in the order they come (as the
  // CSC order sums them).
  const int m = a.n_dense();
  std::vector<std::pair<int, int>> block;  // (triplet, position)
  for (int k = a.dense_begin; k < n; ++k) {
    for (int p = a.dense_rows[k]; p < a.col_ptr[k + 1]; ++p)
      block.emplace_back(a.source[p], (k - a.dense_begin) + (a.row_idx[p] - a.dense_begin) * m);
  }
  std::sort(block.begin(), block.end());
  a.block_source.resize(block.size());
  a.block_dest.resize(block.size());
  for (std::size_t q = 0; q < block.size(); ++q) {
    a.block_source[q] = block[q].first;
    a.block_dest[q] = block[q].second;
  }
  for (int k = 0; k < n; ++k) a.ops += std::pow(static_cast<double>(l_count[k]), 2);
  return a;
}

// Ipopt redoes the analysis at every (Re)OptimizeTNLP and factorises the same
// pattern several times a solve, while a gait cycles through a handful of KKT
// patterns: the analysis, a pure function of the pattern, is remembered for
// the last few patterns (per thread, so without locks).
struct Memo {
  std::vector<Analysis> entries;
  std::size_t next_slot = 0;
};
Memo& memo_of_this_thread() {
  thread_local Memo memo;
  return memo;
}

// The remembered analysis of this pattern, or null.
const Analysis* find_analysis(int n, int nz, const int* irn, const int* icn) {
  for (const Analysis& a : memo_of_this_thread().entries) {
    if (a.n == n && a.nz == nz && std::equal(a.irn.begin(), a.irn.end(), irn) &&
        std::equal(a.icn.begin(), a.icn.end(), icn))
      return &a;
  }
  return nullptr;
}

const Analysis& remembered_analysis(int n, int nz, const int* irn, const int* icn) {
  constexpr std::size_t kCapacity = 16;
  if (const Analysis* found = find_analysis(n, nz, irn, icn)) return *found;
  std::vector<Analysis>& memo = memo_of_this_thread().entries;
  std::size_t& next_slot = memo_of_this_thread().next_slot;
  if (memo.size() < kCapacity) {
    memo.push_back(analyse(n, nz, irn, icn));
    return memo.back();
  }
  Analysis& a = memo[next_slot];
  next_slot = (next_slot + 1) % kCapacity;
  a = analyse(n, nz, irn, icn);
  return a;
}

// The dense kernel below is one source compiled for two instruction sets.
// Everything it calls is inlined into each, so that each is compiled whole
// for its target; and each element of L and D is the same sequence of
// multiplies and subtractions (terms in ascending column order) whatever the
// vector width or tile shape, so the two give the same bits.
#define QUADSIM_DENSE_INLINE [[gnu::always_inline]] inline

// Doubles element by element, as wide as the target's registers: two in an
// SSE2 xmm, four in an AVX2 ymm.
using Vec2 = double __attribute__((vector_size(2 * sizeof(double))));
using Vec4 = double __attribute__((vector_size(4 * sizeof(double))));
template <class Vec>
constexpr int kLanes = sizeof(Vec) / sizeof(double);

// out(r, c) -= l(r, k) v(k, c) for k = 0 .. depth-1 in turn (r < kVecs
// vectors, c < kCols), in registers; l and out column-major (strides ldl,
// ldo), v by k with kPanel entries each.
template <class Vec, int kVecs, int kCols>
QUADSIM_DENSE_INLINE void update_tile(const double* l, int ldl, int depth, const double* v, double* out, int ldo) {
  constexpr int kW = kLanes<Vec>;
  Vec acc[kCols][kVecs];
  for (int c = 0; c < kCols; ++c) {
    for (int q = 0; q < kVecs; ++q) std::memcpy(&acc[c][q], out + c * ldo + kW * q, sizeof(Vec));
  }
  for (int k = 0; k < depth; ++k) {
    const double* lk = l + static_cast<std::ptrdiff_t>(k) * ldl;
    Vec lv[kVecs];
    for (int q = 0; q < kVecs; ++q) std::memcpy(&lv[q], lk + kW * q, sizeof(Vec));
    for (int c = 0; c < kCols; ++c) {
      const double vk = v[k * kPanel + c];
      for (int q = 0; q < kVecs; ++q) acc[c][q] -= lv[q] * vk;
    }
  }
  for (int c = 0; c < kCols; ++c) {
    for (int q = 0; q < kVecs; ++q) std::memcpy(out + c * ldo + kW * q, &acc[c][q], sizeof(Vec));
  }
}

// The same for the last rows, fewer than a vector, one at a time.
template <int kCols>
QUADSIM_DENSE_INLINE void update_row(const double* l, int ldl, int depth, const double* v, double* out, int ldo) {
  double acc[kCols];
  for (int c = 0; c < kCols; ++c) acc[c] = out[c * ldo];
  for (int k = 0; k < depth; ++k) {
    const double lk = l[static_cast<std::ptrdiff_t>(k) * ldl];
    for (int c = 0; c < kCols; ++c) acc[c] -= lk * v[k * kPanel + c];
  }
  for (int c = 0; c < kCols; ++c) out[c * ldo] = acc[c];
}

// update_tile over `rows` rows: tiles of kVecs vectors, then of one, then rows.
template <class Vec, int kVecs, int kCols>
QUADSIM_DENSE_INLINE void update_rows(const double* l, int ldl, int rows, int depth, const double* v, double* out,
                                      int ldo) {
  constexpr int kW = kLanes<Vec>;
  int r = 0;
  for (; r + kW * kVecs <= rows; r += kW * kVecs) update_tile<Vec, kVecs, kCols>(l + r, ldl, depth, v, out + r, ldo);
  if constexpr (kVecs > 1) {
    for (; r + kW <= rows; r += kW) update_tile<Vec, 1, kCols>(l + r, ldl, depth, v, out + r, ldo);
  }
  for (; r < rows; ++r) update_row<kCols>(l + r, ldl, depth, v, out + r, ldo);
}

template <class Vec, int kVecs>
QUADSIM_DENSE_INLINE void update_panel(int width, const double* l, int ldl, int rows, int depth, const double* v,
                                       double* out, int ldo) {
  static_assert(kPanel == 4);
  switch (width) {
    case 1: update_rows<Vec, kVecs, 1>(l, ldl, rows, depth, v, out, ldo); break;
    case 2: update_rows<Vec, kVecs, 2>(l, ldl, rows, depth, v, out, ldo); break;
    case 3: update_rows<Vec, kVecs, 3>(l, ldl, rows, depth, v, out, ldo); break;
    default: update_rows<Vec, kVecs, kPanel>(l, ldl, rows, depth, v, out, ldo); break;
  }
}

// Left-looking LDL^T by panels of kPanel columns (see dense_ldl in the
// header). A panel's columns are first reduced by all finished columns at
// once (update_tile, kVecs vectors of rows a tile), then by each other in
// turn. v(k, c) = v[k kPanel + c] = L(j0 + c, k) d_k; terms[c] sums
// |L(j0 + c, k) v(k, c)| over k, the size of what pivot j0 + c is reduced by.
template <class Vec, int kVecs>
QUADSIM_DENSE_INLINE int dense_ldl_body(int m, double* s, double* d, const double* magnitude, double* v) {
  constexpr int kW = kLanes<Vec>;
  static_assert(kPanel % kW == 0);
  const auto at = [m](int i, int j) { return i + static_cast<std::ptrdiff_t>(j) * m; };
  for (int j0 = 0; j0 < m; j0 += kPanel) {
    const int width = std::min(kPanel, m - j0);
    double terms[kPanel] = {0.0, 0.0, 0.0, 0.0};
    if (width == kPanel) {
      Vec sum[kPanel / kW] = {};
      for (int k = 0; k < j0; ++k) {
        for (int h = 0; h < kPanel / kW; ++h) {
          Vec l_row;
          std::memcpy(&l_row, s + at(j0 + kW * h, k), sizeof(Vec));
          const Vec v_row = l_row * d[k];
          std::memcpy(v + k * kPanel + kW * h, &v_row, sizeof(Vec));
          const Vec term = l_row * v_row;
          sum[h] += term < 0.0 ? -term : term;
        }
      }
      std::memcpy(terms, sum, sizeof(sum));
    } else {
      for (int k = 0; k < j0; ++k) {
        for (int c = 0; c < width; ++c) {
          const double l_jk = s[at(j0 + c, k)], v_kc = l_jk * d[k];
          v[k * kPanel + c] = v_kc;
          terms[c] += std::abs(l_jk * v_kc);
        }
      }
    }
    // The panel's diagonal triangle goes through a buffer with zeros above,
    // so that no tile reads the upper part of s.
    double triangle[kPanel * kPanel];
    for (int c = 0; c < width; ++c) {
      for (int r = 0; r < width; ++r) triangle[r + c * kPanel] = r >= c ? s[at(j0 + r, j0 + c)] : 0.0;
    }
    update_panel<Vec, kPanel / kW>(width, s + j0, m, width, j0, v, triangle, kPanel);
    for (int c = 0; c < width; ++c) {
      for (int r = c; r < width; ++r) s[at(j0 + r, j0 + c)] = triangle[r + c * kPanel];
    }
    const int below = j0 + width;
    update_panel<Vec, kVecs>(width, s + below, m, m - below, j0, v, s + at(below, j0), m);

    for (int c = 0; c < width; ++c) {
      const int j = j0 + c;
      double* col = s + at(0, j);
      double size = terms[c];
      for (int k = j0; k < j; ++k) size += std::abs(s[at(j, k)] * v[k * kPanel + c]);
      const double dj = col[j];
      if (is_cancellation(dj, magnitude[j] + size)) return j;
      d[j] = dj;
      for (int i = j + 1; i < m; ++i) col[i] /= dj;
      for (int c2 = c + 1; c2 < width; ++c2) {
        const int j2 = j0 + c2;
        const double v2 = col[j2] * dj;
        v[j * kPanel + c2] = v2;
        double* col2 = s + at(0, j2);
        for (int i = j2; i < m; ++i) col2[i] -= col[i] * v2;
      }
    }
  }
  return m;
}

int dense_ldl_baseline(int m, double* s, double* d, const double* magnitude, double* v) {
  return dense_ldl_body<Vec2, 2>(m, s, d, magnitude, v);  // 4 x 4 tiles: 8 of SSE2's 16 xmm registers
}

#if defined(__x86_64__)
[[gnu::target("avx2")]] int dense_ldl_avx2(int m, double* s, double* d, const double* magnitude, double* v) {
  return dense_ldl_body<Vec4, 2>(m, s, d, magnitude, v);  // 8 x 4 tiles: 8 of the 16 ymm registers
}
#endif

#undef QUADSIM_DENSE_INLINE

// Up-looking LDL^T, one row of L at a time (T. A. Davis's LDL), for the
// columns before dense_begin; the rows from dense_begin on only collect their
// Schur complement into the dense block, which dense_ldl factorises in place
// (ma27cd reads L's dense columns there; their slots in l_val stay unused).
// Returns the number of pivots computed; fewer than n means pivot k was
// (numerically) zero.
int numeric(const Analysis& a, const double* values, int* l_count, int* flag, int* pattern, int* l_idx,
            double* l_val, double* d, double* y, double* dense, double* dense_work) {
  const int n = a.n, dense_begin = a.dense_begin, m = a.n_dense();
  const int* col_ptr = a.col_ptr.data();
  const int* row_idx = a.row_idx.data();
  const int* l_ptr = a.l_ptr.data();
  const int* parent = a.parent.data();
  const int* source = a.source.data();
  const int* dense_rows = a.dense_rows.data();
  std::fill_n(y, n, 0.0);
  // The dense block's lower triangle (all that is read) takes its triplets
  // first: each entry of row k is then final but for the sparse columns'
  // terms, which row k's pass below subtracts in place.
  for (int c = 0; c < m; ++c) std::fill_n(dense + c + static_cast<std::ptrdiff_t>(c) * m, m - c, 0.0);
  const int* block_dest = a.block_dest.data();
  const int* block_source = a.block_source.data();
  for (std::size_t q = 0; q < a.block_dest.size(); ++q) dense[block_dest[q]] += values[block_source[q]];
  double* magnitude = dense_work;
  for (int k = 0; k < n; ++k) {
    int top = n;
    flag[k] = k;
    l_count[k] = 0;
    for (int p = col_ptr[k]; p < dense_rows[k]; ++p) {
      int i = row_idx[p];
      y[i] += values[source[p]];
      int len = 0;
      for (; i < dense_begin && flag[i] != k; i = parent[i]) {
        pattern[len++] = i;
        flag[i] = k;
      }
      while (len > 0) pattern[--top] = pattern[--len];
    }
    // Row k of the dense block (entry r at block_row[(r - dense_begin) m]).
    const int row = k - dense_begin;
    double* const block_row = k < dense_begin ? nullptr : dense + row;
    const auto at_column = [&](int r) { return static_cast<std::ptrdiff_t>(r - dense_begin) * m; };
    double dk = k < dense_begin ? y[k] : block_row[at_column(k)];
    double size = std::abs(dk);
    y[k] = 0.0;
    for (; top < n; ++top) {
      const int i = pattern[top];
      const double yi = y[i];
      y[i] = 0.0;
      const int end = l_ptr[i] + l_count[i];
      if (k < dense_begin) {
        for (int p = l_ptr[i]; p < end; ++p) y[l_idx[p]] -= l_val[p] * yi;
      } else {
        for (int p = l_ptr[i]; p < end; ++p) {
          const int r = l_idx[p];
          double& target = r < dense_begin ? y[r] : block_row[at_column(r)];
          target -= l_val[p] * yi;
        }
      }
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
    // Row k of the dense block is now its Schur complement after the sparse columns.
    dense[row + row * m] = dk;
    magnitude[row] = size;
  }
  if (m == 0) return n;
  // L's dense columns stay in the block, where ma27cd reads them.
  const int dense_pivots = dense_ldl(dense_kernel_in_use(), m, dense, d + dense_begin, magnitude, dense_work + m);
  return dense_pivots < m ? dense_begin + dense_pivots : n;
}

}  // namespace

bool dense_kernel_supported(DenseKernel kernel) {
#if defined(__x86_64__)
  static const bool avx2 = cpu_has_avx2();
  return kernel == DenseKernel::kBaseline || avx2;
#else
  return kernel == DenseKernel::kBaseline;
#endif
}

DenseKernel dense_kernel_in_use() {
  static const DenseKernel kernel =
      dense_kernel_supported(DenseKernel::kAvx2) ? DenseKernel::kAvx2 : DenseKernel::kBaseline;
  return kernel;
}

int dense_ldl_work_size(int m) { return kPanel * m; }

int dense_ldl(DenseKernel kernel, int m, double* s, double* d, const double* magnitude, double* work) {
#if defined(__x86_64__)
  if (kernel == DenseKernel::kAvx2) return dense_ldl_avx2(m, s, d, magnitude, work);
#endif
  return dense_ldl_baseline(m, s, d, magnitude, work);
}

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

void ma27id(int* icntl, double* cntl) {
  std::fill_n(icntl, 30, 0);
  std::fill_n(cntl, 5, 0.0);
}

void ma27ad(int* n, int* nz, const int* irn, const int* icn, int* /*iw*/, int* /*liw*/, int* ikeep, int* /*iw1*/,
            int* nsteps, int* /*iflag*/, int* /*icntl*/, double* /*cntl*/, int* info, double* ops) {
  std::fill_n(info, kInfoSize, 0);
  const int size = *n, count = *nz;
  // A remembered pattern was checked when it was first analysed.
  const bool checked = find_analysis(size, count, irn, icn) != nullptr;
  for (int k = 0; !checked && k < count; ++k) {
    if (irn[k] < 1 || irn[k] > size || icn[k] < 1 || icn[k] > size) {
      info[kInfoFlag] = kFlagBadIndex;
      info[kInfoError] = k + 1;
      return;
    }
  }
  const Analysis& a = remembered_analysis(size, count, irn, icn);
  std::copy(a.order.begin(), a.order.end(), ikeep);  // for the record: ma27bd looks the analysis up again
  info[kInfoRealsNeeded] = RealLayout{size, count, a.nnz_l(), a.n_dense()}.size();
  info[kInfoIntsNeeded] = IntLayout{size, count, a.nnz_l()}.size();
  *ops = a.ops;
  *nsteps = 1;
}

void ma27bd(int* n, int* nz, const int* irn, const int* icn, double* a_values, int* la, int* iw, int* liw,
            int* /*ikeep*/, int* /*nsteps*/, int* maxfrt, int* /*iw1*/, int* /*icntl*/, double* /*cntl*/, int* info) {
  std::fill_n(info, kInfoSize, 0);
  const int size = *n, count = *nz;
  const Analysis& a = remembered_analysis(size, count, irn, icn);
  const IntLayout ints{size, count, a.nnz_l()};
  const RealLayout reals{size, count, a.nnz_l(), a.n_dense()};
  if (*liw < ints.size()) {
    info[kInfoFlag] = kFlagIwTooSmall;
    info[kInfoError] = ints.size();
    return;
  }
  if (*la < reals.size()) {
    info[kInfoFlag] = kFlagATooSmall;
    info[kInfoError] = reals.size();
    return;
  }
  // What ma27cd needs goes into IW: the header, the order, L's column starts.
  iw[0] = size;
  iw[1] = count;
  iw[2] = a.nnz_l();
  iw[3] = a.n_dense();
  std::copy(a.order.begin(), a.order.end(), iw + ints.order());
  std::copy(a.l_ptr.begin(), a.l_ptr.end(), iw + ints.l_ptr());
  const int pivots = numeric(a, a_values, iw + ints.l_count(), iw + ints.flag(), iw + ints.pattern(),
                             iw + ints.l_idx(), a_values + reals.l_val(), a_values + reals.diag(),
                             a_values + reals.work(), a_values + reals.dense(), a_values + reals.dense_work());
  info[kInfoRealsUsed] = reals.size();
  info[kInfoIntsUsed] = ints.size();
  info[kInfoRealCompressions] = 0;
  info[kInfoIntCompressions] = 0;
  if (pivots < size) {
    info[kInfoFlag] = kFlagRankDeficient;
    info[kInfoError] = pivots;
    return;
  }
  const double* d = a_values + reals.diag();
  info[kInfoNegativePivots] = static_cast<int>(std::count_if(d, d + size, [](double v) { return v < 0.0; }));
  info[kInfoFlag] = kFlagOk;
  *maxfrt = size;  // Ipopt hands ma27cd a work vector of this length
}

// Compiled twice, for AVX2 and baseline x86-64, picked at load time: the
// loops over the dense block vectorise to twice the width, each entry's terms
// in the same order (the same bits; no FMA, -ffp-contract=off). Callgrind, A1
// `bench mpc`: 24 k instructions a back-solve before, 20 k after.
[[gnu::target_clones("avx2", "default")]] void ma27cd(int* n, double* a, int* /*la*/, int* iw, int* /*liw*/, double* w, int* /*maxfrt*/, double* rhs,
            int* /*iw1*/, int* /*nsteps*/, int* /*icntl*/, double* /*cntl*/) {
  const IntLayout ints{iw[0], iw[1], iw[2]};
  const RealLayout reals{iw[0], iw[1], iw[2], iw[3]};
  const int size = *n, m = iw[3], dense_begin = size - m;
  const int* order = iw + ints.order();
  const int* l_ptr = iw + ints.l_ptr();
  const int* l_idx = iw + ints.l_idx();
  const double* l_val = a + reals.l_val();
  const double* d = a + reals.diag();
  const double* block = a + reals.dense();
  double* w_dense = w + dense_begin;
  // Sparse columns whose rows are consecutive take the contiguous loops,
  // which the compiler vectorises; so do the dense block's columns.
  const auto consecutive = [&](int j) {
    const int begin = l_ptr[j], end = l_ptr[j + 1];
    return end > begin && l_idx[end - 1] - l_idx[begin] == end - 1 - begin;
  };
  for (int k = 0; k < size; ++k) w[k] = rhs[order[k]];
  for (int j = 0; j < dense_begin; ++j) {
    const int begin = l_ptr[j], end = l_ptr[j + 1];
    const double wj = w[j];
    if (consecutive(j)) {
      double* w_rows = w + l_idx[begin];
      for (int q = 0; q < end - begin; ++q) w_rows[q] -= l_val[begin + q] * wj;
    } else {
      for (int p = begin; p < end; ++p) w[l_idx[p]] -= l_val[p] * wj;
    }
  }
  // Forward through the dense block four columns at a time (the triangle of
  // the four first, then the rows below in one pass): each entry still
  // takes its terms in column order.
  const auto column = [&](int j) { return block + static_cast<std::ptrdiff_t>(j) * m; };
  int j = 0;
  for (; j + 4 <= m; j += 4) {
    for (int c = 0; c < 3; ++c) {
      for (int i = j + c + 1; i < j + 4; ++i) w_dense[i] -= column(j + c)[i] * w_dense[j + c];
    }
    const double *c0 = column(j), *c1 = column(j + 1), *c2 = column(j + 2), *c3 = column(j + 3);
    const double w0 = w_dense[j], w1 = w_dense[j + 1], w2 = w_dense[j + 2], w3 = w_dense[j + 3];
    for (int i = j + 4; i < m; ++i) w_dense[i] = (((w_dense[i] - c0[i] * w0) - c1[i] * w1) - c2[i] * w2) - c3[i] * w3;
  }
  for (; j < m; ++j) {
    const double wj = w_dense[j];
    for (int i = j + 1; i < m; ++i) w_dense[i] -= column(j)[i] * wj;
  }
  for (int j = 0; j < size; ++j) w[j] /= d[j];
  for (int j = m - 1; j >= 0; --j) {
    const double* column = block + static_cast<std::ptrdiff_t>(j) * m;
    // Four fixed partial sums: vectorised, and the same bits at any width.
    double part[4] = {0.0, 0.0, 0.0, 0.0};
    int i = j + 1;
    for (; i + 4 <= m; i += 4) {
      for (int q = 0; q < 4; ++q) part[q] += column[i + q] * w_dense[i + q];
    }
    double sum = (part[0] + part[1]) + (part[2] + part[3]);
    for (; i < m; ++i) sum += column[i] * w_dense[i];
    w_dense[j] -= sum;
  }
  for (int j = dense_begin - 1; j >= 0; --j) {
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
