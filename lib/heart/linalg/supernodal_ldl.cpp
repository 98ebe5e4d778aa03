#include "heart/linalg/supernodal_ldl.h"

#include <cholmod.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "heart/core/error.h"
#include "heart/linalg/blas.h"

namespace heart {

namespace {
constexpr double kOne = 1, kMinusOne = -1, kZero = 0;
constexpr int kIncrement = 1;
// A pivot smaller than this share of its column's diagonal in M is a breakdown: with no
// pivoting, dividing by it would amplify round-off without bound.
constexpr double kBreakdown = 1e-13;
// Columns of a supernode factorised together before the BLAS 3 update of the others.
constexpr int kPanel = 64;
}  // namespace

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
  std::vector<int> inverse(n_);
  for (int k = 0; k < n_; ++k) inverse[perm_[k]] = k;

  // Where each value of M lands in the supernodal blocks: column min(k_i, k_j), row max.
  // The kept entries are gathered per supernode (as (row, column) of L), placed with a map from
  // row to position in the block, and handed back in the same visiting order.
  std::vector<std::vector<std::pair<int, int>>> by_supernode(nsuper_);
  for (int j = 0; j < n_; ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(M, j); it; ++it) {
      const int ki = inverse[it.row()], kj = inverse[j];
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
      const int ki = inverse[it.row()], kj = inverse[j];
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
}

SupernodalLDL::Result SupernodalLDL::factorize(const Eigen::SparseMatrix<double>& M, double shift,
                                               int shifted) {
  if (!analyzed()) analyze(M);
  if (M.nonZeros() != static_cast<long>(destination_.size()) || M.rows() != n_ || !M.isCompressed())
    fail_runtime("SupernodalLDL: the matrix's pattern is not the analysed one");
  values_.assign(static_cast<size_t>(value_count_), 0.0);
  const double* x = M.valuePtr();
  for (size_t e = 0; e < destination_.size(); ++e)
    if (destination_[e] >= 0) values_[destination_[e]] += x[e];
  for (int j = 0; j < std::min(shifted, n_); ++j) values_[diagonal_[j]] += shift;
  std::vector<int> inverse(n_);
  for (int k = 0; k < n_; ++k) inverse[perm_[k]] = k;
  for (int j = 0; j < n_; ++j) scale_[inverse[j]] = std::abs(values_[diagonal_[j]]);

  Result result;
  const ParallelBlas blas;
  // Left-looking: supernode s gathers the updates of every earlier supernode d with rows in
  // its columns. head[s] lists those d; position[d] is where d's next rows start.
  std::vector<int> head(nsuper_, -1), next(nsuper_, -1), position(nsuper_, 0), map(n_, -1);
  std::vector<double> update, scaled;
  for (int s = 0; s < nsuper_ && !result.breakdown; ++s) {
    const int k1 = super_[s], k2 = super_[s + 1];
    const int nsrow = row_ptr_[s + 1] - row_ptr_[s];
    double* Ls = values_.data() + value_ptr_[s];
    for (int p = row_ptr_[s]; p < row_ptr_[s + 1]; ++p) map[rows_[p]] = p - row_ptr_[s];
    for (int d = head[s]; d >= 0;) {
      const int d_next = next[d];
      const int ndcol = super_[d + 1] - super_[d];
      const int ndrow = row_ptr_[d + 1] - row_ptr_[d];
      const int* drows = rows_.data() + row_ptr_[d];
      const int p1 = position[d];
      int p2 = p1;
      while (p2 < ndrow && drows[p2] < k2) ++p2;
      const int m = ndrow - p1, n = p2 - p1;  // update rows, and columns (those in s)
      const double* Ld = values_.data() + value_ptr_[d];
      // C = L_d(p1:, :) S_d L_d(p1:p2, :)'.
      scaled.resize(static_cast<size_t>(n) * ndcol);
      for (int c = 0; c < ndcol; ++c) {
        const double sg = sign_[super_[d] + c];
        for (int i = 0; i < n; ++i)
          scaled[i + static_cast<size_t>(c) * n] = sg * Ld[p1 + i + static_cast<size_t>(c) * ndrow];
      }
      update.resize(static_cast<size_t>(m) * n);
      dgemm_("N", "T", &m, &n, &ndcol, &kOne, Ld + p1, &ndrow, scaled.data(), &n, &kZero,
             update.data(), &m);
      for (int j = 0; j < n; ++j) {
        double* column = Ls + static_cast<size_t>(drows[p1 + j] - k1) * nsrow;
        const double* u = update.data() + static_cast<size_t>(j) * m;
        for (int i = j; i < m; ++i) column[map[drows[p1 + i]]] -= u[i];
      }
      position[d] = p2;
      if (p2 < ndrow) {
        const int target = supernode_of_[drows[p2]];
        next[d] = head[target];
        head[target] = d;
      }
      d = d_next;
    }
    for (int p = row_ptr_[s]; p < row_ptr_[s + 1]; ++p) map[rows_[p]] = -1;
    factor_supernode(s, result);
    const int nscol = k2 - k1;
    if (nsrow > nscol) {
      position[s] = nscol;
      const int target = supernode_of_[rows_[row_ptr_[s] + nscol]];
      next[s] = head[target];
      head[target] = s;
    }
  }
  for (int k = 0; k < n_ && !result.breakdown; ++k)
    if (sign_[k] < 0) ++result.negative_pivots;
  return result;
}

// The supernode's own columns, right-looking by panels: each panel's diagonal block
// unblocked, the rows below by a triangular solve, the later columns by one matrix product.
void SupernodalLDL::factor_supernode(int s, Result& result) {
  const int k1 = super_[s], nscol = super_[s + 1] - k1;
  const int ld = row_ptr_[s + 1] - row_ptr_[s];
  double* L = values_.data() + value_ptr_[s];
  auto at = [&](int i, int j) -> double& { return L[i + static_cast<size_t>(j) * ld]; };
  std::vector<double> scaled;
  for (int jb = 0; jb < nscol; jb += kPanel) {
    const int b = std::min(kPanel, nscol - jb);
    for (int j = jb; j < jb + b; ++j) {
      const double d = at(j, j);
      if (!(std::abs(d) > kBreakdown * scale_[k1 + j])) {
        result.breakdown = true;
        return;
      }
      const double sg = d > 0 ? 1.0 : -1.0, l = std::sqrt(std::abs(d));
      sign_[k1 + j] = sg;
      at(j, j) = l;
      for (int i = j + 1; i < jb + b; ++i) at(i, j) /= sg * l;
      for (int k = j + 1; k < jb + b; ++k) {
        const double f = sg * at(k, j);
        for (int i = k; i < jb + b; ++i) at(i, k) -= at(i, j) * f;
      }
    }
    const int below = ld - (jb + b);
    if (below == 0) continue;
    // L21 = M21 L11^-T S.
    dtrsm_("R", "L", "T", "N", &below, &b, &kOne, &at(jb, jb), &ld, &at(jb + b, jb), &ld);
    for (int j = jb; j < jb + b; ++j)
      if (sign_[k1 + j] < 0)
        for (int i = jb + b; i < ld; ++i) at(i, j) = -at(i, j);
    const int later = nscol - (jb + b);
    if (later == 0) continue;
    // The later columns: M(jb+b:, jb+b:nscol) -= L(jb+b:, panel) S L(jb+b:nscol, panel)'.
    scaled.resize(static_cast<size_t>(later) * b);
    for (int c = 0; c < b; ++c) {
      const double sg = sign_[k1 + jb + c];
      for (int i = 0; i < later; ++i)
        scaled[i + static_cast<size_t>(c) * later] = sg * at(jb + b + i, jb + c);
    }
    dgemm_("N", "T", &below, &later, &b, &kMinusOne, &at(jb + b, jb), &ld, scaled.data(), &later,
           &kOne, &at(jb + b, jb + b), &ld);
  }
}

Eigen::VectorXd SupernodalLDL::solve(const Eigen::VectorXd& b) const {
  if (b.size() != n_) fail_runtime("SupernodalLDL: a right-hand side of the wrong size");
  Eigen::VectorXd y(n_);
  for (int k = 0; k < n_; ++k) y[k] = b[perm_[k]];
  std::vector<double> t;
  // L y = P b.
  for (int s = 0; s < nsuper_; ++s) {
    const int k1 = super_[s], nscol = super_[s + 1] - k1;
    const int ld = row_ptr_[s + 1] - row_ptr_[s], below = ld - nscol;
    const double* L = values_.data() + value_ptr_[s];
    dtrsv_("L", "N", "N", &nscol, L, &ld, y.data() + k1, &kIncrement);
    if (below == 0) continue;
    t.assign(below, 0.0);
    dgemv_("N", &below, &nscol, &kOne, L + nscol, &ld, y.data() + k1, &kIncrement, &kZero, t.data(),
           &kIncrement);
    const int* r = rows_.data() + row_ptr_[s] + nscol;
    for (int i = 0; i < below; ++i) y[r[i]] -= t[i];
  }
  for (int k = 0; k < n_; ++k) y[k] *= sign_[k];
  // L' x = S y.
  for (int s = nsuper_ - 1; s >= 0; --s) {
    const int k1 = super_[s], nscol = super_[s + 1] - k1;
    const int ld = row_ptr_[s + 1] - row_ptr_[s], below = ld - nscol;
    const double* L = values_.data() + value_ptr_[s];
    if (below > 0) {
      const int* r = rows_.data() + row_ptr_[s] + nscol;
      t.resize(below);
      for (int i = 0; i < below; ++i) t[i] = y[r[i]];
      dgemv_("T", &below, &nscol, &kMinusOne, L + nscol, &ld, t.data(), &kIncrement, &kOne,
             y.data() + k1, &kIncrement);
    }
    dtrsv_("L", "T", "N", &nscol, L, &ld, y.data() + k1, &kIncrement);
  }
  Eigen::VectorXd x(n_);
  for (int k = 0; k < n_; ++k) x[perm_[k]] = y[k];
  return x;
}

}  // namespace heart
