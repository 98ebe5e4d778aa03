// Prints the Cholesky factor's size and flops (CHOLMOD's symbolic analysis, the ordering it
// picks) for three tangent patterns on one tetrahedral mesh, all nodes free:
//  - plain P1: the solid's tangent with the element volume treatment (1-ring);
//  - nodal pressure (heartcal's solid): the solid's tangent with the nodal treatment, its
//    patch terms included (2-ring);
//  - mixed u-p (a P1-P1 or MINI element with nodal pressure unknowns, bubbles condensed):
//    plain P1's node graph with 4 dofs per node. Its matrix is a saddle point, which needs
//    LDL' or LU; the LL' figures are the lower bound of that cost.
// Usage: factor_fill mesh.vtu   (run by bench/factor_fill.sh)
#include <cstdio>
#include <memory>
#include <vector>

#include "heart/io/vtk_files.h"
#include "heart/linalg/sparse_cholesky.h"
#include "heart/mech/solid.h"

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

void report(const char* name, const Eigen::SparseMatrix<double>& A) {
  SparseCholesky llt;
  llt.analyze(A);
  std::printf("%-15s %9ld %12.3g %12.3g %12.3g\n", name, static_cast<long>(A.rows()),
              static_cast<double>(A.nonZeros()), llt.factor_nonzeros(), llt.factor_flops());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: factor_fill mesh.vtu\n");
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
  } catch (const std::exception& e) {
    std::fprintf(stderr, "factor_fill: %s\n", e.what());
    return 2;
  }
}
