#pragma once
// Cavity volume from an open endocardial surface (paper, Appendix B.1, eq. 9): every opening
// (valve ring) is closed by a fan of triangles to the ring's barycentre C_n, and the volume is
// the sum of signed tetrahedra of the closed surface.
//
// Orientation convention: triangles are ordered so that their normals point out of the cavity
// (into the myocardium), which makes the volume positive; each ring runs in the direction of
// its triangles' boundary edges, and the closing triangle of edge (Q_k -> Q_k+1) is
// (Q_k+1, Q_k, C_n). heart::repair_surface produces this orientation from any input.
//
// The gradient G = dV/dx and the Hessian are exact derivatives of that closed-surface formula,
// including the moving barycentres (which the paper's eq. 10 leaves out). Since C_n is the
// mean of its ring's nodes, its derivative spreads evenly over them.
#include <Eigen/Sparse>

#include <functional>
#include <vector>

#include "heart/mesh/mesh.h"

namespace heart {

struct Cavity {
  std::vector<Triangle> triangles;      // indices into the point array; normals out of the cavity
  std::vector<std::vector<int>> rings;  // ordered closed loops (first node not repeated)
  // Quadratic (6-node) surfaces, as quadratic tetrahedra have them; empty for linear ones. Per
  // triangle its edge nodes (ab, bc, ca), and per ring, the node of each ring edge Q_k -> Q_k+1.
  // The rings are closed by quadratic fan triangles with straight spokes to the barycentre of
  // the ring's vertices Q_k; V = 1/3 sum of the integrals of x . n dA over the closed surface,
  // by a rule exact for it (degree 4).
  std::vector<std::array<int, 3>> edge_nodes;
  std::vector<std::vector<int>> ring_edge_nodes;
  bool quadratic() const { return !edge_nodes.empty(); }
};

// The quadratic version of a linear cavity on `mesh`'s vertices (edge nodes from the mesh).
struct QuadraticMesh;
Cavity quadratic_cavity(const Cavity& linear, const QuadraticMesh& mesh);

double cavity_volume(const Cavity& cavity, const Points& x);

// dV/dx as a vector of size 3 * x.cols() (x, y, z of node 0, then node 1, ...).
Eigen::VectorXd cavity_volume_gradient(const Cavity& cavity, const Points& x);

// d2V/dx2, 3N x 3N, symmetric.
Eigen::SparseMatrix<double> cavity_volume_hessian(const Cavity& cavity, const Points& x);

// The same Hessian as 3 x 3 node blocks add(i, j, B), a pair possibly more than once: for
// assembling it straight into a block matrix, without a sparse matrix in between.
void for_each_volume_hessian_block(
    const Cavity& cavity, const Points& x,
    const std::function<void(int, int, const Eigen::Matrix3d&)>& add);

}  // namespace heart
