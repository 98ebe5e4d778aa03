#include "heart/mesh/quadratic_mesh.h"

#include <algorithm>

namespace heart {
namespace {

constexpr int kEdges[6][2] = {{0, 1}, {1, 2}, {0, 2}, {0, 3}, {1, 3}, {2, 3}};

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

}  // namespace

int QuadraticMesh::edge_node(int a, int b) const {
  const std::uint64_t k = edge_key(a, b);
  const auto it = std::lower_bound(edges.begin(), edges.end(), std::make_pair(k, -1));
  return it != edges.end() && it->first == k ? it->second : -1;
}

QuadraticTriangle QuadraticMesh::triangle(const Triangle& t) const {
  return {t[0], t[1], t[2], edge_node(t[0], t[1]), edge_node(t[1], t[2]), edge_node(t[2], t[0])};
}

QuadraticMesh quadratic_mesh(const TetMesh& mesh) {
  QuadraticMesh q;
  q.vertices = static_cast<int>(mesh.points.cols());
  // Every cell edge with the first cell and slot that meets it; sorting by key, then by that
  // first appearance, numbers the edges deterministically.
  std::vector<std::pair<std::uint64_t, std::size_t>> all;
  all.reserve(6 * mesh.tets.size());
  for (std::size_t c = 0; c < mesh.tets.size(); ++c)
    for (int e = 0; e < 6; ++e)
      all.emplace_back(edge_key(mesh.tets[c][kEdges[e][0]], mesh.tets[c][kEdges[e][1]]), 6 * c + e);
  std::sort(all.begin(), all.end());
  std::vector<std::pair<std::size_t, std::uint64_t>> first;  // (first slot, key)
  for (std::size_t i = 0; i < all.size(); ++i)
    if (i == 0 || all[i].first != all[i - 1].first) first.emplace_back(all[i].second, all[i].first);
  std::sort(first.begin(), first.end());
  q.edges.reserve(first.size());
  for (std::size_t i = 0; i < first.size(); ++i)
    q.edges.emplace_back(first[i].second, q.vertices + static_cast<int>(i));
  std::sort(q.edges.begin(), q.edges.end());
  q.cells.resize(mesh.tets.size());
  for (std::size_t c = 0; c < mesh.tets.size(); ++c) {
    const auto& t = mesh.tets[c];
    for (int a = 0; a < 4; ++a) q.cells[c][a] = t[a];
    for (int e = 0; e < 6; ++e) q.cells[c][4 + e] = q.edge_node(t[kEdges[e][0]], t[kEdges[e][1]]);
  }
  q.points = quadratic_positions(q, mesh.points);
  return q;
}

Points quadratic_positions(const QuadraticMesh& q, const Points& vertices) {
  Points x(3, q.vertices + static_cast<Eigen::Index>(q.edges.size()));
  x.leftCols(q.vertices) = vertices;
  for (const auto& [key, node] : q.edges) {
    const auto a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
    x.col(node) = 0.5 * (vertices.col(a) + vertices.col(b));
  }
  return x;
}

}  // namespace heart
