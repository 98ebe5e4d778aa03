#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "heart/core/error.h"
#include "heart/linalg/half_precision.h"
#include "heart/linalg/supernodal_ldl.h"

using namespace heart;

namespace {
// The saddle-point form of a penalised grid problem, as the nodal-pressure tangent has it:
// [A C'; C -I] with A a 3-D grid Laplacian (n^3 nodes) plus shift on its diagonal, and one
// "pressure" per grid cell coupled to the cell's 8 corners with random weights.
struct SaddlePoint {
  Eigen::SparseMatrix<double> M, condensed;
  int displacements = 0, pressures = 0;
};

SaddlePoint saddle_point(int n, double shift, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> weight(0.2, 1.0);
  const int nu = n * n * n, cells = (n - 1) * (n - 1) * (n - 1);
  auto node = [n](int i, int j, int k) { return i + n * (j + n * k); };
  std::vector<Eigen::Triplet<double>> a, c;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int p = node(i, j, k);
        a.emplace_back(p, p, 6 + shift);
        if (i + 1 < n)
          a.emplace_back(p, node(i + 1, j, k), -1), a.emplace_back(node(i + 1, j, k), p, -1);
        if (j + 1 < n)
          a.emplace_back(p, node(i, j + 1, k), -1), a.emplace_back(node(i, j + 1, k), p, -1);
        if (k + 1 < n)
          a.emplace_back(p, node(i, j, k + 1), -1), a.emplace_back(node(i, j, k + 1), p, -1);
      }
  int q = 0;
  for (int k = 0; k + 1 < n; ++k)
    for (int j = 0; j + 1 < n; ++j)
      for (int i = 0; i + 1 < n; ++i, ++q)
        for (int corner = 0; corner < 8; ++corner)
          c.emplace_back(q, node(i + (corner & 1), j + (corner >> 1 & 1), k + (corner >> 2)),
                         3 * weight(rng));
  Eigen::SparseMatrix<double> A(nu, nu), C(cells, nu);
  A.setFromTriplets(a.begin(), a.end());
  C.setFromTriplets(c.begin(), c.end());
  SaddlePoint sp;
  sp.displacements = nu;
  sp.pressures = cells;
  sp.condensed = A + Eigen::SparseMatrix<double>(C.transpose() * C);
  std::vector<Eigen::Triplet<double>> m;
  for (int j = 0; j < nu; ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it)
      m.emplace_back(it.row(), j, it.value());
  for (int j = 0; j < nu; ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(C, j); it; ++it) {
      m.emplace_back(nu + it.row(), j, it.value());
      m.emplace_back(j, nu + it.row(), it.value());
    }
  for (int i = 0; i < cells; ++i) m.emplace_back(nu + i, nu + i, -1.0);
  sp.M.resize(nu + cells, nu + cells);
  sp.M.setFromTriplets(m.begin(), m.end());
  sp.M.makeCompressed();
  return sp;
}

// solve is good to `accuracy` only (it is not double precision), and `steps` steps of
// iterative refinement on it recover double precision's accuracy.
template <class Solve>
void expect_single_precision_refines(const Solve& solve, const Eigen::SparseMatrix<double>& M,
                                     int steps, double accuracy = 1e-4) {
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(M.rows(), -1, 2);
  const Eigen::VectorXd b = M * x;
  Eigen::VectorXd y = solve(b);
  const double first = (y - x).norm() / x.norm();
  EXPECT_GT(first, 1e-12);
  EXPECT_LT(first, accuracy);
  for (int k = 0; k < steps; ++k) y += solve(b - M * y);
  EXPECT_LT((y - x).norm(), 1e-11 * x.norm());
}

int negative_eigenvalues(const Eigen::SparseMatrix<double>& M) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig{Eigen::MatrixXd(M)};
  return static_cast<int>((eig.eigenvalues().array() < 0).count());
}
}  // namespace

// The u part of the saddle-point solve is the condensed system's solution, and the negative
// pivots are the pressures: the condensed matrix is positive definite. 16^3 nodes: supernodes
// wider than a panel, so the blocked path runs.
TEST(SupernodalLDL, SolvesTheSaddlePointAndCountsItsInertia) {
  const SaddlePoint sp = saddle_point(16, 0.1);
  SupernodalLDL ldl;
  ldl.analyze(sp.M);
  const auto r = ldl.factorize(sp.M);
  ASSERT_FALSE(r.breakdown);
  EXPECT_EQ(r.negative_pivots, sp.pressures);
  const int n = sp.displacements + sp.pressures;
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -1, 2);
  const Eigen::VectorXd b = sp.M * x;
  EXPECT_LT((ldl.solve(b) - x).norm(), 1e-10 * x.norm());

  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd f = Eigen::VectorXd::LinSpaced(sp.displacements, 1, 3);
  rhs.head(sp.displacements) = f;
  const Eigen::VectorXd u = ldl.solve(rhs).head(sp.displacements);
  EXPECT_LT((sp.condensed * u - f).norm(), 1e-10 * f.norm());
  // A positive definite matrix has no negative pivot.
  SupernodalLDL condensed;
  Eigen::SparseMatrix<double> K = sp.condensed;
  K.makeCompressed();
  EXPECT_EQ(condensed.factorize(K).negative_pivots, 0);
}

// The single-precision solve (a preconditioner) is the double one to single precision's
// accuracy on a well-conditioned matrix, and a few steps of iterative refinement on it recover
// the double-precision solution; without a factor it refuses.
// With half-precision solves (where the CPU has them), binary16's accuracy and a few more
// steps of refinement.
TEST(SupernodalLDL, SinglePrecisionSolvePreconditions) {
  const SaddlePoint sp = saddle_point(12, 0.1);
  SupernodalLDL ldl;
  EXPECT_THROW(ldl.solve_single(Eigen::VectorXd::Ones(sp.M.rows())), RuntimeError);
  ASSERT_FALSE(ldl.factorize(sp.M).breakdown);
  ldl.set_half_solves(false);
  EXPECT_FALSE(ldl.half_solves());
  expect_single_precision_refines([&](const Eigen::VectorXd& b) { return ldl.solve_single(b); },
                                  sp.M, 4);
  ldl.set_half_solves(true);
  if (!half::available()) GTEST_SKIP() << "no AVX2/FMA/F16C: half-precision solves not tried";
  EXPECT_TRUE(ldl.half_solves());
  expect_single_precision_refines([&](const Eigen::VectorXd& b) { return ldl.solve_single(b); },
                                  sp.M, 6, 5e-3);
}

// Factorised in single precision: the same inertia as in double (Sylvester's count, also for
// indefinite A, and through the blocked path at 16^3), a solve good to single precision, and
// iterative refinement on it recovering the double-precision solution.
TEST(SupernodalLDL, SinglePrecisionFactorKeepsTheInertia) {
  for (double shift : {-5.5, -6.5, -7.5}) {
    const SaddlePoint sp = saddle_point(6, shift, 3);
    SupernodalLDL ldl;
    const auto r = ldl.factorize(sp.M, 0, 0, true);
    ASSERT_FALSE(r.breakdown) << shift;
    EXPECT_TRUE(ldl.single());
    EXPECT_EQ(r.negative_pivots, negative_eigenvalues(sp.M)) << shift;
  }
  const SaddlePoint sp = saddle_point(16, 0.1);
  SupernodalLDL ldl;
  const auto r = ldl.factorize(sp.M, 0, 0, true);
  ASSERT_FALSE(r.breakdown);
  EXPECT_EQ(r.negative_pivots, sp.pressures);
  // The solve in the factor's precision, half where the CPU has it.
  const double accuracy = ldl.half_solves() ? 5e-3 : 1e-4;
  expect_single_precision_refines([&](const Eigen::VectorXd& b) { return ldl.solve(b); }, sp.M,
                                  ldl.half_solves() ? 7 : 5, accuracy);
  // A double-precision factorisation after it is double again.
  ldl.factorize(sp.M);
  EXPECT_FALSE(ldl.single());
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(sp.M.rows(), -1, 2);
  EXPECT_LT((ldl.solve(sp.M * x) - x).norm(), 1e-10 * x.norm());
}

// The subtrees run on threads: factorising again gives the same bits.
TEST(SupernodalLDL, RepeatsExactly) {
  const SaddlePoint sp = saddle_point(14, 0.1, 5);
  SupernodalLDL ldl;
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(sp.M.rows(), -1, 2);
  ldl.factorize(sp.M);
  const Eigen::VectorXd x = ldl.solve(b);
  for (int repeat = 0; repeat < 5; ++repeat) {
    ldl.factorize(sp.M);
    EXPECT_EQ((ldl.solve(b) - x).cwiseAbs().maxCoeff(), 0.0);
  }
}

// Sylvester's law: the negative pivots count M's negative eigenvalues, also when A is
// indefinite and the condensed matrix is not positive definite.
TEST(SupernodalLDL, NegativePivotsCountNegativeEigenvalues) {
  for (double shift : {-5.5, -6.5, -7.5}) {
    const SaddlePoint sp = saddle_point(6, shift, 3);
    SupernodalLDL ldl;
    const auto r = ldl.factorize(sp.M);
    ASSERT_FALSE(r.breakdown) << shift;
    EXPECT_EQ(r.negative_pivots, negative_eigenvalues(sp.M)) << shift;
    EXPECT_GT(r.negative_pivots, sp.pressures) << shift;
    const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(sp.M.rows(), -1, 2);
    EXPECT_LT((ldl.solve(sp.M * x) - x).norm(), 1e-8 * x.norm()) << shift;
  }
}

// A shift on the leading unknowns is M + shift I there, on one analysis.
TEST(SupernodalLDL, ShiftsTheLeadingUnknowns) {
  const SaddlePoint sp = saddle_point(8, -7.5, 2);
  SupernodalLDL ldl;
  ldl.analyze(sp.M);
  EXPECT_GT(ldl.factorize(sp.M).negative_pivots, sp.pressures);
  const auto r = ldl.factorize(sp.M, 8.0, sp.displacements);
  EXPECT_EQ(r.negative_pivots, sp.pressures);
  Eigen::SparseMatrix<double> shifted = sp.M;
  for (int j = 0; j < sp.displacements; ++j) shifted.coeffRef(j, j) += 8.0;
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(sp.M.rows(), -1, 2);
  EXPECT_LT((ldl.solve(shifted * x) - x).norm(), 1e-10 * x.norm());
}

TEST(SupernodalLDL, ReportsAVanishingPivot) {
  Eigen::SparseMatrix<double> M(2, 2);
  M.insert(0, 0) = 0;
  M.insert(0, 1) = 1;
  M.insert(1, 0) = 1;
  M.insert(1, 1) = 0;
  M.makeCompressed();
  SupernodalLDL ldl;
  EXPECT_TRUE(ldl.factorize(M).breakdown);
}

// The half-precision kernels against float triangular solves on dense blocks of every shape
// the panels of four meet: remainders of 1-3 columns, no rows below, rows not a multiple of 8,
// and columns of very different magnitudes (the scale per column).
TEST(HalfPrecision, BlockSolvesMatchSinglePrecision) {
  if (!half::available()) GTEST_SKIP() << "no AVX2/FMA/F16C";
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int cols : {1, 3, 4, 5, 8, 11, 17})
    for (int below : {0, 1, 7, 8, 23}) {
      const int rows = cols + below;
      Eigen::MatrixXf L = Eigen::MatrixXf::Zero(rows, cols);
      for (int j = 0; j < cols; ++j) {
        const float magnitude = std::pow(10.0f, float(j % 5) - 2);
        for (int i = j; i < rows; ++i) L(i, j) = magnitude * (i == j ? 2 + u(rng) : 0.3f * u(rng));
      }
      Eigen::MatrixXf stored = L;
      for (int j = 0; j < cols; ++j)  // above the diagonal: whatever the factorisation left
        for (int i = 0; i < j; ++i) stored(i, j) = 1e30f;
      std::vector<std::uint16_t> h(static_cast<size_t>(rows) * cols);
      std::vector<float> scale(cols);
      half::compress(rows, cols, stored.data(), h.data(), scale.data());
      const Eigen::VectorXf b = Eigen::VectorXf::LinSpaced(cols, 1, 2);
      const auto L11 = L.topRows(cols).triangularView<Eigen::Lower>();
      const Eigen::VectorXf y = L11.solve(b);
      const Eigen::VectorXf t = L.bottomRows(below) * y;
      Eigen::VectorXf yh = b, th(below);
      half::forward(cols, below, h.data(), scale.data(), yh.data(), th.data());
      EXPECT_LT((yh - y).norm(), 3e-3 * y.norm()) << cols << " " << below;
      if (below > 0) {
        EXPECT_LT((th - t).norm(), 3e-3 * t.norm()) << cols << " " << below;
      }
      const Eigen::VectorXf tb = Eigen::VectorXf::LinSpaced(below, -1, 1);
      const Eigen::VectorXf x = L11.transpose().solve(b - L.bottomRows(below).transpose() * tb);
      Eigen::VectorXf xh = b;
      half::backward(cols, below, h.data(), scale.data(), tb.data(), xh.data());
      EXPECT_LT((xh - x).norm(), 3e-3 * x.norm()) << cols << " " << below;
    }
}
