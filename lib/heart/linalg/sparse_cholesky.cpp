#include "heart/linalg/sparse_cholesky.h"

#include <dlfcn.h>

#include "heart/core/error.h"

extern "C" void dgemm_(const char*, const char*, const int*, const int*, const int*, const double*,
                       const double*, const int*, const double*, const int*, const double*, double*,
                       const int*);

namespace heart {

void SparseCholesky::analyze(const Eigen::SparseMatrix<double>& A) {
  llt_.analyzePattern(A);
  analyzed_ = true;
}

void SparseCholesky::factorize(const Eigen::SparseMatrix<double>& A) {
  if (!analyzed_) analyze(A);
  llt_.factorize(A);
  if (llt_.info() != Eigen::Success)
    fail_runtime("CHOLMOD factorisation failed: the matrix is not positive definite");
}

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& b) const {
  Eigen::VectorXd x = llt_.solve(b);
  if (llt_.info() != Eigen::Success) fail_runtime("CHOLMOD solve failed");
  return x;
}

std::string blas_library() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&dgemm_), &info) && info.dli_fname) {
    char resolved[4096];
    if (realpath(info.dli_fname, resolved)) return resolved;
    return info.dli_fname;
  }
  return "unknown";
}

}  // namespace heart
