#pragma once
// Quadratic (10-node) tetrahedra on a linear mesh's cells: the vertices keep their numbers and
// every edge gets a node at its midpoint. The cells stay straight-sided (affine), as FEniCS's
// P2 spaces are on a linear mesh, so the geometry is the linear mesh's.
#include <array>
#include <cstdint>
#include <vector>

#include "heart/mesh/mesh.h"

namespace heart {

using QuadraticTet = std::array<int, 10>;      // VTK order: vertices 0-3, edges 01 12 02 03 13 23
using QuadraticTriangle = std::array<int, 6>;  // vertices a b c, edges ab bc ca

struct QuadraticMesh {
  Points points;  // the vertices (0 .. vertices - 1), then the edge nodes
  int vertices = 0;
  std::vector<QuadraticTet> cells;
  std::vector<std::pair<std::uint64_t, int>> edges;  // sorted (edge key, node)

  // The node on the edge between vertices a and b; -1 if no cell has that edge.
  int edge_node(int a, int b) const;
  QuadraticTriangle triangle(const Triangle& t) const;  // -1 entries if t is not on the mesh
};

// The edge nodes are numbered in the order the cells first meet their edges.
QuadraticMesh quadratic_mesh(const TetMesh& mesh);

// Positions of every node from the vertices' (3 x vertices): edge nodes at the midpoints.
Points quadratic_positions(const QuadraticMesh& mesh, const Points& vertices);

}  // namespace heart
