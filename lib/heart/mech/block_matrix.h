#pragma once
// The global tangent on a fixed pattern of 3 x 3 node blocks, restricted to the free degrees
// of freedom. The pattern (which node pairs couple) is built once per mesh and formulation;
// assembly then adds blocks in place, with no triplets and no re-sorting, so that the sparse
// factorisation's symbolic analysis is reused for every Newton iteration and load step.
#include <Eigen/Sparse>

#include <cstdint>
#include <deque>
#include <tuple>
#include <vector>

namespace heart::mech {

class BlockPattern {
 public:
  explicit BlockPattern(int nodes) : adjacency_(nodes), patch_adjacency_(nodes) {}
  void couple(int a, int b);  // both (a, b) and (b, a)
  void couple_all(const int* nodes, int count);
  // Couplings that only patch terms (below) fill: kept out of the assembled blocks.
  void couple_patch(const int* nodes, int count);
  int nodes() const { return static_cast<int>(adjacency_.size()); }

 private:
  friend class BlockMatrix;
  std::vector<std::vector<int>> adjacency_, patch_adjacency_;
};

// A sum of symmetric node-patch terms sum_t s_t g_t g_t' (g_t: a 3-vector per node of the
// patch of term t), kept beside the assembled blocks. The nodal-pressure solid's volumetric
// tangent has this form and couples each node's whole patch (2-ring neighbourhoods): added
// block by block it costs more than the rest of the assembly, yet only a factorisation needs
// it as blocks. Products use the terms as they are (a few flops per patch entry).
struct PatchTerms {
  int count = 0;
  const int* ptr = nullptr;        // term t covers the entries ptr[t] .. ptr[t + 1]
  const int* node = nullptr;       // per entry, its node
  const int* blocks = nullptr;     // per term, its size^2 block indices, row by row, one term after
                                   // the other
  std::vector<Eigen::Vector3d> g;  // per entry
  std::vector<double> s;           // per term
};

class BlockMatrix {
 public:
  // fixed: per degree of freedom 3 a + i, nonzero where it is prescribed (no row, no column).
  BlockMatrix(BlockPattern pattern, const std::vector<char>& fixed);

  // Block index of the pair (a, b); -1 if not in the pattern. Blocks that only patch couplings
  // made take patch terms only.
  int block(int a, int b) const;
  void add(int block, const Eigen::Matrix3d& B);
  void add(int a, int b, const Eigen::Matrix3d& B) { add(block(a, b), B); }
  // Block k's 9 value slots, (i, j) at 3 i + j: -1 for a fixed dof or a patch-only block.
  // A caller that adds many blocks in a fixed layout keeps the slots it needs once and adds
  // through add_at, without the block lookups.
  const int* slots(int block) const { return &position_[9 * block]; }
  // values[k] added at slots[k], for the slots of the count given that are not -1.
  void add_at(const int* slots, const double* values, int count) {
    double* v = A_.valuePtr();
    for (int k = 0; k < count; ++k)
      if (slots[k] >= 0) v[slots[k]] += values[k];
    full_current_ = saddle_current_ = false;
  }
  void set_zero() {
    std::fill(A_.valuePtr(), A_.valuePtr() + A_.nonZeros(), 0.0);
    patches_.clear();
    full_current_ = saddle_current_ = false;
  }
  // A set of patch terms to fill, added to the matrix. Its pointers must stay valid until the
  // next set_zero.
  PatchTerms& new_patch_terms();

  int free_dofs() const { return static_cast<int>(A_.rows()); }
  int free_index(int dof) const { return free_[dof]; }  // -1 for a fixed one
  // The whole matrix on the free dofs, patch terms included (formed on demand).
  const Eigen::SparseMatrix<double>& matrix() const;
  // The matrix in saddle-point form, [A C'; C -S]: the free dofs, then one unknown per patch
  // term, with C's row t = sqrt|s_t| g_t' and S_tt = sign(s_t) (-1 for s_t = 0). Eliminating
  // the term unknowns gives matrix(): A + sum_t s_t g_t g_t'. The term unknowns couple to their
  // patch only (1-ring), so a factor of this form fills far less than matrix()'s.
  const Eigen::SparseMatrix<double>& saddle_point() const;
  bool has_patch_terms() const { return !patches_.empty(); }
  // Of the saddle point's unknowns, those with S_tt = -1: a factor of a saddle point whose
  // condensed matrix is positive definite has exactly this many negative pivots.
  int saddle_point_negative_terms() const;
  Eigen::VectorXd diagonal() const;  // of matrix(), without forming it
  // The matrix times x (free dofs), without adding the patch terms to the blocks. For
  // symmetric matrices only (CG's): the assembled blocks are read by columns as rows.
  Eigen::VectorXd multiply(const Eigen::VectorXd& x) const;
  Eigen::VectorXd restrict(const Eigen::VectorXd& full) const;  // free entries of a 3N vector
  Eigen::VectorXd extend(const Eigen::VectorXd& free) const;    // zeros on the fixed ones
  std::size_t blocks() const { return col_.size(); }
  std::uint64_t pattern_id() const { return id_; }  // the same for copies of one pattern

 private:
  std::vector<int> row_ptr_, col_;  // node-pair CSR of all the couplings
  // Per block, 9 value indices in A_ (the assembled couplings; -1 for a fixed dof or a patch
  // coupling) and in full_ (every coupling).
  std::vector<int> position_, full_position_;
  std::vector<int> free_;
  Eigen::SparseMatrix<double> A_;
  std::deque<PatchTerms> patches_;
  // A_ plus the patch terms on every coupling, made by matrix() when something changed.
  mutable Eigen::SparseMatrix<double> full_;
  mutable bool full_current_ = false;
  std::vector<int> to_full_;  // per value of A_, its index in full_
  // The saddle-point form, built for the patch terms' structure (count, ptr and node arrays)
  // it was last asked for: per term entry and component with a free dof, the two places of
  // its coupling value (-1 for a fixed dof); per term, the place of its diagonal.
  mutable Eigen::SparseMatrix<double> saddle_;
  mutable bool saddle_current_ = false;
  mutable std::vector<std::tuple<int, const int*, const int*>> saddle_structure_;
  mutable std::vector<int> saddle_coupling_[2], saddle_diagonal_;
  void build_saddle_point() const;
  // What the saddle-point form's pattern depends on: per set of patch terms, its count and
  // its ptr and node arrays.
  std::vector<std::tuple<int, const int*, const int*>> patch_structure() const;
  // visit(term, s_t, g_e[i], free dof) for every patch entry's free component, terms numbered
  // across the sets; returns the number of terms.
  template <class Visit>
  int for_each_patch_dof(const Visit& visit) const;
  bool has_patches_ = false;
  std::uint64_t id_;
};

}  // namespace heart::mech
