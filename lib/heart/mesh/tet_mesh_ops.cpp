#include "heart/mesh/tet_mesh_ops.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <unordered_map>

namespace heart {

double signed_volume(const Points& x, const Tetrahedron& t) {
  const Eigen::Vector3d a = x.col(t[1]) - x.col(t[0]), b = x.col(t[2]) - x.col(t[0]),
                        c = x.col(t[3]) - x.col(t[0]);
  return a.dot(b.cross(c)) / 6.0;
}

void orient_positively(const Points& x, std::vector<Tetrahedron>& tets) {
  for (auto& t : tets)
    if (signed_volume(x, t) < 0) std::swap(t[2], t[3]);
}

std::vector<BoundaryFace> boundary_faces(const TetMesh& mesh) {
  // Faces of a positively oriented tet (0,1,2,3) with outward normals.
  constexpr int kFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  struct Face {
    std::array<int, 3> key;
    Triangle tri;
    int tet;
  };
  std::vector<Face> faces;
  faces.reserve(4 * mesh.tets.size());
  for (int c = 0; c < static_cast<int>(mesh.tets.size()); ++c) {
    Tetrahedron t = mesh.tets[c];
    if (signed_volume(mesh.points, t) < 0) std::swap(t[2], t[3]);
    for (const auto& f : kFaces) {
      Triangle tri{t[f[0]], t[f[1]], t[f[2]]};
      std::array<int, 3> key = tri;
      std::sort(key.begin(), key.end());
      faces.push_back({key, tri, c});
    }
  }
  std::sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) {
    return std::tie(a.key, a.tet) < std::tie(b.key, b.tet);
  });
  std::vector<BoundaryFace> out;
  for (std::size_t i = 0; i < faces.size();) {
    std::size_t j = i + 1;
    while (j < faces.size() && faces[j].key == faces[i].key) ++j;
    if (j - i == 1) out.push_back({faces[i].tri, faces[i].tet});
    i = j;
  }
  return out;
}

SurfaceMesh extract_surface(const Points& mesh_points, const std::vector<Triangle>& triangles) {
  SurfaceMesh s;
  std::vector<int> ids;
  for (const auto& t : triangles) ids.insert(ids.end(), t.begin(), t.end());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::unordered_map<int, int> local;
  s.points.resize(3, static_cast<Eigen::Index>(ids.size()));
  DataArray id_array{1, true, {}};
  for (std::size_t i = 0; i < ids.size(); ++i) {
    local[ids[i]] = static_cast<int>(i);
    s.points.col(static_cast<Eigen::Index>(i)) = mesh_points.col(ids[i]);
    id_array.values.push_back(ids[i]);
  }
  for (const auto& t : triangles) s.triangles.push_back({local[t[0]], local[t[1]], local[t[2]]});
  s.point_data["mesh_point_id"] = std::move(id_array);
  return s;
}

SurfaceMesh extract_surface(const Points& mesh_points, const std::vector<Triangle>& triangles,
                            const std::vector<int>& tags) {
  SurfaceMesh s = extract_surface(mesh_points, triangles);
  s.cell_data["tag"] = {1, true, std::vector<double>(tags.begin(), tags.end())};
  return s;
}

}  // namespace heart
