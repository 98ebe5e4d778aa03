#include "heart/linalg/sparse_cholesky.h"

#include "heart/core/error.h"
#include "heart/linalg/blas.h"

namespace heart {

SparseCholesky::SparseCholesky() {
  llt_.cholmod().print = 0;
  set_blas_threads(1);
}

void SparseCholesky::analyze(const Eigen::SparseMatrix<double>& A) {
  llt_.analyzePattern(A);
  analyzed_ = true;
}

void SparseCholesky::factorize(const Eigen::SparseMatrix<double>& A) {
  if (!try_factorize(A))
    fail_runtime("CHOLMOD factorisation failed: the matrix is not positive definite");
}

bool SparseCholesky::try_factorize(const Eigen::SparseMatrix<double>& A, double shift) {
  if (!analyzed_) analyze(A);
  llt_.setShift(shift);
  {
    const ParallelBlas blas;
    llt_.factorize(A);
  }
  return llt_.info() == Eigen::Success;
}

void SparseLU::analyze(const Eigen::SparseMatrix<double>& A) {
  lu_.analyzePattern(A);
  analyzed_ = true;
}

void SparseLU::factorize(const Eigen::SparseMatrix<double>& A) {
  if (!analyzed_) analyze(A);
  {
    const ParallelBlas blas;
    lu_.factorize(A);
  }
  if (lu_.info() != Eigen::Success) fail_runtime("UMFPACK factorisation failed: singular matrix");
}

Eigen::VectorXd SparseLU::solve(const Eigen::VectorXd& b) const {
  Eigen::VectorXd x = lu_.solve(b);
  if (lu_.info() != Eigen::Success) fail_runtime("UMFPACK solve failed");
  return x;
}

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& b) const {
  Eigen::VectorXd x = llt_.solve(b);
  if (llt_.info() != Eigen::Success) fail_runtime("CHOLMOD solve failed");
  return x;
}

}  // namespace heart
