#include "heart/mech/block_matrix.h"

#include <algorithm>
#include <atomic>

#include "heart/core/error.h"

namespace heart::mech {

void BlockPattern::couple(int a, int b) {
  adjacency_[a].push_back(b);
  adjacency_[b].push_back(a);
}

void BlockPattern::couple_all(const int* nodes, int count) {
  for (int i = 0; i < count; ++i)
    for (int j = 0; j < count; ++j) adjacency_[nodes[i]].push_back(nodes[j]);
}

BlockMatrix::BlockMatrix(BlockPattern pattern, const std::vector<char>& fixed) {
  static std::atomic<std::uint64_t> next_id{1};
  id_ = next_id++;
  const int nn = pattern.nodes();
  if (fixed.size() != static_cast<std::size_t>(3 * nn))
    fail_runtime("BlockMatrix: {} fixed flags for {} nodes", fixed.size(), nn);
  row_ptr_.assign(nn + 1, 0);
  for (int a = 0; a < nn; ++a) {
    auto& adj = pattern.adjacency_[a];
    adj.push_back(a);
    std::sort(adj.begin(), adj.end());
    adj.erase(std::unique(adj.begin(), adj.end()), adj.end());
    row_ptr_[a + 1] = row_ptr_[a] + static_cast<int>(adj.size());
    col_.insert(col_.end(), adj.begin(), adj.end());
    std::vector<int>().swap(adj);
  }
  free_.assign(3 * nn, -1);
  int n = 0;
  for (int d = 0; d < 3 * nn; ++d)
    if (!fixed[d]) free_[d] = n++;
  // Column (b, j) holds rows (a, i) for a in adjacency(b), i = 0..2, in increasing order (the
  // pattern is symmetric, so block (a, b) exists with (b, a)).
  std::vector<Eigen::SparseMatrix<double>::StorageIndex> outer(n + 1, 0), inner;
  position_.assign(9 * col_.size(), -1);
  for (int b = 0; b < nn; ++b)
    for (int j = 0; j < 3; ++j) {
      const int colj = free_[3 * b + j];
      if (colj < 0) continue;
      for (int k = row_ptr_[b]; k < row_ptr_[b + 1]; ++k) {
        const int a = col_[k];
        const int kab = block(a, b);
        for (int i = 0; i < 3; ++i) {
          const int row = free_[3 * a + i];
          if (row < 0) continue;
          position_[9 * kab + 3 * i + j] = static_cast<int>(inner.size());
          inner.push_back(row);
        }
      }
      outer[colj + 1] = static_cast<int>(inner.size());
    }
  std::vector<double> values(inner.size(), 0.0);
  A_.resize(n, n);
  A_.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), A_.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), A_.innerIndexPtr());
  std::fill(A_.valuePtr(), A_.valuePtr() + inner.size(), 0.0);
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
