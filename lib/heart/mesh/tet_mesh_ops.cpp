#include "heart/mesh/tet_mesh_ops.h"

#include <limits>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <map>
#include <unordered_map>

namespace heart {

double signed_volume(const Points& x, const Tetrahedron& t) {
  const Eigen::Vector3d a = x.col(t[1]) - x.col(t[0]), b = x.col(t[2]) - x.col(t[0]),
                        c = x.col(t[3]) - x.col(t[0]);
  return a.dot(b.cross(c)) / 6.0;
}

Eigen::Matrix<double, 3, 4> cell_positions(const Points& x, const Tetrahedron& t) {
  Eigen::Matrix<double, 3, 4> X;
  for (int a = 0; a < 4; ++a) X.col(a) = x.col(t[a]);
  return X;
}

TetGeometry tet_geometry(const Eigen::Matrix<double, 3, 4>& X) {
  Eigen::Matrix3d D;
  for (int k = 0; k < 3; ++k) D.col(k) = X.col(k + 1) - X.col(0);
  const Eigen::Matrix3d Di = D.inverse();  // rows: gradients of N_1..N_3
  TetGeometry g;
  g.grad.bottomRows<3>() = Di;
  g.grad.row(0) = -Di.colwise().sum();
  g.volume = D.determinant() / 6;
  return g;
}

PointLocation locate_point(const Points& x, const std::vector<Tetrahedron>& tets,
                           const Eigen::Vector3d& p) {
  PointLocation best;
  double best_min = -std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < tets.size(); ++c) {
    const Eigen::Matrix<double, 3, 4> X = cell_positions(x, tets[c]);
    // Quick rejection by the bounding box, grown by the cell's own size.
    const Eigen::Vector3d lo = X.rowwise().minCoeff(), hi = X.rowwise().maxCoeff();
    const double pad = (hi - lo).maxCoeff();
    if (((p - lo).array() < -pad).any() || ((p - hi).array() > pad).any()) continue;
    const TetGeometry g = tet_geometry(X);
    Eigen::Vector4d l = g.grad * (p - X.col(0));
    l[0] = 1 - l[1] - l[2] - l[3];
    if (l.minCoeff() > best_min) {
      best_min = l.minCoeff();
      best.cell = static_cast<int>(c);
      best.weights = l;
    }
  }
  best.outside = best_min < 0 ? -best_min : 0;
  return best;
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

namespace {

// Removes the cells marked in drop, with their cell data; returns how many.
std::size_t drop_cells(TetMesh& mesh, const std::vector<char>& drop) {
  std::vector<Tetrahedron> tets;
  std::vector<std::size_t> kept;
  for (std::size_t c = 0; c < mesh.tets.size(); ++c)
    if (!drop[c]) tets.push_back(mesh.tets[c]), kept.push_back(c);
  for (auto& [name, arr] : mesh.cell_data) {
    std::vector<double> v;
    for (std::size_t c : kept)
      v.insert(v.end(), arr.values.begin() + c * arr.components,
               arr.values.begin() + (c + 1) * arr.components);
    arr.values.swap(v);
  }
  const std::size_t removed = mesh.tets.size() - tets.size();
  mesh.tets.swap(tets);
  return removed;
}

// Drops the points no cell uses, with their point data.
void drop_unused_points(TetMesh& mesh) {
  std::vector<int> new_id(mesh.points.cols(), -1);
  int n = 0;
  for (const auto& t : mesh.tets)
    for (int v : t)
      if (new_id[v] < 0) new_id[v] = n++;
  if (n != mesh.points.cols()) {
    Points p(3, n);
    for (Eigen::Index v = 0; v < mesh.points.cols(); ++v)
      if (new_id[v] >= 0) p.col(new_id[v]) = mesh.points.col(v);
    for (auto& t : mesh.tets)
      for (int& v : t) v = new_id[v];
    for (auto& [name, arr] : mesh.point_data) {
      std::vector<double> vals(static_cast<std::size_t>(n) * arr.components);
      for (Eigen::Index v = 0; v < mesh.points.cols(); ++v)
        if (new_id[v] >= 0)
          std::copy_n(arr.values.begin() + v * arr.components, arr.components,
                      vals.begin() + new_id[v] * arr.components);
      arr.values.swap(vals);
    }
    mesh.points.swap(p);
  }
}

}  // namespace

std::size_t remove_pinches(TetMesh& mesh) {
  std::size_t removed = 0;
  for (int pass = 0; pass < 20; ++pass) {
    const auto faces = boundary_faces(mesh);
    std::map<std::pair<int, int>, int> edge_count;
    for (const auto& f : faces)
      for (int k = 0; k < 3; ++k) {
        const int a = f.tri[k], b = f.tri[(k + 1) % 3];
        ++edge_count[{std::min(a, b), std::max(a, b)}];
      }
    std::vector<std::pair<int, int>> pinched;
    for (const auto& [e, n] : edge_count)
      if (n > 2) pinched.push_back(e);
    if (pinched.empty()) break;
    std::vector<char> drop(mesh.tets.size(), 0);
    for (const auto& [a, b] : pinched) {
      std::vector<int> around;  // tets containing the edge
      for (int c = 0; c < static_cast<int>(mesh.tets.size()); ++c) {
        const auto& t = mesh.tets[c];
        if (std::find(t.begin(), t.end(), a) != t.end() &&
            std::find(t.begin(), t.end(), b) != t.end())
          around.push_back(c);
      }
      // Fans: tets around the edge connected through faces that contain the edge.
      std::vector<int> fan(around.size(), -1);
      int n_fans = 0;
      for (std::size_t i = 0; i < around.size(); ++i) {
        if (fan[i] >= 0) continue;
        std::vector<std::size_t> stack{i};
        fan[i] = n_fans;
        while (!stack.empty()) {
          const std::size_t u = stack.back();
          stack.pop_back();
          for (std::size_t v = 0; v < around.size(); ++v) {
            if (fan[v] >= 0) continue;
            int shared = 0;
            for (int x : mesh.tets[around[u]])
              shared += std::find(mesh.tets[around[v]].begin(), mesh.tets[around[v]].end(), x) !=
                        mesh.tets[around[v]].end();
            if (shared == 3) fan[v] = n_fans, stack.push_back(v);
          }
        }
        ++n_fans;
      }
      std::vector<int> size(n_fans, 0);
      for (int f : fan) ++size[f];
      const int keep = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
      for (std::size_t i = 0; i < around.size(); ++i)
        if (fan[i] != keep) drop[around[i]] = 1;
    }
    removed += drop_cells(mesh, drop);
  }
  drop_unused_points(mesh);
  return removed;
}

std::size_t remove_islands(TetMesh& mesh) {
  // Face-connected components of the cells, by union-find over shared faces.
  const std::size_t nc = mesh.tets.size();
  std::vector<std::size_t> parent(nc);
  for (std::size_t c = 0; c < nc; ++c) parent[c] = c;
  auto root = [&](std::size_t c) {
    while (parent[c] != c) c = parent[c] = parent[parent[c]];
    return c;
  };
  std::map<std::array<int, 3>, std::size_t> first;
  for (std::size_t c = 0; c < nc; ++c)
    for (int skip = 0; skip < 4; ++skip) {
      std::array<int, 3> f;
      for (int k = 0, m = 0; k < 4; ++k)
        if (k != skip) f[m++] = mesh.tets[c][k];
      std::sort(f.begin(), f.end());
      const auto [it, inserted] = first.emplace(f, c);
      if (!inserted) parent[root(c)] = root(it->second);
    }
  std::map<std::size_t, std::size_t> size;
  for (std::size_t c = 0; c < nc; ++c) ++size[root(c)];
  if (size.size() <= 1) return 0;
  std::size_t largest = 0, best = 0;
  for (const auto& [r, n] : size)
    if (n > best) best = n, largest = r;
  std::vector<char> drop(nc);
  for (std::size_t c = 0; c < nc; ++c) drop[c] = root(c) != largest;
  const std::size_t removed = drop_cells(mesh, drop);
  drop_unused_points(mesh);
  return removed;
}

SurfaceMesh extract_surface(const Points& mesh_points, const std::vector<Triangle>& triangles) {
  SurfaceMesh s;
  const std::vector<int> ids = unique_nodes(triangles);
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

Triangle sorted_nodes(Triangle t) {
  std::sort(t.begin(), t.end());
  return t;
}

std::map<Triangle, Triangle> boundary_by_nodes(const TetMesh& mesh) {
  std::map<Triangle, Triangle> boundary;
  for (const auto& f : boundary_faces(mesh)) boundary[sorted_nodes(f.tri)] = f.tri;
  return boundary;
}

std::vector<Triangle> outward(const TetMesh& mesh, std::vector<Triangle> triangles) {
  const std::map<Triangle, Triangle> boundary = boundary_by_nodes(mesh);
  for (auto& t : triangles) {
    auto it = boundary.find(sorted_nodes(t));
    if (it != boundary.end()) t = it->second;
  }
  return triangles;
}

NodeAreas node_areas(const TetMesh& mesh, const std::vector<Triangle>& triangles) {
  std::map<int, std::pair<double, Eigen::Vector3d>> acc;
  for (const auto& o : outward(mesh, triangles)) {
    const Eigen::Vector3d a = 0.5 * (mesh.points.col(o[1]) - mesh.points.col(o[0]))
                                        .cross(mesh.points.col(o[2]) - mesh.points.col(o[0]));
    for (int v : o) {
      auto& e = acc.try_emplace(v, 0.0, Eigen::Vector3d::Zero()).first->second;
      e.first += a.norm() / 3;
      e.second += a;
    }
  }
  NodeAreas out;
  for (const auto& [n, e] : acc) {
    out.nodes.push_back(n);
    out.area.push_back(e.first);
    out.normal.push_back(e.second.normalized());
  }
  return out;
}

}  // namespace heart
