#include "heart/mech/block_matrix.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <iterator>

#include "heart/core/error.h"
#include "heart/core/parallel.h"

namespace heart::mech {

void BlockPattern::couple(int a, int b) {
  adjacency_[a].push_back(b);
  adjacency_[b].push_back(a);
}

void BlockPattern::couple_all(const int* nodes, int count) {
  for (int i = 0; i < count; ++i)
    for (int j = 0; j < count; ++j) adjacency_[nodes[i]].push_back(nodes[j]);
}

void BlockPattern::couple_patch(const int* nodes, int count) {
  for (int i = 0; i < count; ++i)
    for (int j = 0; j < count; ++j) patch_adjacency_[nodes[i]].push_back(nodes[j]);
}

namespace {

using Index = Eigen::SparseMatrix<double>::StorageIndex;

// A CSC matrix on the free dofs over the node pairs (a, b) that `coupled` accepts, with each
// accepted block's 9 value indices in position (-1 elsewhere).
Eigen::SparseMatrix<double> block_csc(const std::vector<int>& row_ptr, const std::vector<int>& col,
                                      const std::vector<int>& free, int n,
                                      const std::function<bool(int)>& coupled,
                                      const std::function<int(int, int)>& block,
                                      std::vector<int>& position) {
  const int nn = static_cast<int>(row_ptr.size()) - 1;
  // Column (b, j) holds rows (a, i) for a in adjacency(b), i = 0..2, in increasing order (the
  // pattern is symmetric, so block (a, b) exists with (b, a)).
  std::vector<Index> outer(n + 1, 0), inner;
  position.assign(9 * col.size(), -1);
  for (int b = 0; b < nn; ++b)
    for (int j = 0; j < 3; ++j) {
      const int colj = free[3 * b + j];
      if (colj < 0) continue;
      for (int k = row_ptr[b]; k < row_ptr[b + 1]; ++k) {
        const int kab = block(col[k], b);
        if (!coupled(kab)) continue;
        for (int i = 0; i < 3; ++i) {
          const int row = free[3 * col[k] + i];
          if (row < 0) continue;
          position[9 * kab + 3 * i + j] = static_cast<int>(inner.size());
          inner.push_back(row);
        }
      }
      outer[colj + 1] = static_cast<int>(inner.size());
    }
  Eigen::SparseMatrix<double> A(n, n);
  A.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), A.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), A.innerIndexPtr());
  std::fill(A.valuePtr(), A.valuePtr() + inner.size(), 0.0);
  return A;
}

}  // namespace

BlockMatrix::BlockMatrix(BlockPattern pattern, const std::vector<char>& fixed) {
  static std::atomic<std::uint64_t> next_id{1};
  id_ = next_id++;
  const int nn = pattern.nodes();
  if (fixed.size() != static_cast<std::size_t>(3 * nn))
    fail_runtime("BlockMatrix: {} fixed flags for {} nodes", fixed.size(), nn);
  // The union of the couplings, each block marked assembled or patch-only.
  row_ptr_.assign(nn + 1, 0);
  std::vector<char> assembled;
  for (int a = 0; a < nn; ++a) {
    auto& adj = pattern.adjacency_[a];
    adj.push_back(a);
    std::sort(adj.begin(), adj.end());
    adj.erase(std::unique(adj.begin(), adj.end()), adj.end());
    auto& padj = pattern.patch_adjacency_[a];
    std::sort(padj.begin(), padj.end());
    padj.erase(std::unique(padj.begin(), padj.end()), padj.end());
    std::vector<int> all;
    std::set_union(adj.begin(), adj.end(), padj.begin(), padj.end(), std::back_inserter(all));
    for (int b : all) assembled.push_back(std::binary_search(adj.begin(), adj.end(), b));
    has_patches_ = has_patches_ || all.size() > adj.size();
    row_ptr_[a + 1] = row_ptr_[a] + static_cast<int>(all.size());
    col_.insert(col_.end(), all.begin(), all.end());
    std::vector<int>().swap(adj);
    std::vector<int>().swap(padj);
  }
  free_.assign(3 * nn, -1);
  int n = 0;
  for (int d = 0; d < 3 * nn; ++d)
    if (!fixed[d]) free_[d] = n++;
  auto block_of = [this](int a, int b) { return block(a, b); };
  A_ = block_csc(
      row_ptr_, col_, free_, n, [&](int k) { return assembled[k] != 0; }, block_of, position_);
  if (!has_patches_) return;
  full_ = block_csc(
      row_ptr_, col_, free_, n, [](int) { return true; }, block_of, full_position_);
  to_full_.assign(A_.nonZeros(), -1);
  for (std::size_t v = 0; v < position_.size(); ++v)
    if (position_[v] >= 0) to_full_[position_[v]] = full_position_[v];
}

int BlockMatrix::block(int a, int b) const {
  const auto first = col_.begin() + row_ptr_[a], last = col_.begin() + row_ptr_[a + 1];
  const auto it = std::lower_bound(first, last, b);
  return (it != last && *it == b) ? static_cast<int>(it - col_.begin()) : -1;
}

void BlockMatrix::add(int k, const Eigen::Matrix3d& B) {
  if (k < 0) fail_runtime("BlockMatrix: a block outside the pattern");
  double* v = A_.valuePtr();
  const int* p = &position_[9 * k];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (p[3 * i + j] >= 0) v[p[3 * i + j]] += B(i, j);
  full_current_ = saddle_current_ = false;
}

PatchTerms& BlockMatrix::new_patch_terms() {
  if (!has_patches_) fail_runtime("BlockMatrix: patch terms on a pattern without patches");
  full_current_ = saddle_current_ = false;
  return patches_.emplace_back();
}

const Eigen::SparseMatrix<double>& BlockMatrix::matrix() const {
  if (!has_patches_) return A_;
  if (full_current_) return full_;
  double* v = full_.valuePtr();
  std::fill(v, v + full_.nonZeros(), 0.0);
  for (Eigen::Index k = 0; k < A_.nonZeros(); ++k) v[to_full_[k]] = A_.valuePtr()[k];
  for (const PatchTerms& terms : patches_) {
    std::size_t b = 0;
    for (int t = 0; t < terms.count; ++t) {
      const int first = terms.ptr[t], size = terms.ptr[t + 1] - first;
      const Eigen::Vector3d* g = &terms.g[first];
      for (int i = 0; i < size; ++i)
        for (int j = 0; j < size; ++j) {
          const int* p = &full_position_[9 * terms.blocks[b++]];
          const Eigen::Vector3d sg = terms.s[t] * g[i];
          for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
              if (p[3 * r + c] >= 0) v[p[3 * r + c]] += sg[r] * g[j][c];
        }
    }
  }
  full_current_ = true;
  return full_;
}

template <class Visit>
int BlockMatrix::for_each_patch_dof(const Visit& visit) const {
  int term = 0;
  for (const PatchTerms& terms : patches_)
    for (int t = 0; t < terms.count; ++t, ++term)
      for (int e = terms.ptr[t]; e < terms.ptr[t + 1]; ++e)
        for (int i = 0; i < 3; ++i) {
          const int f = free_[3 * terms.node[e] + i];
          if (f >= 0) visit(term, terms.s[t], terms.g[e][i], f);
        }
  return term;
}

std::vector<std::tuple<int, const int*, const int*>> BlockMatrix::patch_structure() const {
  std::vector<std::tuple<int, const int*, const int*>> structure;
  for (const PatchTerms& terms : patches_)
    structure.emplace_back(terms.count, terms.ptr, terms.node);
  return structure;
}

void BlockMatrix::build_saddle_point() const {
  saddle_structure_ = patch_structure();
  const int n = free_dofs();
  // (free dof, term), in term order.
  struct Coupling {
    int dof, term;
  };
  std::vector<Coupling> couplings;
  const int terms_total = for_each_patch_dof([&](int term, double, double, int f) {
    couplings.push_back({f, term});
  });
  const int size = n + terms_total;
  std::vector<Index> outer(size + 1, 0);
  for (int j = 0; j < n; ++j) outer[j + 1] = A_.outerIndexPtr()[j + 1] - A_.outerIndexPtr()[j];
  for (const Coupling& c : couplings) ++outer[c.dof + 1], ++outer[n + c.term + 1];
  for (int t = 0; t < terms_total; ++t) ++outer[n + t + 1];  // the diagonal
  for (int j = 0; j < size; ++j) outer[j + 1] += outer[j];
  std::vector<Index> inner(outer[size]);
  std::vector<Index> fill(outer.begin(), outer.end() - 1);
  // Columns of free dofs: A_'s rows (all < n), then the terms in increasing order.
  for (int j = 0; j < n; ++j)
    for (Index k = A_.outerIndexPtr()[j]; k < A_.outerIndexPtr()[j + 1]; ++k)
      inner[fill[j]++] = A_.innerIndexPtr()[k];
  for (auto& place : saddle_coupling_) place.assign(couplings.size(), -1);
  for (std::size_t c = 0; c < couplings.size(); ++c) {
    saddle_coupling_[0][c] = static_cast<int>(fill[couplings[c].dof]);
    inner[fill[couplings[c].dof]++] = n + couplings[c].term;
  }
  // Columns of terms: their dofs in increasing order, then the diagonal.
  std::vector<std::size_t> order(couplings.size());
  for (std::size_t c = 0; c < order.size(); ++c) order[c] = c;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return couplings[a].term != couplings[b].term ? couplings[a].term < couplings[b].term
                                                  : couplings[a].dof < couplings[b].dof;
  });
  saddle_diagonal_.assign(terms_total, -1);
  std::size_t c = 0;
  for (int t = 0; t < terms_total; ++t) {
    for (; c < order.size() && couplings[order[c]].term == t; ++c) {
      if (c > 0 && couplings[order[c - 1]].term == t &&
          couplings[order[c - 1]].dof == couplings[order[c]].dof)
        fail_runtime("BlockMatrix: a patch term with a node twice");
      saddle_coupling_[1][order[c]] = static_cast<int>(fill[n + t]);
      inner[fill[n + t]++] = couplings[order[c]].dof;
    }
    saddle_diagonal_[t] = static_cast<int>(fill[n + t]);
    inner[fill[n + t]++] = n + t;
  }
  saddle_.resize(size, size);
  saddle_.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), saddle_.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), saddle_.innerIndexPtr());
}

const Eigen::SparseMatrix<double>& BlockMatrix::saddle_point() const {
  if (saddle_current_) return saddle_;
  if (saddle_.rows() == 0 || patch_structure() != saddle_structure_) build_saddle_point();
  const int n = free_dofs();
  double* v = saddle_.valuePtr();
  for (int j = 0; j < n; ++j) {
    const Index first = A_.outerIndexPtr()[j], count = A_.outerIndexPtr()[j + 1] - first;
    std::copy_n(A_.valuePtr() + first, count, v + saddle_.outerIndexPtr()[j]);
  }
  std::size_t c = 0;
  for_each_patch_dof([&](int, double s, double g, int) {
    const double value = std::sqrt(std::abs(s)) * g;
    v[saddle_coupling_[0][c]] = value;
    v[saddle_coupling_[1][c]] = value;
    ++c;
  });
  int term = 0;
  for (const PatchTerms& terms : patches_)
    for (int t = 0; t < terms.count; ++t) v[saddle_diagonal_[term++]] = terms.s[t] < 0 ? 1.0 : -1.0;
  saddle_current_ = true;
  return saddle_;
}

int BlockMatrix::saddle_point_negative_terms() const {
  int count = 0;
  for (const PatchTerms& terms : patches_)
    for (int t = 0; t < terms.count; ++t) count += terms.s[t] >= 0;
  return count;
}

Eigen::VectorXd BlockMatrix::diagonal() const {
  Eigen::VectorXd d = A_.diagonal();
  for_each_patch_dof([&](int, double s, double g, int f) { d[f] += s * g * g; });
  return d;
}

Eigen::VectorXd BlockMatrix::multiply(const Eigen::VectorXd& x) const {
  // Column j of the symmetric A_ is its row j: each entry of y is one column's dot product,
  // so that threads own their entries (Eigen's column-major product scatters into all of y).
  Eigen::VectorXd y(A_.rows());
  const int* outer = A_.outerIndexPtr();
  const int* inner = A_.innerIndexPtr();
  const double* value = A_.valuePtr();
  parallel_for(
      static_cast<std::size_t>(A_.cols()),
      [&](std::size_t lo, std::size_t hi) {
        for (std::size_t j = lo; j < hi; ++j) {
          double s = 0;
          for (int k = outer[j]; k < outer[j + 1]; ++k) s += value[k] * x[inner[k]];
          y[static_cast<Eigen::Index>(j)] = s;
        }
      },
      4096);
  for (const PatchTerms& terms : patches_) {
    // g_t . x per term in parallel, then the scatter of s_t (g_t . x) g_t in term order.
    std::vector<double> gx(terms.count);
    parallel_for(
        static_cast<std::size_t>(terms.count),
        [&](std::size_t lo, std::size_t hi) {
          for (std::size_t t = lo; t < hi; ++t) {
            double d = 0;
            for (int e = terms.ptr[t]; e < terms.ptr[t + 1]; ++e)
              for (int i = 0; i < 3; ++i) {
                const int f = free_[3 * terms.node[e] + i];
                if (f >= 0) d += terms.g[e][i] * x[f];
              }
            gx[t] = d * terms.s[t];
          }
        },
        1024);
    for (int t = 0; t < terms.count; ++t)
      for (int e = terms.ptr[t]; e < terms.ptr[t + 1]; ++e)
        for (int i = 0; i < 3; ++i) {
          const int f = free_[3 * terms.node[e] + i];
          if (f >= 0) y[f] += gx[t] * terms.g[e][i];
        }
  }
  return y;
}

Eigen::VectorXd BlockMatrix::restrict(const Eigen::VectorXd& full) const {
  Eigen::VectorXd r(free_dofs());
  for (std::size_t d = 0; d < free_.size(); ++d)
    if (free_[d] >= 0) r[free_[d]] = full[d];
  return r;
}

Eigen::VectorXd BlockMatrix::extend(const Eigen::VectorXd& f) const {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(free_.size()));
  for (std::size_t d = 0; d < free_.size(); ++d)
    if (free_[d] >= 0) r[d] = f[free_[d]];
  return r;
}

}  // namespace heart::mech
