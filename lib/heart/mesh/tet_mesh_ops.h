#pragma once
// Small geometric operations on tetrahedral meshes shared by the stages.
#include <map>
#include <vector>

#include <Eigen/Core>

#include "heart/mesh/mesh.h"

namespace heart {

double signed_volume(const Points& x, const Tetrahedron& t);

// The positions x of a tetrahedron's four vertices, as columns.
Eigen::Matrix<double, 3, 4> cell_positions(const Points& x, const Tetrahedron& t);

// A straight-sided tetrahedron with vertices X (columns): the gradients of its barycentric
// coordinates (rows; the same whatever the orientation) and its signed volume.
struct TetGeometry {
  Eigen::Matrix<double, 4, 3> grad;
  double volume;
};
TetGeometry tet_geometry(const Eigen::Matrix<double, 3, 4>& X);

// The cell of `tets` that holds point p and p's barycentric coordinates in it; where no cell
// holds it, the cell whose smallest barycentric coordinate is largest (the nearest, for a
// point just outside a curved boundary). `outside` is then that coordinate's deficit (> 0).
struct PointLocation {
  int cell = -1;
  Eigen::Vector4d weights = Eigen::Vector4d::Zero();
  double outside = 0;
};
PointLocation locate_point(const Points& x, const std::vector<Tetrahedron>& tets,
                           const Eigen::Vector3d& p);

// Swaps two vertices of every negatively oriented tetrahedron.
void orient_positively(const Points& x, std::vector<Tetrahedron>& tets);

struct BoundaryFace {
  Triangle tri;  // ordered so that its normal points out of the mesh
  int tet;       // the tetrahedron it bounds
};
// Faces that belong to exactly one tetrahedron, in a deterministic order.
std::vector<BoundaryFace> boundary_faces(const TetMesh& mesh);

// Per node of some boundary triangles of the mesh: a third of the adjacent areas, and the
// area-weighted normal oriented out of the mesh (whatever the triangles' own winding), for
// boundary conditions given per unit area.
struct NodeAreas {
  std::vector<int> nodes;
  std::vector<double> area;             // m^2
  std::vector<Eigen::Vector3d> normal;  // unit
};
NodeAreas node_areas(const TetMesh& mesh, const std::vector<Triangle>& triangles);
// The triangle's nodes in increasing order: the key of a face whatever its winding.
Triangle sorted_nodes(Triangle t);
// The mesh's boundary faces by their sorted nodes, each wound with its normal out of the mesh.
std::map<Triangle, Triangle> boundary_by_nodes(const TetMesh& mesh);
// The triangles wound with their normal out of the mesh, those on its boundary; the rest as
// they are.
std::vector<Triangle> outward(const TetMesh& mesh, std::vector<Triangle> triangles);

// Where two parts of a mesh touch only along an edge (the edge is on four or more boundary
// faces), removes the tetrahedra of all but the largest face-connected fan around that edge,
// until the boundary is edge-manifold; then drops unused points. Returns the number of
// tetrahedra removed. Cell arrays follow the kept cells.
std::size_t remove_pinches(TetMesh& mesh);

// Keeps the largest face-connected set of tetrahedra and drops the rest (islands a mesher
// leaves where thin walls or stair-cased labels break off), then the unused points. Returns
// the number of tetrahedra removed. Cell and point arrays follow.
std::size_t remove_islands(TetMesh& mesh);

// A surface of the given mesh triangles, with its own compact point numbering and the point
// array mesh_point_id (index into the mesh), as surfaces.vtp files carry.
SurfaceMesh extract_surface(const Points& mesh_points, const std::vector<Triangle>& triangles);
// The same with the cell array `tag` (one value per triangle).
SurfaceMesh extract_surface(const Points& mesh_points, const std::vector<Triangle>& triangles,
                            const std::vector<int>& tags);

}  // namespace heart
