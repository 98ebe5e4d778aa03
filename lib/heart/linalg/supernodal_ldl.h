#pragma once
// Supernodal LDL' without pivoting of a sparse symmetric matrix, for the saddle-point form of
// the nodal-pressure tangent, [A C'; C -I] (displacements, then one scaled pressure per node).
// Condensing the pressures gives the tangent A + C'C, whose 2-ring coupling fills a Cholesky
// factor 3.4 times more than the saddle-point matrix's factor in a fill-reducing order that
// mixes both kinds of unknown (`bench/factor_fill.sh`). CHOLMOD's supernodal factorisation is
// LL' only and its LDL' is simplicial (six times slower here); MUMPS would be a new
// dependency with slower solves. So the symbolic analysis (ordering, supernodes) is CHOLMOD's,
// and the numeric factorisation and solves are written here, left-looking over CHOLMOD's
// supernodes with BLAS 3 updates.
//
// The factor is P M P' = L S L' with L lower triangular with a positive diagonal and
// S = diag(+-1): a pivot's sign is whatever it turns out to be. No pivoting is safe for
// quasi-definite matrices (A and I positive definite: Vanderbei 1995; Gill, Saunders and
// Shinnerl 1996), and it is what makes the counts useful: by Sylvester's law, M has exactly as
// many negative pivots as negative eigenvalues, and the Schur complement A + C'C is positive
// definite exactly when M has as many negative pivots as pressure unknowns (Haynsworth). A
// pivot that vanishes (relative to its column's diagonal) is reported as a breakdown.
#include <Eigen/Sparse>

#include <vector>

#include "heart/linalg/half_precision.h"

namespace heart {

class SupernodalLDL {
 public:
  // The pattern of M (both triangles stored), ordered and split into supernodes by CHOLMOD.
  void analyze(const Eigen::SparseMatrix<double>& M);
  bool analyzed() const { return n_ > 0; }
  int size() const { return n_; }

  struct Result {
    bool breakdown = false;  // a vanishing pivot: the factor is unusable
    int negative_pivots = 0;
  };
  // Factorises M + shift I on the first shifted unknowns. The pattern must be the analysed one
  // (a matrix of another size or count of nonzeros is analysed afresh). single: in single
  // precision (float BLAS 3, half the bytes), for a factor that only preconditions; a pivot
  // below 1e-6 of its diagonal is then a breakdown (1e-13 in double).
  Result factorize(const Eigen::SparseMatrix<double>& M, double shift = 0, int shifted = 0,
                   bool single = false);
  bool single() const { return single_factor_; }  // the last factor is single precision
  // The solve in the factor's precision.
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  // The solve in single precision: with the single-precision factor, or with a copy of the
  // double-precision factor rounded, for preconditioning (CG makes up the accuracy). The
  // triangular solves are memory bound, and this reads half the bytes; the rounding costs CG
  // 1-2% more iterations in the beat, 12% in problem 2. With half-precision solves (the
  // default, where the CPU has the instructions: heart/linalg/half_precision.h), from a
  // binary16 copy made at the first such solve (the single-precision values are then freed),
  // a quarter of the double factor's bytes.
  Eigen::VectorXd solve_single(const Eigen::VectorXd& b) const;
  // Whether solve_single makes and reads the half-precision copy. A copy already made stays
  // in use until the next factorisation: the single-precision values it came from are gone.
  void set_half_solves(bool on) { half_solves_ = on; }
  bool half_solves() const { return half_solves_ && half::available(); }

  double factor_nonzeros() const { return lnz_; }  // of L, as CHOLMOD counts them
  double factor_flops() const { return flops_; }

 private:
  template <class T>
  struct Workspace {
    std::vector<int> map;  // row -> place in the current supernode's rows, else -1
    std::vector<T> update, scaled;
    std::vector<int> descendants;
  };
  void schedule();
  // The factor's values in precision T: values_ or single_.
  template <class T>
  std::vector<T>& values_in();
  template <class T>
  Result factorize_in(const Eigen::SparseMatrix<double>& M, double shift, int shifted);
  // second: a workspace for a second thread, with which a top supernode splits its
  // descendants' updates by columns (nullptr: one thread).
  template <class T, class Link>
  void left_looking(int s, Workspace<T>& w, Result& result, const Link& link,
                    Workspace<T>* second = nullptr);
  // The updates of s's columns c1 .. c2 by each of `descendants`, placed through `map` (row ->
  // place in s); w holds only the buffers.
  template <class T>
  void update_columns(int s, int c1, int c2, const std::vector<int>& descendants,
                      const std::vector<int>& map, Workspace<T>& w);
  template <class T>
  void factor_supernode(int s, Workspace<T>& w, Result& result);
  // By the factor in `values` (a std::vector<double or float> or half::Blocks).
  template <class Store>
  Eigen::VectorXd solve_with(const Store& values, const Eigen::VectorXd& b) const;
  void make_half() const;

  int n_ = 0, nsuper_ = 0;
  std::vector<int> perm_;     // row k of P M P' is row perm_[k] of M
  std::vector<int> inverse_;  // and row j of M is row inverse_[j] of P M P'
  // Per group (run side by side), the [first, last] supernode ranges of its subtrees; per
  // supernode, its group, -1 for the top (after them, in order, with parallel BLAS).
  std::vector<std::vector<std::pair<int, int>>> subtrees_;
  std::vector<int> in_subtree_;
  std::vector<int> head_, next_, position_;  // the left-looking lists, per supernode
  std::vector<int> super_;       // supernode s has the columns super_[s] .. super_[s + 1]
  std::vector<int> row_ptr_;     // its rows are rows_[row_ptr_[s] .. row_ptr_[s + 1]]
  std::vector<long> value_ptr_;  // its values (column-major, leading dimension its row count)
  std::vector<int> rows_;
  std::vector<int> supernode_of_;  // per column
  std::vector<long> destination_;  // per value of M: its place in values_, -1 for the other
                                   // triangle
  std::vector<long> diagonal_;     // per unknown of M: the place of its diagonal in values_
  std::vector<double> values_;
  bool factored_ = false;       // the last factorisation had no breakdown
  bool single_factor_ = false;  // and was in single precision, into single_ (values_ empty)
  // Else values_ rounded, made by the first solve_single after a factorisation (the object is
  // not for solves from several threads at once).
  mutable std::vector<float> single_;
  bool half_solves_ = true;
  mutable half::Blocks half_;  // made by the first solve_single after a factorisation
  std::vector<double> sign_;   // per column of L
  std::vector<double> scale_;  // per column: |diagonal of M|, for the breakdown test
  long value_count_ = 0;
  double lnz_ = 0, flops_ = 0;
};

}  // namespace heart
