// Prints the Cholesky factor's size and flops (CHOLMOD's symbolic analysis, the ordering it
// picks) for three tangent patterns on one tetrahedral mesh, all nodes free:
//  - plain P1: 3 displacement dofs per node, coupled over each node's 1-ring;
//  - nodal pressure (heartcal's solid): the same dofs, coupled over 2-rings (each node's
//    volume gradient spans its patch);
//  - mixed u-p (a P1-P1 or MINI element with nodal pressure unknowns, bubbles condensed):
//    4 dofs per node over the 1-ring. Its matrix is a saddle point, which needs LDL' or LU;
//    the LL' figures are the lower bound of that cost.
// Usage: factor_fill mesh.vtu   (run by bench/factor_fill.sh)
#include <cstdio>
#include <set>
#include <vector>

#include "heart/io/vtk_files.h"
#include "heart/linalg/sparse_cholesky.h"

namespace {

using Graph = std::vector<std::set<int>>;

// The scalar pattern with `dofs` unknowns per node of the node graph, and a dominant diagonal
// (the analysis only reads the pattern; the values keep Eigen's wrapper content).
Eigen::SparseMatrix<double> expand(const Graph& g, int dofs) {
  std::vector<Eigen::Triplet<double>> t;
  for (int a = 0; a < static_cast<int>(g.size()); ++a)
    for (int b : g[a])
      for (int i = 0; i < dofs; ++i)
        for (int j = 0; j < dofs; ++j)
          t.emplace_back(dofs * a + i, dofs * b + j, a == b && i == j ? 1e3 : 1e-3);
  const auto n = static_cast<Eigen::Index>(dofs * g.size());
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

void report(const char* name, const Graph& g, int dofs) {
  const Eigen::SparseMatrix<double> A = expand(g, dofs);
  heart::SparseCholesky llt;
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
    const heart::TetMesh mesh = heart::io::read_tet_mesh(argv[1]);
    const auto nn = static_cast<std::size_t>(mesh.points.cols());
    Graph ring1(nn), ring2(nn);
    for (const auto& t : mesh.tets)
      for (int a : t)
        for (int b : t) ring1[a].insert(b);
    // Node n's volume couples its whole patch (ring1[n]) with itself.
    for (std::size_t n = 0; n < nn; ++n)
      for (int a : ring1[n]) ring2[a].insert(ring1[n].begin(), ring1[n].end());
    std::printf("%zu tetrahedra, %zu nodes\n", mesh.tets.size(), nn);
    std::printf("%-15s %9s %12s %12s %12s\n", "pattern", "unknowns", "A_nnz", "L_nnz", "flops");
    report("plain_P1", ring1, 3);
    report("nodal_pressure", ring2, 3);
    report("mixed_u_p", ring1, 4);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "factor_fill: %s\n", e.what());
    return 2;
  }
}
