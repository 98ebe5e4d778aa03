// Prints the Cholesky factor's size and flops (CHOLMOD's symbolic analysis, the ordering it
// picks) for three tangent patterns on one tetrahedral mesh, all nodes free:
//  - plain P1: the solid's tangent with the element volume treatment (1-ring);
//  - nodal pressure (heartcal's solid): the solid's tangent with the nodal treatment, its
//    patch terms included (2-ring);
//  - mixed u-p (a P1-P1 or MINI element with nodal pressure unknowns, bubbles condensed):
//    plain P1's node graph with 4 dofs per node. Its matrix is a saddle point, which needs
//    LDL' or LU; the LL' figures are the lower bound of that cost.
// With --time, also times one numeric factorisation of the nodal-pressure tangent (CHOLMOD
// LL') against the mixed element's saddle-point matrix [A B; B' -C] (A the P1 tangent, B the
// divergence of each cell, C a pressure Laplacian h^2/mu plus the mass over K, as a MINI
// element's condensed bubbles give) by UMFPACK's LU and by CHOLMOD's simplicial LDL'.
// Built with MUMPS (Debian's libmumps-seq-dev, found at configure time), --time also times
// MUMPS's symmetric indefinite LDL' (sequential, METIS ordering) of the same saddle-point
// matrix, and its solve against CHOLMOD's.
// Usage: factor_fill mesh.vtu [--time]   (run by bench/factor_fill.sh)
#include <Eigen/CholmodSupport>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include "heart/core/parallel.h"
#include "heart/core/stopwatch.h"
#include "heart/io/vtk_files.h"
#include "heart/linalg/blas.h"
#include "heart/linalg/sparse_cholesky.h"
#include "heart/linalg/supernodal_ldl.h"
#include "heart/mech/solid.h"

#ifdef HEART_HAVE_MUMPS
#include <dmumps_c.h>
#endif

namespace {

using namespace heart;

// The tangent of the solid at rest, as the solver assembles and factorises it.
Eigen::SparseMatrix<double> solid_tangent(const TetMesh& mesh, mech::VolumeTreatment volume) {
  const mech::Solid solid(
      mesh, std::make_shared<mech::MooneyRivlin>(1e3, 1e3),
      std::vector<Eigen::Matrix3d>(mesh.tets.size(), Eigen::Matrix3d::Identity()), {volume, 1e6});
  mech::BlockPattern pattern(solid.nodes());
  solid.add_pattern(pattern);
  mech::BlockMatrix K(std::move(pattern), std::vector<char>(3 * mesh.points.cols(), 0));
  solid.evaluate(mesh.points, nullptr, &K);
  return K.matrix();
}

// A matrix on 3 dofs per node re-expanded to `dofs` per node on the same node graph, with a
// dominant diagonal (the analysis reads only the pattern).
Eigen::SparseMatrix<double> per_node(const Eigen::SparseMatrix<double>& A3, int dofs) {
  std::vector<Eigen::Triplet<double>> t;
  for (int col = 0; col < A3.outerSize(); col += 3)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A3, col); it; ++it) {
      if (it.row() % 3) continue;  // one entry per node pair
      const int a = static_cast<int>(it.row()) / 3, b = col / 3;
      for (int i = 0; i < dofs; ++i)
        for (int j = 0; j < dofs; ++j)
          t.emplace_back(dofs * a + i, dofs * b + j, a == b && i == j ? 1e3 : 1e-3);
    }
  const Eigen::Index n = A3.rows() / 3 * dofs;
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

// The mixed u-p saddle-point matrix on 4 dofs per node (x, y, z, p), from the P1 tangent A.
Eigen::SparseMatrix<double> saddle_point(const TetMesh& mesh, const Eigen::SparseMatrix<double>& A,
                                         double mu, double K) {
  std::vector<Eigen::Triplet<double>> t;
  const double shift = 1e-6 * A.diagonal().mean();  // the free body's rigid modes
  for (int col = 0; col < A.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, col); it; ++it)
      t.emplace_back(4 * (it.row() / 3) + it.row() % 3, 4 * (col / 3) + col % 3,
                     it.value() + (it.row() == col ? shift : 0));
  for (const auto& tet : mesh.tets) {
    Eigen::Matrix3d D;
    for (int k = 0; k < 3; ++k) D.col(k) = mesh.points.col(tet[k + 1]) - mesh.points.col(tet[0]);
    const double V = std::abs(D.determinant()) / 6, h2 = std::pow(V, 2.0 / 3.0);
    const Eigen::Matrix3d Di = D.inverse();
    Eigen::Matrix<double, 3, 4> g;
    g.col(0) = -Di.transpose() * Eigen::Vector3d::Ones();
    for (int k = 0; k < 3; ++k) g.col(k + 1) = Di.row(k).transpose();
    for (int a = 0; a < 4; ++a)
      for (int q = 0; q < 4; ++q) {
        for (int i = 0; i < 3; ++i) {
          t.emplace_back(4 * tet[a] + i, 4 * tet[q] + 3, V / 4 * g(i, a));
          t.emplace_back(4 * tet[q] + 3, 4 * tet[a] + i, V / 4 * g(i, a));
        }
        t.emplace_back(4 * tet[a] + 3, 4 * tet[q] + 3,
                       -(h2 / mu) * V * g.col(a).dot(g.col(q)) - (a == q ? V / 4 / K : 0));
      }
  }
  Eigen::SparseMatrix<double> M(4 * mesh.points.cols(), 4 * mesh.points.cols());
  M.setFromTriplets(t.begin(), t.end());
  return M;
}

// Seconds of one numeric factorisation (after the analysis; the fastest of `repeats`, as in
// a Newton iteration that refactorises on one pattern) and the relative residual of a solve
// with it.
template <class Solver>
void time_factorisation(const char* name, Solver& solver, const Eigen::SparseMatrix<double>& M,
                        int repeats = 1) {
  solver.analyzePattern(M);
  double seconds = 1e300;
  for (int r = 0; r < repeats; ++r) {
    Stopwatch clock;
    solver.factorize(M);
    seconds = std::min(seconds, clock.seconds());
  }
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(M.rows());
  const Eigen::VectorXd x = solver.solve(b);
  std::printf("%-28s %8.2f s   residual %.1e\n", name, seconds, (M * x - b).norm() / b.norm());
}

// Seconds of a triangular solve pair with a factorisation.
template <class Solver>
double solve_seconds(const Solver& solver, Eigen::Index n) {
  Eigen::VectorXd b = Eigen::VectorXd::Ones(n);
  Stopwatch clock;
  for (int i = 0; i < 10; ++i) b = solver.solve(b);
  return clock.seconds() / 10;
}

// heartcal's supernodal LDL' (heart/linalg/supernodal_ldl.h) behind the Eigen solver calls.
struct SupernodalLDLSolver {
  SupernodalLDL ldl;
  void analyzePattern(const Eigen::SparseMatrix<double>& M) { ldl.analyze(M); }
  bool single_factor = false;  // factorised in single precision (then its solve is too)
  void factorize(const Eigen::SparseMatrix<double>& M) {
    if (ldl.factorize(M, 0, 0, single_factor).breakdown)
      throw std::runtime_error("LDL' broke down");
  }
  bool single = false;  // the single-precision solve that preconditions CG
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const {
    return single ? ldl.solve_single(b) : ldl.solve(b);
  }
};

#ifdef HEART_HAVE_MUMPS
// MUMPS's LDL' of a symmetric matrix (lower triangle given): one analysis, one numeric
// factorisation, one solve, timed apart.
void time_mumps(const char* name, const Eigen::SparseMatrix<double>& M) {
  DMUMPS_STRUC_C id{};
  id.job = -1;
  id.par = 1;
  id.sym = 2;                 // general symmetric (indefinite)
  id.comm_fortran = -987654;  // MUMPS's USE_COMM_WORLD, for the sequential library
  dmumps_c(&id);
  id.icntl[0] = id.icntl[1] = id.icntl[2] = -1;  // no messages
  id.icntl[3] = 0;
  id.icntl[6] = 5;  // METIS
  std::vector<MUMPS_INT> rows, cols;
  std::vector<double> values;
  for (int c = 0; c < M.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(M, c); it; ++it)
      if (it.row() >= c) {
        rows.push_back(static_cast<MUMPS_INT>(it.row() + 1));
        cols.push_back(c + 1);
        values.push_back(it.value());
      }
  id.n = static_cast<MUMPS_INT>(M.rows());
  id.nnz = static_cast<MUMPS_INT8>(values.size());
  id.irn = rows.data();
  id.jcn = cols.data();
  id.a = values.data();
  id.job = 1;
  dmumps_c(&id);
  Stopwatch clock;
  id.job = 2;
  dmumps_c(&id);
  const double factor = clock.seconds();
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(M.rows());
  Eigen::VectorXd x = b;
  id.rhs = x.data();
  clock = Stopwatch();
  id.job = 3;
  dmumps_c(&id);
  const double solve = clock.seconds();
  std::printf("%-28s %8.2f s   residual %.1e   solve %.3f s   %.3g Gflop   status %d\n", name,
              factor, (M * x - b).norm() / b.norm(), solve, id.rinfog[2] / 1e9, id.infog[0]);
  id.job = -2;
  dmumps_c(&id);
}
#endif

void report(const char* name, const Eigen::SparseMatrix<double>& A) {
  SparseCholesky llt;
  llt.analyze(A);
  std::printf("%-15s %9ld %12.3g %12.3g %12.3g\n", name, static_cast<long>(A.rows()),
              static_cast<double>(A.nonZeros()), llt.factor_nonzeros(), llt.factor_flops());
}

}  // namespace

int main(int argc, char** argv) {
  const bool timed = argc == 3 && std::strcmp(argv[2], "--time") == 0;
  if (argc != 2 && !timed) {
    std::fprintf(stderr, "usage: factor_fill mesh.vtu [--time]\n");
    return 2;
  }
  try {
    const TetMesh mesh = io::read_tet_mesh(argv[1]);
    std::printf("%zu tetrahedra, %ld nodes\n", mesh.tets.size(),
                static_cast<long>(mesh.points.cols()));
    std::printf("%-15s %9s %12s %12s %12s\n", "pattern", "unknowns", "A_nnz", "L_nnz", "flops");
    const Eigen::SparseMatrix<double> p1 = solid_tangent(mesh, mech::VolumeTreatment::element);
    report("plain_P1", p1);
    report("nodal_pressure", solid_tangent(mesh, mech::VolumeTreatment::nodal));
    report("mixed_u_p", per_node(p1, 4));
    if (timed) {
      set_blas_threads(thread_count());
      Eigen::SparseMatrix<double> nodal = solid_tangent(mesh, mech::VolumeTreatment::nodal);
      nodal.diagonal().array() += 1e-6 * nodal.diagonal().mean();
      Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> llt;
      time_factorisation("nodal_pressure CHOLMOD LL'", llt, nodal, 3);
      std::printf("%-28s %8.3f s\n", "  its solve", solve_seconds(llt, nodal.rows()));
      const Eigen::SparseMatrix<double> M = saddle_point(mesh, p1, 1e3, 1e6);
      Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu;
      lu.umfpackControl()(UMFPACK_STRATEGY) = UMFPACK_STRATEGY_SYMMETRIC;
      time_factorisation("mixed_u_p UMFPACK LU", lu, M);
      Eigen::CholmodSimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
      time_factorisation("mixed_u_p CHOLMOD LDL'", ldlt, M);
      Eigen::SparseMatrix<double> Mc = M;
      Mc.makeCompressed();
      SupernodalLDLSolver own;
      time_factorisation("mixed_u_p heartcal LDL'", own, Mc, 3);
      std::printf("%-28s %8.3f s\n", "  its solve", solve_seconds(own, Mc.rows()));
      own.single = true;
      const Eigen::VectorXd b = Eigen::VectorXd::Ones(Mc.rows());
      std::printf("%-28s %8.3f s   residual %.1e\n", "  in single precision",
                  solve_seconds(own, Mc.rows()), (Mc * own.solve(b) - b).norm() / b.norm());
      SupernodalLDLSolver single;
      single.single_factor = true;
      time_factorisation("  factorised in single", single, Mc, 3);
#ifdef HEART_HAVE_MUMPS
      time_mumps("mixed_u_p MUMPS LDL'", M);
#else
      std::printf("%-28s not built (install libmumps-seq-dev and reconfigure)\n",
                  "mixed_u_p MUMPS LDL'");
#endif
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "factor_fill: %s\n", e.what());
    return 2;
  }
}
