#include "heart/mesh/mesh_quality.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

#include "heart/mesh/tet_mesh_ops.h"

namespace heart {

MeshQuality mesh_quality(const TetMesh& m) {
  MeshQuality q;
  q.tets = m.tets.size();
  q.points = static_cast<std::size_t>(m.points.cols());
  constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  constexpr int kFaces[4][3] = {
      {1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};  // face k omits vertex k
  double sum = 0;
  for (const auto& t : m.tets) {
    Eigen::Vector3d p[4];
    for (int k = 0; k < 4; ++k) p[k] = m.points.col(t[k]);
    if (signed_volume(m.points, t) <= 0) ++q.inverted;
    // Outward face normals; the dihedral angle at edge (i, j) lies between the faces that
    // omit the other two vertices.
    Eigen::Vector3d n[4];
    for (int f = 0; f < 4; ++f) {
      const auto& v = kFaces[f];
      n[f] = (p[v[1]] - p[v[0]]).cross(p[v[2]] - p[v[0]]).normalized();
      if (n[f].dot(p[f] - p[v[0]]) > 0) n[f] = -n[f];
    }
    double tet_min = 180;
    for (const auto& e : kEdges) {
      int others[2], k = 0;
      for (int v = 0; v < 4; ++v)
        if (v != e[0] && v != e[1]) others[k++] = v;
      const double angle =
          180 - std::acos(std::clamp(n[others[0]].dot(n[others[1]]), -1.0, 1.0)) * 180 / M_PI;
      tet_min = std::min(tet_min, angle);
      q.max_dihedral_deg = std::max(q.max_dihedral_deg, angle);
      sum += angle;
    }
    q.min_dihedral_deg = std::min(q.min_dihedral_deg, tet_min);
    if (tet_min < 10) ++q.slivers;
    // Circumradius from the linear system 2 (p_k - p_0) . c = |p_k|^2 - |p_0|^2.
    Eigen::Matrix3d A;
    Eigen::Vector3d b;
    for (int k = 1; k < 4; ++k) {
      A.row(k - 1) = 2 * (p[k] - p[0]).transpose();
      b[k - 1] = p[k].squaredNorm() - p[0].squaredNorm();
    }
    const Eigen::Vector3d c = A.fullPivLu().solve(b);
    double shortest = 1e300;
    for (const auto& e : kEdges) shortest = std::min(shortest, (p[e[0]] - p[e[1]]).norm());
    q.max_radius_edge = std::max(q.max_radius_edge, (c - p[0]).norm() / shortest);
  }
  q.mean_dihedral_deg = q.tets ? sum / (6.0 * q.tets) : 0;
  return q;
}

std::vector<Thickness> wall_thickness(const Points& x, const std::vector<Triangle>& outer,
                                      const std::vector<std::vector<Triangle>>& inners) {
  std::vector<Points> inner_pts;
  std::vector<int> on_inner;  // outer vertices shared with an inner surface (at the rings)
  for (const auto& tris : inners) {
    const auto in = unique_nodes(tris);
    on_inner.insert(on_inner.end(), in.begin(), in.end());
    Points p(3, static_cast<Eigen::Index>(in.size()));
    for (std::size_t i = 0; i < in.size(); ++i) p.col(i) = x.col(in[i]);
    inner_pts.push_back(std::move(p));
  }
  std::vector<Thickness> th(inners.size());
  for (auto& t : th) t.min = 1e300;
  std::sort(on_inner.begin(), on_inner.end());
  for (int v : unique_nodes(outer)) {  // brute force: a few thousand by a few thousand points
    if (std::binary_search(on_inner.begin(), on_inner.end(), v)) continue;
    int best = -1;
    double d = 1e300;
    for (std::size_t s = 0; s < inner_pts.size(); ++s) {
      if (inner_pts[s].cols() == 0) continue;
      const double ds =
          std::sqrt((inner_pts[s].colwise() - x.col(v)).colwise().squaredNorm().minCoeff());
      if (ds < d) d = ds, best = static_cast<int>(s);
    }
    if (best < 0) continue;
    Thickness& t = th[best];
    t.min = std::min(t.min, d);
    t.max = std::max(t.max, d);
    t.mean += d;
    ++t.samples;
  }
  for (auto& t : th) {
    if (t.samples)
      t.mean /= static_cast<double>(t.samples);
    else
      t.min = 0;
  }
  return th;
}

}  // namespace heart

namespace heart {

int cells_through(const TetMesh& mesh, const std::vector<Triangle>& from,
                  const std::vector<Triangle>& to,
                  const std::vector<const std::vector<Triangle>*>& others,
                  const std::vector<char>& counted) {
  const auto n = static_cast<std::size_t>(mesh.points.cols());
  std::vector<std::vector<int>> adj(n);
  for (const auto& t : mesh.tets)
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) adj[t[a]].push_back(t[b]), adj[t[b]].push_back(t[a]);
  for (auto& a : adj) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  std::vector<char> on_other(n, 0), on_from(n, 0);
  for (const auto* s : others)
    for (const auto& f : *s)
      for (int v : f) on_other[v] = 1;
  for (const auto& f : from)
    for (int v : f) on_from[v] = 1;
  // Breadth first from the target surface.
  std::vector<int> hops(n, -1), queue;
  for (const auto& f : to)
    for (int v : f)
      if (hops[v] < 0) hops[v] = 0, queue.push_back(v);
  for (std::size_t q = 0; q < queue.size(); ++q)
    for (int w : adj[queue[q]])
      if (hops[w] < 0) hops[w] = hops[queue[q]] + 1, queue.push_back(w);
  int best = 0;
  for (std::size_t v = 0; v < n; ++v) {
    if (!on_from[v] || on_other[v] || hops[v] <= 0) continue;
    bool rim = false;
    for (int w : adj[v]) rim = rim || on_other[w];
    if (!rim && counted[v] && (best == 0 || hops[v] < best)) best = hops[v];
  }
  return best;
}

}  // namespace heart
