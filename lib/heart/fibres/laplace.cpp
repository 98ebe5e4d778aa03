#include "heart/fibres/laplace.h"

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <cmath>

#include "heart/core/error.h"
#include "heart/linalg/sparse_cholesky.h"
#include "heart/mesh/tet_mesh_ops.h"

namespace heart {

std::vector<double> solve_laplace(const TetMesh& m, const std::vector<std::pair<int, double>>& bc) {
  const int n = static_cast<int>(m.points.cols());
  std::vector<double> fixed(n, 0);
  std::vector<char> is_fixed(n, 0);
  for (const auto& [v, value] : bc) fixed[v] = value, is_fixed[v] = 1;
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  for (const auto& t : m.tets) {
    const TetGeometry g = tet_geometry(cell_positions(m.points, t));
    const Eigen::Matrix4d Ke = std::abs(g.volume) * g.grad * g.grad.transpose();
    for (int a = 0; a < 4; ++a) {
      if (is_fixed[t[a]]) continue;
      for (int b = 0; b < 4; ++b) {
        if (is_fixed[t[b]])
          rhs[t[a]] -= Ke(a, b) * fixed[t[b]];
        else
          trip.emplace_back(t[a], t[b], Ke(a, b));
      }
    }
  }
  for (int v = 0; v < n; ++v)
    if (is_fixed[v]) trip.emplace_back(v, v, 1.0), rhs[v] = fixed[v];
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(trip.begin(), trip.end());
  SparseCholesky solver;
  solver.factorize(A);
  const Eigen::VectorXd x = solver.solve(rhs);
  return std::vector<double>(x.data(), x.data() + n);
}

std::vector<Eigen::Vector3d> cell_gradients(const TetMesh& m, const std::vector<double>& phi) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(m.tets.size());
  for (const auto& t : m.tets) {
    const Eigen::Matrix<double, 4, 3> G = tet_geometry(cell_positions(m.points, t)).grad;
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int a = 0; a < 4; ++a) g += phi[t[a]] * G.row(a).transpose();
    out.push_back(g);
  }
  return out;
}

}  // namespace heart
