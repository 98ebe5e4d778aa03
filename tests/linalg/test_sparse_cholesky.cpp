#include <dlfcn.h>
#include <gtest/gtest.h>

#include "heart/core/error.h"
#include "heart/linalg/blas.h"
#include "heart/linalg/sparse_cholesky.h"

using namespace heart;

namespace {
// 1-D Laplacian with Dirichlet ends (tridiagonal 2, -1).
Eigen::SparseMatrix<double> laplacian(int n, double shift = 0) {
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 2 + shift);
    if (i + 1 < n) t.emplace_back(i, i + 1, -1), t.emplace_back(i + 1, i, -1);
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}
}  // namespace

TEST(SparseCholesky, SolvesAndRefactorisesOnOnePattern) {
  const int n = 200;
  SparseCholesky solver;
  for (double shift : {0.0, 0.5}) {
    const auto A = laplacian(n, shift);
    solver.factorize(A);
    const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -1, 1);
    EXPECT_LT((solver.solve(A * x) - x).norm(), 1e-9 * x.norm());
  }
}

TEST(SparseCholesky, LeavesBlasOnOneThreadOutsideFactorisations) {
  using GetThreads = int (*)();
  const auto get = reinterpret_cast<GetThreads>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  ASSERT_NE(get, nullptr) << "not OpenBLAS: " << blas_library();
  SparseCholesky solver;
  EXPECT_EQ(get(), 1);
  solver.factorize(laplacian(300));
  EXPECT_EQ(get(), 1);
  EXPECT_FALSE(solver.try_factorize(laplacian(300, -3)));
  EXPECT_EQ(get(), 1);
  SparseLU lu;
  lu.factorize(laplacian(300));
  EXPECT_EQ(get(), 1);
}

TEST(SparseCholesky, IndefiniteMatrixFailsClearly) {
  SparseCholesky solver;
  EXPECT_THROW(solver.factorize(laplacian(10, -3)), RuntimeError);
}

TEST(SparseCholesky, RunsOnOpenBlas) {
  // The reference BLAS factorises about 10x slower; scripts/install-deps.sh selects OpenBLAS.
  EXPECT_NE(blas_library().find("openblas"), std::string::npos) << blas_library();
}
