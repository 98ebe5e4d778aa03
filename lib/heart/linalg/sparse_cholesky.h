#pragma once
// Sparse symmetric positive-definite solves with CHOLMOD (supernodal LL', on OpenBLAS), through
// Eigen's CholmodSupport. The symbolic analysis is done once per sparsity pattern; numeric
// factorisations are repeated on it.
#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>
#include <Eigen/UmfPackSupport>

namespace heart {

class SparseCholesky {
 public:
  // CHOLMOD's own messages are silenced: a matrix that is not positive definite is reported
  // through try_factorize or a RuntimeError.
  SparseCholesky();
  void analyze(const Eigen::SparseMatrix<double>& A);
  // RuntimeError if A is not positive definite.
  void factorize(const Eigen::SparseMatrix<double>& A);
  // false if A is not positive definite (the caller can fall back to another factorisation).
  bool try_factorize(const Eigen::SparseMatrix<double>& A, double shift = 0);  // A + shift I
  // Nonzeros of L and flops of one factorisation, from the symbolic analysis.
  double factor_nonzeros() { return llt_.cholmod().lnz; }
  double factor_flops() { return llt_.cholmod().fl; }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  bool analyzed() const { return analyzed_; }

 private:
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> llt_;
  bool analyzed_ = false;
};

// Sparse LU with UMFPACK for non-symmetric systems (follower loads on open faces). The pattern
// is analysed once; numeric factorisations are repeated on it.
class SparseLU {
 public:
  // UMFPACK's symmetric strategy: the tangents it sees are symmetric in pattern and nearly
  // symmetric in value, for which ordering A + A' and preferring diagonal pivots fills less.
  SparseLU() { lu_.umfpackControl()(UMFPACK_STRATEGY) = UMFPACK_STRATEGY_SYMMETRIC; }
  void analyze(const Eigen::SparseMatrix<double>& A);
  void factorize(const Eigen::SparseMatrix<double>& A);  // RuntimeError if singular
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  bool analyzed() const { return analyzed_; }

 private:
  Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu_;
  bool analyzed_ = false;
};

}  // namespace heart
