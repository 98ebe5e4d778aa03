#pragma once
// The global tangent on a fixed pattern of 3 x 3 node blocks, restricted to the free degrees
// of freedom. The pattern (which node pairs couple) is built once per mesh and formulation;
// assembly then adds blocks in place, with no triplets and no re-sorting, so that the sparse
// factorisation's symbolic analysis is reused for every Newton iteration and load step.
#include <Eigen/Sparse>

#include <cstdint>
#include <vector>

namespace heart::mech {

class BlockPattern {
 public:
  explicit BlockPattern(int nodes) : adjacency_(nodes) {}
  void couple(int a, int b);  // both (a, b) and (b, a)
  void couple_all(const int* nodes, int count);
  int nodes() const { return static_cast<int>(adjacency_.size()); }

 private:
  friend class BlockMatrix;
  std::vector<std::vector<int>> adjacency_;
};

class BlockMatrix {
 public:
  // fixed: per degree of freedom 3 a + i, nonzero where it is prescribed (no row, no column).
  BlockMatrix(BlockPattern pattern, const std::vector<char>& fixed);

  int block(int a, int b) const;  // block index of the pair (a, b); -1 if not in the pattern
  void add(int block, const Eigen::Matrix3d& B);
  void add(int a, int b, const Eigen::Matrix3d& B) { add(block(a, b), B); }
  void set_zero() { std::fill(A_.valuePtr(), A_.valuePtr() + A_.nonZeros(), 0.0); }

  int free_dofs() const { return static_cast<int>(A_.rows()); }
  int free_index(int dof) const { return free_[dof]; }  // -1 for a fixed one
  const Eigen::SparseMatrix<double>& matrix() const { return A_; }
  Eigen::VectorXd restrict(const Eigen::VectorXd& full) const;  // free entries of a 3N vector
  Eigen::VectorXd extend(const Eigen::VectorXd& free) const;    // zeros on the fixed ones
  std::size_t blocks() const { return col_.size(); }
  std::uint64_t pattern_id() const { return id_; }  // the same for copies of one pattern

 private:
  std::vector<int> row_ptr_, col_;  // node-pair CSR
  std::vector<int> position_;       // per block, 9 value indices in A_ (or -1)
  std::vector<int> free_;
  Eigen::SparseMatrix<double> A_;
  std::uint64_t id_;
};

}  // namespace heart::mech
