#pragma once
// P1 finite-element Laplace problems on tetrahedral meshes, solved with CHOLMOD.
#include <vector>

#include "heart/mesh/mesh.h"

namespace heart {

// Solves div grad phi = 0 with phi = value on the given nodes (and natural conditions
// elsewhere); returns nodal values. RuntimeError if the system cannot be factorised.
std::vector<double> solve_laplace(const TetMesh& mesh,
                                  const std::vector<std::pair<int, double>>& dirichlet);

// Gradient of a P1 field in each cell.
std::vector<Eigen::Vector3d> cell_gradients(const TetMesh& mesh, const std::vector<double>& phi);

}  // namespace heart
