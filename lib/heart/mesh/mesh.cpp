#include "heart/mesh/mesh.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "heart/core/error.h"
#include "heart/core/units.h"

namespace heart {

std::vector<int> unique_nodes(const std::vector<Triangle>& triangles) {
  std::vector<int> v;
  v.reserve(3 * triangles.size());
  for (const auto& t : triangles) v.insert(v.end(), t.begin(), t.end());
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

DataArray displacement_mm(const Points& reference, const Points& x) {
  DataArray u{3, false, {}};
  u.values.reserve(static_cast<std::size_t>(x.size()));
  for (Eigen::Index n = 0; n < x.cols(); ++n)
    for (int k = 0; k < 3; ++k) u.values.push_back((x(k, n) - reference(k, n)) / units::mm);
  return u;
}

Points displaced_points(const Points& reference, const ArrayMap& point_data,
                        const std::string& source) {
  const auto& u = require_array(point_data, "displacement_mm", 3,
                                static_cast<std::size_t>(reference.cols()), source);
  Points x = reference;
  for (Eigen::Index n = 0; n < x.cols(); ++n)
    for (int k = 0; k < 3; ++k) x(k, n) += u.values[3 * n + k] * units::mm;
  return x;
}

std::vector<Triangle> tagged_mesh_triangles(const SurfaceMesh& s, int tag, Eigen::Index mesh_points,
                                            const std::string& source) {
  const auto& tags = require_array(s.cell_data, "tag", 1, s.triangles.size(), source).values;
  const auto& ids = require_array(s.point_data, "mesh_point_id", 1,
                                  static_cast<std::size_t>(s.points.cols()), source)
                        .values;
  std::vector<Triangle> out;
  for (std::size_t f = 0; f < s.triangles.size(); ++f) {
    if (static_cast<int>(tags[f]) != tag) continue;
    Triangle t;
    for (int k = 0; k < 3; ++k) {
      const double id = ids[s.triangles[f][k]];
      if (!(id >= 0 && id < static_cast<double>(mesh_points)))
        fail_input("{}: mesh_point_id {} is not a point of the mesh ({} points)", source, id,
                   mesh_points);
      t[k] = static_cast<int>(id);
    }
    out.push_back(t);
  }
  return out;
}

// Inverted or flat tetrahedra make every stage downstream (volumes, fibres, mechanics) wrong,
// quietly: they are refused where the mesh comes in. Flat: a volume below 1e-12 of the cube of
// its longest edge.
void require_positive_tets(const TetMesh& mesh, const std::string& source,
                           const std::string& ordering) {
  std::size_t inverted = 0, flat = 0, first = 0;
  for (std::size_t c = 0; c < mesh.tets.size(); ++c) {
    const auto& t = mesh.tets[c];
    const Eigen::Vector3d a = mesh.points.col(t[1]) - mesh.points.col(t[0]);
    const Eigen::Vector3d b = mesh.points.col(t[2]) - mesh.points.col(t[0]);
    const Eigen::Vector3d d = mesh.points.col(t[3]) - mesh.points.col(t[0]);
    const double v6 = a.cross(b).dot(d);
    const double edge =
        std::max({a.norm(), b.norm(), d.norm(), (b - a).norm(), (d - a).norm(), (d - b).norm()});
    const bool is_flat = std::abs(v6) <= 6e-12 * edge * edge * edge;
    if (!is_flat && v6 > 0) continue;
    if (inverted + flat == 0) first = c;
    (is_flat ? flat : inverted)++;
  }
  if (inverted + flat > 0)
    fail_input(
        "{}: {} inverted and {} flat tetrahedra of {} (the first: cell {}); expected "
        "positive volumes, {}",
        source, inverted, flat, mesh.tets.size(), first, ordering);
}

const DataArray& require_array(const ArrayMap& arrays, const std::string& name, int components,
                               std::size_t tuples, const std::string& source) {
  auto it = arrays.find(name);
  if (it == arrays.end()) fail_input("{}: no array '{}'", source, name);
  const DataArray& a = it->second;
  if (a.components != components)
    fail_input("{}: array '{}' has {} components, expected {}", source, name, a.components,
               components);
  if (a.tuples() != tuples)
    fail_input("{}: array '{}' has {} tuples, expected {}", source, name, a.tuples(), tuples);
  return a;
}

}  // namespace heart
