#pragma once
// Sparse symmetric positive-definite solves with CHOLMOD (supernodal LL', on OpenBLAS), through
// Eigen's CholmodSupport. The symbolic analysis is done once per sparsity pattern; numeric
// factorisations are repeated on it.
#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>

#include <string>

namespace heart {

class SparseCholesky {
 public:
  void analyze(const Eigen::SparseMatrix<double>& A);
  // RuntimeError if A is not positive definite.
  void factorize(const Eigen::SparseMatrix<double>& A);
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  bool analyzed() const { return analyzed_; }

 private:
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> llt_;
  bool analyzed_ = false;
};

// The shared library that provides BLAS's dgemm in this process (for checking that CHOLMOD
// runs on OpenBLAS rather than the reference BLAS).
std::string blas_library();

}  // namespace heart
