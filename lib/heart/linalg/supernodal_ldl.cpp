#include "heart/linalg/supernodal_ldl.h"

#include <cholmod.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <type_traits>

#include "heart/core/error.h"
#include "heart/core/parallel.h"
#include "heart/linalg/blas.h"
#include "heart/linalg/half_precision.h"

namespace heart {

namespace {
constexpr int kIncrement = 1;
// A pivot smaller than this share of its column's diagonal in M is a breakdown: with no
// pivoting, dividing by it would amplify round-off without bound.
template <class T>
constexpr double kBreakdown = 1e-13;
template <>
constexpr double kBreakdown<float> = 1e-6;
// Columns of a supernode factorised together before the BLAS 3 update of the others.
constexpr int kPanel = 64;
// Columns of the later ones updated by one matrix product after a panel.
constexpr int kTrailing = 128;
// Groups of subtrees run side by side, fixed whatever the thread count (which only decides
// how many run at once), so that the solves' sums are grouped alike: two, for two cores.
constexpr int kGroups = 2;
// A top supernode whose descendants' updates take more multiply-adds than this splits them between
// two threads (below it, starting the threads costs more than it saves).
constexpr double kSplitUpdateWork = 4e6;

// The BLAS 3 kernels of the factorisation, by precision.
void gemm(const char* ta, const char* tb, int m, int n, int k, double alpha, const double* A,
          int lda, const double* B, int ldb, double beta, double* C, int ldc) {
  dgemm_(ta, tb, &m, &n, &k, &alpha, A, &lda, B, &ldb, &beta, C, &ldc);
}
void gemm(const char* ta, const char* tb, int m, int n, int k, float alpha, const float* A, int lda,
          const float* B, int ldb, float beta, float* C, int ldc) {
  sgemm_(ta, tb, &m, &n, &k, &alpha, A, &lda, B, &ldb, &beta, C, &ldc);
}
// B = B L^-T, L lower triangular n x n.
void trsm_right_lower_transposed(int m, int n, const double* L, int ldl, double* B, int ldb) {
  const double one = 1;
  dtrsm_("R", "L", "T", "N", &m, &n, &one, L, &ldl, B, &ldb);
}
void trsm_right_lower_transposed(int m, int n, const float* L, int ldl, float* B, int ldb) {
  const float one = 1;
  strsm_("R", "L", "T", "N", &m, &n, &one, L, &ldl, B, &ldb);
}

// The kernels of the solves, by precision. In single precision (the factors that precondition
// CG, the beat's) Eigen's, not the BLAS's: a solve makes two small calls per supernode, and
// OpenBLAS's level-2 routines take a buffer from its allocator under one global mutex on every
// call, on which the two threads of a solve queued (futex waits, 15% of the 20k beat's CPU
// time in them and their system calls; the solve reads each entry of the factor once, so it
// runs at the memory's speed either way). In double precision (precise directions at the
// round-off floor, few solves) the BLAS's: the cantilever test's 10 nm vibration, whose
// Newton iterations end within a few ulps of that floor, stalls with Eigen's kernels.
void trsv(bool transposed, int n, const double* L, int ld, double* x) {
  dtrsv_("L", transposed ? "T" : "N", "N", &n, L, &ld, x, &kIncrement);
}
void gemv(int m, int n, const double* A, int ld, const double* x, double* y) {
  const double one = 1, zero = 0;
  dgemv_("N", &m, &n, &one, A, &ld, x, &kIncrement, &zero, y, &kIncrement);
}
void gemv_transposed(int m, int n, double alpha, const double* A, int ld, const double* x,
                     double* y) {
  const double one = 1;
  dgemv_("T", &m, &n, &alpha, A, &ld, x, &kIncrement, &one, y, &kIncrement);
}
using FloatMatrixMap = Eigen::Map<const Eigen::MatrixXf, 0, Eigen::OuterStride<>>;
using FloatVectorMap = Eigen::Map<Eigen::VectorXf>;
// x = L^-1 x or L^-T x, L lower triangular n x n.
void trsv(bool transposed, int n, const float* L, int ld, float* x) {
  const FloatMatrixMap A(L, n, n, Eigen::OuterStride<>(ld));
  FloatVectorMap v(x, n);
  if (transposed)
    A.transpose().triangularView<Eigen::Upper>().solveInPlace(v);
  else
    A.triangularView<Eigen::Lower>().solveInPlace(v);
}
// y = A x (A m x n); y += alpha A' x.
void gemv(int m, int n, const float* A, int ld, const float* x, float* y) {
  FloatVectorMap(y, m).noalias() =
      FloatMatrixMap(A, m, n, Eigen::OuterStride<>(ld)) * FloatVectorMap(const_cast<float*>(x), n);
}
void gemv_transposed(int m, int n, float alpha, const float* A, int ld, const float* x, float* y) {
  FloatVectorMap(y, n).noalias() += alpha *
                                    FloatMatrixMap(A, m, n, Eigen::OuterStride<>(ld)).transpose() *
                                    FloatVectorMap(const_cast<float*>(x), m);
}

// One supernode's part of the solves, whatever the factor's storage: column k1 on, nscol
// columns, `below` rows under the diagonal block, stored from `offset`. Forward: y = L11^-1 y,
// t = L21 y; backward: y = L11^-T (y - L21' t).
template <class T>
void block_forward(const std::vector<T>& v, long offset, int, int nscol, int below, T* y, T* t) {
  const T* L = v.data() + offset;
  trsv(false, nscol, L, nscol + below, y);
  if (below > 0) gemv(below, nscol, L + nscol, nscol + below, y, t);
}
template <class T>
void block_backward(const std::vector<T>& v, long offset, int, int nscol, int below, const T* t,
                    T* y) {
  const T* L = v.data() + offset;
  if (below > 0) gemv_transposed(below, nscol, T(-1), L + nscol, nscol + below, t, y);
  trsv(true, nscol, L, nscol + below, y);
}
void block_forward(const half::Blocks& v, long offset, int k1, int nscol, int below, float* y,
                   float* t) {
  half::forward(nscol, below, v.values.data() + offset, v.scale.data() + k1, y, t);
}
void block_backward(const half::Blocks& v, long offset, int k1, int nscol, int below,
                    const float* t, float* y) {
  half::backward(nscol, below, v.values.data() + offset, v.scale.data() + k1, t, y);
}

}  // namespace

template <>
std::vector<double>& SupernodalLDL::values_in<double>() {
  return values_;
}
template <>
std::vector<float>& SupernodalLDL::values_in<float>() {
  return single_;
}

void SupernodalLDL::analyze(const Eigen::SparseMatrix<double>& M) {
  if (M.rows() != M.cols() || M.rows() == 0 || !M.isCompressed())
    fail_runtime("SupernodalLDL: a square compressed matrix is needed");
  Eigen::SparseMatrix<double> upper = M.triangularView<Eigen::Upper>();
  upper.makeCompressed();
  cholmod_common c;
  cholmod_start(&c);
  c.print = 0;
  c.supernodal = CHOLMOD_SUPERNODAL;
  cholmod_sparse view{};
  view.nrow = view.ncol = static_cast<size_t>(upper.rows());
  view.nzmax = static_cast<size_t>(upper.nonZeros());
  view.p = upper.outerIndexPtr();
  view.i = upper.innerIndexPtr();
  view.x = upper.valuePtr();
  view.stype = 1;
  view.itype = CHOLMOD_INT;
  view.xtype = CHOLMOD_PATTERN;
  view.dtype = CHOLMOD_DOUBLE;
  view.sorted = 1;
  view.packed = 1;
  cholmod_factor* L = cholmod_analyze(&view, &c);
  if (!L || !L->is_super) {
    if (L) cholmod_free_factor(&L, &c);
    cholmod_finish(&c);
    fail_runtime("SupernodalLDL: CHOLMOD's supernodal analysis failed");
  }
  n_ = static_cast<int>(M.rows());
  nsuper_ = static_cast<int>(L->nsuper);
  const int* Perm = static_cast<const int*>(L->Perm);
  const int* Super = static_cast<const int*>(L->super);
  const int* Pi = static_cast<const int*>(L->pi);
  const int* Px = static_cast<const int*>(L->px);
  const int* S = static_cast<const int*>(L->s);
  perm_.assign(Perm, Perm + n_);
  super_.assign(Super, Super + nsuper_ + 1);
  row_ptr_.assign(Pi, Pi + nsuper_ + 1);
  value_ptr_.assign(Px, Px + nsuper_ + 1);
  rows_.assign(S, S + row_ptr_.back());
  value_count_ = static_cast<long>(L->xsize);
  lnz_ = c.lnz;
  flops_ = c.fl;
  cholmod_free_factor(&L, &c);
  cholmod_finish(&c);

  supernode_of_.resize(n_);
  for (int s = 0; s < nsuper_; ++s)
    for (int k = super_[s]; k < super_[s + 1]; ++k) supernode_of_[k] = s;
  inverse_.resize(n_);
  for (int k = 0; k < n_; ++k) inverse_[perm_[k]] = k;

  // Where each value of M lands in the supernodal blocks: column min(k_i, k_j), row max.
  // The kept entries are gathered per supernode (as (row, column) of L), placed with a map from
  // row to position in the block, and handed back in the same visiting order.
  std::vector<std::vector<std::pair<int, int>>> by_supernode(nsuper_);
  for (int j = 0; j < n_; ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(M, j); it; ++it) {
      const int ki = inverse_[it.row()], kj = inverse_[j];
      if (ki >= kj) by_supernode[supernode_of_[kj]].push_back({ki, kj});
    }
  std::vector<int> map(n_, -1);
  std::vector<std::vector<long>> place(nsuper_);
  for (int s = 0; s < nsuper_; ++s) {
    const int nsrow = row_ptr_[s + 1] - row_ptr_[s];
    for (int p = row_ptr_[s]; p < row_ptr_[s + 1]; ++p) map[rows_[p]] = p - row_ptr_[s];
    place[s].reserve(by_supernode[s].size());
    for (const auto& [row, col] : by_supernode[s]) {
      if (map[row] < 0) fail_runtime("SupernodalLDL: an entry outside the symbolic factor");
      place[s].push_back(value_ptr_[s] + static_cast<long>(col - super_[s]) * nsrow + map[row]);
    }
    for (int p = row_ptr_[s]; p < row_ptr_[s + 1]; ++p) map[rows_[p]] = -1;
    std::vector<std::pair<int, int>>().swap(by_supernode[s]);
  }
  destination_.assign(static_cast<size_t>(M.nonZeros()), -1);
  std::vector<size_t> cursor(nsuper_, 0);
  diagonal_.assign(n_, -1);
  for (int j = 0; j < n_; ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(M, j); it; ++it) {
      const long e = &it.value() - M.valuePtr();
      const int ki = inverse_[it.row()], kj = inverse_[j];
      if (ki < kj) continue;
      const int s = supernode_of_[kj];
      destination_[e] = place[s][cursor[s]++];
      if (ki == kj) diagonal_[j] = destination_[e];
    }
  for (int j = 0; j < n_; ++j)
    if (diagonal_[j] < 0)
      fail_runtime("SupernodalLDL: the matrix has no diagonal entry in row {}", j);
  sign_.assign(n_, 1.0);
  scale_.assign(n_, 0.0);
  schedule();
}

// Subtrees of the supernodal elimination tree in kGroups groups, for threads: split the heaviest
// subtree into its children (its own supernode joins the sequential top) until the subtrees share
// out evenly, by largest first, over the groups, or the top would take more than 60% of
// the work (its large supernodes run well on parallel BLAS: on the 80k beat mesh the split
// cut a factorisation from 0.88 to 0.76 s). Work per supernode: its update and
// factorisation flops, about nscol nsrow^2.
void SupernodalLDL::schedule() {
  subtrees_.assign(kGroups, {});
  in_subtree_.assign(nsuper_, -1);
  std::vector<int> parent(nsuper_, -1), first(nsuper_);
  std::vector<std::vector<int>> children(nsuper_);
  std::vector<double> work(nsuper_);
  double total = 0;
  for (int s = 0; s < nsuper_; ++s) {
    const double ncol = super_[s + 1] - super_[s], nrow = row_ptr_[s + 1] - row_ptr_[s];
    work[s] = ncol * nrow * nrow;
    first[s] = s;
  }
  for (int s = 0; s < nsuper_; ++s) {
    const int ncol = super_[s + 1] - super_[s];
    if (row_ptr_[s + 1] - row_ptr_[s] > ncol) {
      parent[s] = supernode_of_[rows_[row_ptr_[s] + ncol]];
      children[parent[s]].push_back(s);
    }
  }
  std::vector<double> subtree(work);
  for (int s = 0; s < nsuper_; ++s)  // postordered: children before parents
    if (parent[s] >= 0) {
      subtree[parent[s]] += subtree[s];
      first[parent[s]] = std::min(first[parent[s]], first[s]);
    }
  std::vector<int> candidates;
  for (int s = 0; s < nsuper_; ++s)
    if (parent[s] < 0) candidates.push_back(s), total += subtree[s];
  if (total == 0) return;
  // Largest first onto the least loaded thread; the imbalance of that assignment.
  auto assign = [&](std::vector<std::vector<int>>* out) {
    std::vector<int> order = candidates;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return subtree[a] > subtree[b]; });
    std::vector<double> load(kGroups, 0.0);
    for (int c : order) {
      const int t = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
      load[t] += subtree[c];
      if (out) (*out)[t].push_back(c);
    }
    double sum = 0;
    for (double l : load) sum += l;
    return *std::max_element(load.begin(), load.end()) / (sum / kGroups);
  };
  double top = 0;
  for (int split = 0; split < 256 && assign(nullptr) > 1.05; ++split) {
    const auto heaviest = std::max_element(candidates.begin(), candidates.end(),
                                           [&](int a, int b) { return subtree[a] < subtree[b]; });
    const int h = *heaviest;
    if (children[h].empty() || top + work[h] > 0.6 * total) break;
    top += work[h];
    candidates.erase(heaviest);
    candidates.insert(candidates.end(), children[h].begin(), children[h].end());
  }
  std::vector<std::vector<int>> roots(kGroups);
  assign(&roots);
  for (int t = 0; t < kGroups; ++t) {
    std::sort(roots[t].begin(), roots[t].end());
    for (int r : roots[t]) {
      subtrees_[t].push_back({first[r], r});
      for (int s = first[r]; s <= r; ++s) in_subtree_[s] = t;
    }
  }
}

// Supernode s's columns c1 .. c2 less every descendant d's update, in the order listed (the
// sums, and so the factor, do not depend on the thread count or timing): C = L_d(q1:, :) S_d
// L_d(q1:q2, :)', rows q1 .. q2 of d those in c1 .. c2, from position_[d] on.
template <class T>
void SupernodalLDL::update_columns(int s, int c1, int c2, const std::vector<int>& descendants,
                                   const std::vector<int>& map, Workspace<T>& w) {
  const int k1 = super_[s];
  const int nsrow = row_ptr_[s + 1] - row_ptr_[s];
  std::vector<T>& values = values_in<T>();
  T* Ls = values.data() + value_ptr_[s];
  for (const int d : descendants) {
    const int ndcol = super_[d + 1] - super_[d];
    const int ndrow = row_ptr_[d + 1] - row_ptr_[d];
    const int* drows = rows_.data() + row_ptr_[d];
    int q1 = position_[d];
    while (q1 < ndrow && drows[q1] < c1) ++q1;
    int q2 = q1;
    while (q2 < ndrow && drows[q2] < c2) ++q2;
    const int m = ndrow - q1, n = q2 - q1;  // update rows, and columns
    if (n == 0) continue;
    const T* Ld = values.data() + value_ptr_[d];
    w.scaled.resize(static_cast<size_t>(n) * ndcol);
    for (int c = 0; c < ndcol; ++c) {
      const T sg = static_cast<T>(sign_[super_[d] + c]);
      for (int i = 0; i < n; ++i)
        w.scaled[i + static_cast<size_t>(c) * n] = sg * Ld[q1 + i + static_cast<size_t>(c) * ndrow];
    }
    w.update.resize(static_cast<size_t>(m) * n);
    gemm("N", "T", m, n, ndcol, T(1), Ld + q1, ndrow, w.scaled.data(), n, T(0), w.update.data(), m);
    for (int j = 0; j < n; ++j) {
      T* column = Ls + static_cast<size_t>(drows[q1 + j] - k1) * nsrow;
      const T* u = w.update.data() + static_cast<size_t>(j) * m;
      for (int i = j; i < m; ++i) column[map[drows[q1 + i]]] -= u[i];
    }
  }
}

// Supernode s: the updates of every earlier supernode d with rows in its columns (listed in
// head_[s]; position_[d] is where d's next rows start), then its own factorisation, then s
// listed for the supernode its next rows fall in. link(d, target) lists d for target.
template <class T, class Link>
void SupernodalLDL::left_looking(int s, Workspace<T>& w, Result& result, const Link& link,
                                 Workspace<T>* second) {
  const int k1 = super_[s], k2 = super_[s + 1];
  const int nsrow = row_ptr_[s + 1] - row_ptr_[s], nscol = k2 - k1;
  for (int p = row_ptr_[s]; p < row_ptr_[s + 1]; ++p) w.map[rows_[p]] = p - row_ptr_[s];
  // In increasing order, whatever order the threads listed them in.
  w.descendants.clear();
  for (int d = head_[s]; d >= 0; d = next_[d]) w.descendants.push_back(d);
  std::sort(w.descendants.begin(), w.descendants.end());
  // A top supernode with enough update work splits it by column halves between two threads on
  // one BLAS thread each (most updates are too small for a parallel BLAS to gain on): the
  // split depends on the structure only, so the factor does not depend on the thread count.
  double work = 0;
  if (second && nscol >= 2)
    for (const int d : w.descendants) {
      const int ndrow = row_ptr_[d + 1] - row_ptr_[d];
      work += static_cast<double>(ndrow - position_[d]) * (super_[d + 1] - super_[d]);
    }
  if (work * nscol > kSplitUpdateWork) {
    const int km = k1 + nscol / 2;
    set_blas_threads(1);
    parallel_for(
        2,
        [&](std::size_t begin, std::size_t end) {
          for (std::size_t h = begin; h < end; ++h)
            update_columns(s, h == 0 ? k1 : km, h == 0 ? km : k2, w.descendants, w.map,
                           h == 0 ? w : *second);
        },
        1);
    set_blas_threads(thread_count());
  } else {
    update_columns(s, k1, k2, w.descendants, w.map, w);
  }
  for (const int d : w.descendants) {
    const int ndrow = row_ptr_[d + 1] - row_ptr_[d];
    const int* drows = rows_.data() + row_ptr_[d];
    int p2 = position_[d];
    while (p2 < ndrow && drows[p2] < k2) ++p2;
    position_[d] = p2;
    if (p2 < ndrow) link(d, supernode_of_[drows[p2]]);
  }
  for (int p = row_ptr_[s]; p < row_ptr_[s + 1]; ++p) w.map[rows_[p]] = -1;
  factor_supernode(s, w, result);
  if (nsrow > nscol) {
    position_[s] = nscol;
    link(s, supernode_of_[rows_[row_ptr_[s] + nscol]]);
  }
}

SupernodalLDL::Result SupernodalLDL::factorize(const Eigen::SparseMatrix<double>& M, double shift,
                                               int shifted, bool single) {
  if (!analyzed() || M.nonZeros() != static_cast<long>(destination_.size()) || M.rows() != n_)
    analyze(M);
  if (!M.isCompressed()) fail_runtime("SupernodalLDL: a compressed matrix is needed");
  single_factor_ = single;
  half_.clear();
  Result result;
  if (single) {
    std::vector<double>().swap(values_);
    result = factorize_in<float>(M, shift, shifted);
  } else {
    // The single-precision copy waits for a solve: a shift search rejects most of its trials.
    single_.clear();
    result = factorize_in<double>(M, shift, shifted);
  }
  factored_ = !result.breakdown;
  return result;
}

template <class T>
SupernodalLDL::Result SupernodalLDL::factorize_in(const Eigen::SparseMatrix<double>& M,
                                                  double shift, int shifted) {
  std::vector<T>& values = values_in<T>();
  values.assign(static_cast<size_t>(value_count_), T(0));
  const double* x = M.valuePtr();
  for (size_t e = 0; e < destination_.size(); ++e)
    if (destination_[e] >= 0) values[destination_[e]] += static_cast<T>(x[e]);
  for (int j = 0; j < n_; ++j) {
    const double d = values[diagonal_[j]] + (j < shifted ? shift : 0.0);
    values[diagonal_[j]] = static_cast<T>(d);
    scale_[inverse_[j]] = std::abs(d);
  }
  head_.assign(nsuper_, -1);
  next_.assign(nsuper_, -1);
  position_.assign(nsuper_, 0);
  auto link = [this](int d, int target) {
    next_[d] = head_[target];
    head_[target] = d;
  };

  // The subtrees on their threads, one BLAS thread each. A supernode in a subtree only lists
  // its descendants, all in the subtree, except for the top's supernodes, whose lists the
  // threads share under a lock.
  const int groups = static_cast<int>(subtrees_.size());
  std::vector<Result> results(std::max(groups, 1));
  std::mutex top_lists;
  set_blas_threads(1);
  parallel_for(
      groups,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t t = begin; t < end; ++t) {
          Workspace<T> w;
          w.map.assign(n_, -1);
          for (const auto& [lo, hi] : subtrees_[t])
            for (int s = lo; s <= hi && !results[t].breakdown; ++s)
              left_looking(s, w, results[t], [&](int d, int target) {
                if (in_subtree_[target] == static_cast<int>(t)) return link(d, target);
                const std::lock_guard<std::mutex> lock(top_lists);
                link(d, target);
              });
        }
      },
      1);
  Result result;
  for (const Result& r : results) result.breakdown = result.breakdown || r.breakdown;
  // The top, on one thread with parallel BLAS.
  {
    const ParallelBlas blas;
    Workspace<T> w, second;
    w.map.assign(n_, -1);
    for (int s = 0; s < nsuper_ && !result.breakdown; ++s)
      if (in_subtree_[s] < 0) left_looking(s, w, result, link, &second);
  }
  for (int k = 0; k < n_ && !result.breakdown; ++k)
    if (sign_[k] < 0) ++result.negative_pivots;
  return result;
}

// The supernode's own columns, right-looking by panels: each panel's diagonal block
// unblocked, the rows below by a triangular solve, the later columns by one matrix product.
template <class T>
void SupernodalLDL::factor_supernode(int s, Workspace<T>& w, Result& result) {
  const int k1 = super_[s], nscol = super_[s + 1] - k1;
  const int ld = row_ptr_[s + 1] - row_ptr_[s];
  T* L = values_in<T>().data() + value_ptr_[s];
  auto at = [&](int i, int j) -> T& { return L[i + static_cast<size_t>(j) * ld]; };
  std::vector<T>& scaled = w.scaled;
  for (int jb = 0; jb < nscol; jb += kPanel) {
    const int b = std::min(kPanel, nscol - jb);
    for (int j = jb; j < jb + b; ++j) {
      const T d = at(j, j);
      if (!(std::abs(d) > kBreakdown<T> * scale_[k1 + j])) {
        result.breakdown = true;
        return;
      }
      const T sg = d > 0 ? 1 : -1, l = std::sqrt(std::abs(d));
      sign_[k1 + j] = sg;
      at(j, j) = l;
      for (int i = j + 1; i < jb + b; ++i) at(i, j) /= sg * l;
      for (int k = j + 1; k < jb + b; ++k) {
        const T f = sg * at(k, j);
        for (int i = k; i < jb + b; ++i) at(i, k) -= at(i, j) * f;
      }
    }
    const int below = ld - (jb + b);
    if (below == 0) continue;
    // L21 = M21 L11^-T S.
    trsm_right_lower_transposed(below, b, &at(jb, jb), ld, &at(jb + b, jb), ld);
    for (int j = jb; j < jb + b; ++j)
      if (sign_[k1 + j] < 0)
        for (int i = jb + b; i < ld; ++i) at(i, j) = -at(i, j);
    const int later = nscol - (jb + b);
    if (later == 0) continue;
    // The later columns: M(jb+b:, jb+b:nscol) -= L(jb+b:, panel) S L(jb+b:nscol, panel)'.
    scaled.resize(static_cast<size_t>(later) * b);
    for (int c = 0; c < b; ++c) {
      const T sg = static_cast<T>(sign_[k1 + jb + c]);
      for (int i = 0; i < later; ++i)
        scaled[i + static_cast<size_t>(c) * later] = sg * at(jb + b + i, jb + c);
    }
    // By blocks of columns, each from its diagonal down: the whole rectangle would also update
    // the diagonal block's upper triangle, which is not stored, twice the flops of a square
    // supernode.
    for (int c = 0; c < later; c += kTrailing) {
      const int width = std::min(kTrailing, later - c), rows = below - c;
      gemm("N", "T", rows, width, b, T(-1), &at(jb + b + c, jb), ld, scaled.data() + c, later, T(1),
           &at(jb + b + c, jb + b + c), ld);
    }
  }
}

Eigen::VectorXd SupernodalLDL::solve(const Eigen::VectorXd& b) const {
  if (single_factor_) return solve_single(b);
  return solve_with(values_, b);
}

Eigen::VectorXd SupernodalLDL::solve_single(const Eigen::VectorXd& b) const {
  if (!factored_) fail_runtime("SupernodalLDL: no factor to solve with");
  if (half_.empty() && half_solves()) make_half();
  if (!half_.empty()) return solve_with(half_, b);
  if (single_.empty()) single_.assign(values_.begin(), values_.end());
  return solve_with(single_, b);
}

void SupernodalLDL::make_half() const {
  half_.values.resize(static_cast<size_t>(value_count_));
  half_.scale.resize(static_cast<size_t>(n_));
  std::vector<float> block;
  for (int s = 0; s < nsuper_; ++s) {
    const int rows = row_ptr_[s + 1] - row_ptr_[s], cols = super_[s + 1] - super_[s];
    const long at = value_ptr_[s], count = static_cast<long>(rows) * cols;
    const float* L = single_.data() + at;
    if (!single_factor_) {  // a double factor: this block rounded to single first
      block.assign(values_.begin() + at, values_.begin() + at + count);
      L = block.data();
    }
    half::compress(rows, cols, L, half_.values.data() + at, half_.scale.data() + super_[s]);
  }
  // The single-precision values are not read again until the next factorisation.
  if (single_factor_) std::vector<float>().swap(single_);
}

// The subtrees' supernodes by group on threads, the top's alone. Forward: a subtree's
// updates of its own rows go in place, those of the top's rows into its group's accumulator,
// added after in group order; backward: the top first, then the subtrees. The sums are grouped
// the same way whatever the thread count, so the solution does not depend on it.
template <class Store>
Eigen::VectorXd SupernodalLDL::solve_with(const Store& values, const Eigen::VectorXd& b) const {
  using T = typename Store::value_type;
  if (b.size() != n_) fail_runtime("SupernodalLDL: a right-hand side of the wrong size");
  std::vector<T> y(n_);
  for (int k = 0; k < n_; ++k) y[k] = static_cast<T>(b[perm_[k]]);
  const int groups = static_cast<int>(subtrees_.size());
  std::vector<std::vector<T>> outside(groups);
  auto forward = [&](int s, std::vector<T>& t, T* elsewhere, int group) {
    const int k1 = super_[s], nscol = super_[s + 1] - k1;
    const int below = row_ptr_[s + 1] - row_ptr_[s] - nscol;
    t.resize(below);
    block_forward(values, value_ptr_[s], k1, nscol, below, y.data() + k1, t.data());
    if (below == 0) return;
    const int* r = rows_.data() + row_ptr_[s] + nscol;
    for (int i = 0; i < below; ++i) {
      if (elsewhere && in_subtree_[supernode_of_[r[i]]] != group)
        elsewhere[r[i]] += t[i];
      else
        y[r[i]] -= t[i];
    }
  };
  auto backward = [&](int s, std::vector<T>& t) {
    const int k1 = super_[s], nscol = super_[s + 1] - k1;
    const int below = row_ptr_[s + 1] - row_ptr_[s] - nscol;
    const int* r = rows_.data() + row_ptr_[s] + nscol;
    t.resize(below);
    for (int i = 0; i < below; ++i) t[i] = y[r[i]];
    block_backward(values, value_ptr_[s], k1, nscol, below, t.data(), y.data() + k1);
  };
  // L y = P b.
  parallel_for(
      groups,
      [&](std::size_t begin, std::size_t end) {
        std::vector<T> t;
        for (std::size_t g = begin; g < end; ++g) {
          outside[g].assign(n_, T(0));
          for (const auto& [lo, hi] : subtrees_[g])
            for (int s = lo; s <= hi; ++s) forward(s, t, outside[g].data(), static_cast<int>(g));
        }
      },
      1);
  std::vector<T> t;
  for (int s = 0; s < nsuper_; ++s)
    if (in_subtree_[s] < 0) {
      for (int k = super_[s]; k < super_[s + 1]; ++k)
        for (int g = 0; g < groups; ++g) y[k] -= outside[g][k];
      forward(s, t, nullptr, -1);
    }
  for (int k = 0; k < n_; ++k) y[k] *= static_cast<T>(sign_[k]);
  // L' x = S y.
  for (int s = nsuper_ - 1; s >= 0; --s)
    if (in_subtree_[s] < 0) backward(s, t);
  parallel_for(
      groups,
      [&](std::size_t begin, std::size_t end) {
        std::vector<T> t;
        for (std::size_t g = begin; g < end; ++g)
          for (auto it = subtrees_[g].rbegin(); it != subtrees_[g].rend(); ++it)
            for (int s = it->second; s >= it->first; --s) backward(s, t);
      },
      1);
  Eigen::VectorXd x(n_);
  for (int k = 0; k < n_; ++k) x[perm_[k]] = y[k];
  return x;
}

}  // namespace heart
