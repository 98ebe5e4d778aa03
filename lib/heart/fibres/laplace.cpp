#include "heart/fibres/laplace.h"

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include "heart/core/error.h"
#include "heart/linalg/sparse_cholesky.h"

namespace heart {
namespace {

// Gradients of the four P1 shape functions of a tet (rows), and its volume.
Eigen::Matrix<double, 4, 3> shape_gradients(const TetMesh& m, const Tetrahedron& t,
                                            double& volume) {
  Eigen::Matrix3d J;
  for (int k = 0; k < 3; ++k) J.col(k) = m.points.col(t[k + 1]) - m.points.col(t[0]);
  volume = std::abs(J.determinant()) / 6;
  const Eigen::Matrix3d Jit = J.inverse().transpose();
  Eigen::Matrix<double, 4, 3> G;
  for (int k = 0; k < 3; ++k) G.row(k + 1) = Jit.col(k).transpose();
  G.row(0) = -(G.row(1) + G.row(2) + G.row(3));
  return G;
}

}  // namespace

std::vector<double> solve_laplace(const TetMesh& m, const std::vector<std::pair<int, double>>& bc) {
  const int n = static_cast<int>(m.points.cols());
  std::vector<double> fixed(n, 0);
  std::vector<char> is_fixed(n, 0);
  for (const auto& [v, value] : bc) fixed[v] = value, is_fixed[v] = 1;
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  for (const auto& t : m.tets) {
    double vol;
    const auto G = shape_gradients(m, t, vol);
    const Eigen::Matrix4d Ke = vol * G * G.transpose();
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
    double vol;
    const auto G = shape_gradients(m, t, vol);
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int a = 0; a < 4; ++a) g += phi[t[a]] * G.row(a).transpose();
    out.push_back(g);
  }
  return out;
}

}  // namespace heart
