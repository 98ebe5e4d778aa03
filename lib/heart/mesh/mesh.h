#pragma once
// The mesh value types every stage exchanges. Coordinates are in metres inside the library
// (files hold mm; heart/io converts). Arrays are stored as doubles with their component count.
#include <Eigen/Core>

#include <array>
#include <map>
#include <string>
#include <vector>

namespace heart {

using Points = Eigen::Matrix3Xd;
using Triangle = std::array<int, 3>;
using Tetrahedron = std::array<int, 4>;

struct DataArray {
  int components = 1;
  bool integer = false;  // written as Int32 rather than Float64
  std::vector<double> values;

  std::size_t tuples() const { return components ? values.size() / components : 0; }
};

using ArrayMap = std::map<std::string, DataArray>;

struct TetMesh {
  Points points;
  std::vector<Tetrahedron> tets;
  ArrayMap point_data, cell_data;
};

struct SurfaceMesh {
  Points points;
  std::vector<Triangle> triangles;
  ArrayMap point_data, cell_data;
};

// The distinct node indices of a set of triangles, sorted.
std::vector<int> unique_nodes(const std::vector<Triangle>& triangles);

// InputError naming `source` unless every tetrahedron has a positive volume (flat: below 1e-12
// of its longest edge cubed); `ordering` says which node order was expected.
void require_positive_tets(const TetMesh& mesh, const std::string& source,
                           const std::string& ordering);

// The array `name` with the expected number of components and tuples; InputError naming
// `source` and the array otherwise.
const DataArray& require_array(const ArrayMap& arrays, const std::string& name, int components,
                               std::size_t tuples, const std::string& source);

// The point array displacement_mm (in mm, the files' unit) of the positions x (m) from the
// reference positions, as the deformed meshes of heart-simulate carry it; and back: the
// positions a mesh file's displacement_mm gives (InputError naming `source` if the array is
// missing or does not fit the reference).
DataArray displacement_mm(const Points& reference, const Points& x);
Points displaced_points(const Points& reference, const ArrayMap& point_data,
                        const std::string& source);

// The triangles of a surfaces.vtp with cell tag `tag`, in the volume mesh's numbering (through
// the point array mesh_point_id); empty if none has the tag. InputError naming `source` for a
// missing array or an id that is not one of the mesh's `mesh_points` points.
std::vector<Triangle> tagged_mesh_triangles(const SurfaceMesh& surfaces, int tag,
                                            Eigen::Index mesh_points, const std::string& source);

}  // namespace heart
