#pragma once
// Element quality of tetrahedral meshes and wall thickness of a heart mesh.
#include <vector>

#include "heart/mesh/mesh.h"

namespace heart {

struct MeshQuality {
  std::size_t tets = 0, points = 0;
  double min_dihedral_deg = 180, mean_dihedral_deg = 0, max_dihedral_deg = 0;
  double max_radius_edge = 0;  // circumradius / shortest edge (0.612 for a regular tet)
  std::size_t slivers = 0;     // tetrahedra with a dihedral angle below 10 degrees
  std::size_t inverted = 0;    // non-positive volume
};
MeshQuality mesh_quality(const TetMesh& mesh);

struct Thickness {
  double min = 0, mean = 0, max = 0;  // m
  std::size_t samples = 0;
};
// Distance from each outer-surface vertex to the nearest vertex of the inner surfaces; each
// outer vertex counts for the inner surface nearest to it (so LV and RV walls separate);
// outer vertices on an inner surface (ring nodes) are left out.
std::vector<Thickness> wall_thickness(const Points& x, const std::vector<Triangle>& outer,
                                      const std::vector<std::vector<Triangle>>& inners);

}  // namespace heart

namespace heart {

// Cells through a wall: the fewest mesh edges from a vertex of surface `from` to one of
// surface `to`, over the vertices of `from` that lie on no other surface of `others` and have
// no edge to one (so that rims, where surfaces meet, do not count), and are `counted` (per
// mesh vertex). 0 if none qualifies.
int cells_through(const TetMesh& mesh, const std::vector<Triangle>& from,
                  const std::vector<Triangle>& to,
                  const std::vector<const std::vector<Triangle>*>& others,
                  const std::vector<char>& counted);

}  // namespace heart
