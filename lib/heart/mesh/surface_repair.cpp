#include "heart/mesh/surface_repair.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <unordered_map>

#include "heart/core/error.h"
#include "heart/core/units.h"

namespace heart {
namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  }
  void join(int a, int b) {  // the smaller index stays the root: deterministic representatives
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

std::vector<int> weld(const Points& x, const std::vector<int>& used, double tol, int& welded) {
  UnionFind uf(x.cols());
  welded = 0;
  if (tol > 0) {
    struct KeyHash {
      std::size_t operator()(const std::array<long long, 3>& k) const {
        return std::hash<long long>()(k[0] * 73856093LL ^ k[1] * 19349663LL ^ k[2] * 83492791LL);
      }
    };
    std::unordered_map<std::array<long long, 3>, std::vector<int>, KeyHash> grid;
    auto key = [&](int v) {
      std::array<long long, 3> k;
      for (int a = 0; a < 3; ++a) k[a] = static_cast<long long>(std::floor(x(a, v) / tol));
      return k;
    };
    for (int v : used) {
      const auto k = key(v);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            auto it = grid.find({k[0] + dx, k[1] + dy, k[2] + dz});
            if (it == grid.end()) continue;
            for (int u : it->second)
              if ((x.col(u) - x.col(v)).norm() <= tol) uf.join(u, v);
          }
      grid[k].push_back(v);
    }
  }
  std::vector<int> rep(x.cols());
  for (Eigen::Index v = 0; v < x.cols(); ++v) rep[v] = uf.find(static_cast<int>(v));
  for (int v : used)
    if (rep[v] != v) ++welded;
  return rep;
}

int count_components(const std::vector<Triangle>& tris, std::size_t n_points) {
  UnionFind uf(n_points);
  for (const auto& t : tris) uf.join(t[0], t[1]), uf.join(t[1], t[2]);
  std::vector<char> root(n_points, 0);
  int count = 0;
  for (const auto& t : tris) {
    const int r = uf.find(t[0]);
    if (!root[r]) root[r] = 1, ++count;
  }
  return count;
}

struct EdgeUse {
  int lo, hi, tri;
  bool forward;  // the triangle runs lo -> hi
};

std::string where(const Points& x, int v) {
  const Eigen::Vector3d p = x.col(v) / units::mm;
  return fmt::format("vertex {} at ({:.3f}, {:.3f}, {:.3f}) mm", v, p[0], p[1], p[2]);
}

}  // namespace

RepairedSurface repair_surface(const Points& x, const std::vector<Triangle>& input,
                               double weld_tolerance, const std::string& source) {
  RepairedSurface out;
  SurfaceReport& rep = out.report;
  if (input.empty()) fail_input("{}: the surface has no triangles", source);
  const std::size_t n = x.cols();
  for (const auto& t : input)
    for (int v : t)
      if (v < 0 || static_cast<std::size_t>(v) >= n)
        fail_input("{}: a triangle refers to point {}, there are {} points", source, v, n);
  rep.patches = count_components(input, n);

  // 1. Weld, then drop triangles that became degenerate and exact duplicates.
  const std::vector<int> used = unique_nodes(input);
  const std::vector<int> vmap = weld(x, used, weld_tolerance, rep.welded_vertices);
  std::vector<Triangle> tris;
  std::vector<std::array<int, 3>> seen;
  for (const auto& t : input) {
    Triangle w{vmap[t[0]], vmap[t[1]], vmap[t[2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) {
      ++rep.dropped_triangles;
      continue;
    }
    std::array<int, 3> s = w;
    std::sort(s.begin(), s.end());
    seen.push_back(s);
    tris.push_back(w);
  }
  {  // duplicates: keep the first of each vertex set
    std::vector<std::size_t> order(tris.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return seen[a] < seen[b]; });
    std::vector<char> keep(tris.size(), 1);
    for (std::size_t i = 1; i < order.size(); ++i)
      if (seen[order[i]] == seen[order[i - 1]]) keep[order[i]] = 0;
    std::vector<Triangle> kept;
    for (std::size_t i = 0; i < tris.size(); ++i)
      if (keep[i])
        kept.push_back(tris[i]);
      else
        ++rep.dropped_triangles;
    tris.swap(kept);
  }
  if (tris.empty()) fail_input("{}: no triangles left after welding (all degenerate)", source);
  rep.components = count_components(tris, n);

  // 2. Edges: manifold check and triangle adjacency.
  std::vector<EdgeUse> edges;
  edges.reserve(3 * tris.size());
  for (int ti = 0; ti < static_cast<int>(tris.size()); ++ti)
    for (int k = 0; k < 3; ++k) {
      const int a = tris[ti][k], b = tris[ti][(k + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), ti, a < b});
    }
  std::sort(edges.begin(), edges.end(), [](const EdgeUse& p, const EdgeUse& q) {
    return std::tie(p.lo, p.hi, p.tri) < std::tie(q.lo, q.hi, q.tri);
  });
  struct Neighbour {
    int tri;
    bool same_direction;  // both triangles traverse the shared edge the same way
  };
  std::vector<std::vector<Neighbour>> adj(tris.size());
  std::vector<char> boundary_edge(edges.size(), 0);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    if (j - i > 2)
      fail_input("{}: non-manifold surface: the edge between {} and {} is shared by {} triangles",
                 source, where(x, edges[i].lo), where(x, edges[i].hi), j - i);
    if (j - i == 2) {
      const bool same = edges[i].forward == edges[i + 1].forward;
      adj[edges[i].tri].push_back({edges[i + 1].tri, same});
      adj[edges[i + 1].tri].push_back({edges[i].tri, same});
    } else {
      boundary_edge[i] = 1;
    }
    i = j;
  }

  // 3. Orient each connected piece by breadth-first propagation.
  std::vector<int> flip(tris.size(), -1), piece(tris.size(), -1);
  int n_pieces = 0;
  for (std::size_t seed = 0; seed < tris.size(); ++seed) {
    if (flip[seed] >= 0) continue;
    flip[seed] = 0;
    piece[seed] = n_pieces;
    std::queue<int> q;
    q.push(static_cast<int>(seed));
    while (!q.empty()) {
      const int t = q.front();
      q.pop();
      for (const auto& nb : adj[t]) {
        const int want = nb.same_direction ? 1 - flip[t] : flip[t];
        if (flip[nb.tri] < 0) {
          flip[nb.tri] = want;
          piece[nb.tri] = n_pieces;
          q.push(nb.tri);
        } else if (flip[nb.tri] != want) {
          fail_input(
              "{}: the surface cannot be oriented (it is non-orientable, like a Moebius "
              "strip, near {})",
              source, where(x, tris[t][0]));
        }
      }
    }
    ++n_pieces;
  }
  for (std::size_t t = 0; t < tris.size(); ++t)
    if (flip[t]) std::swap(tris[t][1], tris[t][2]);

  // 4. Openings: boundary half-edges in the triangles' direction, chained into loops. The
  // successor of a boundary edge (u -> v) is found by turning around v through the triangles,
  // so openings that touch at a vertex (as mitral and aortic rings may) stay separate loops.
  struct PairHash {
    std::size_t operator()(const std::pair<int, int>& p) const {
      return std::hash<long long>()((static_cast<long long>(p.first) << 32) ^ p.second);
    }
  };
  std::unordered_map<std::pair<int, int>, int, PairHash> tri_of;  // directed edge -> triangle
  for (int t = 0; t < static_cast<int>(tris.size()); ++t)
    for (int k = 0; k < 3; ++k) tri_of[{tris[t][k], tris[t][(k + 1) % 3]}] = t;
  auto third = [&](int t, int a, int b) {
    for (int v : tris[t])
      if (v != a && v != b) return v;
    return -1;
  };
  std::vector<std::pair<int, int>> boundary;
  for (const auto& [e, t] : tri_of)
    if (!tri_of.count({e.second, e.first})) boundary.push_back(e);
  std::sort(boundary.begin(), boundary.end());
  auto successor = [&](const std::pair<int, int>& h) {
    const int v = h.second;
    int t = tri_of.at(h);
    int w = third(t, h.first, v);  // the triangle runs u -> v -> w
    for (std::size_t guard = 0; guard <= tris.size(); ++guard) {
      auto across = tri_of.find({w, v});
      if (across == tri_of.end()) return std::pair<int, int>{v, w};
      t = across->second;
      w = third(t, w, v);
    }
    fail_input("{}: the surface around {} does not close into a fan", source, where(x, v));
  };
  std::unordered_map<std::pair<int, int>, char, PairHash> walked;
  std::vector<std::vector<int>> rings;
  std::vector<int> ring_piece;
  for (const auto& start : boundary) {
    if (walked[start]) continue;
    std::vector<int> ring;
    auto h = start;
    do {
      walked[h] = 1;
      ring.push_back(h.first);
      h = successor(h);
    } while (h != start && ring.size() <= boundary.size());
    if (h != start)
      fail_input("{}: an opening does not close into a loop at {}", source, where(x, start.first));
    rings.push_back(std::move(ring));
    ring_piece.push_back(piece[tri_of.at(start)]);
  }
  {
    std::vector<int> nodes;
    for (const auto& r : rings) nodes.insert(nodes.end(), r.begin(), r.end());
    std::sort(nodes.begin(), nodes.end());
    rep.touching_vertices =
        static_cast<int>(nodes.size() - (std::unique(nodes.begin(), nodes.end()) - nodes.begin()));
  }

  // 5. Each piece faces out of its cavity: positive closed volume.
  for (int p = 0; p < n_pieces; ++p) {
    Cavity sub;
    for (std::size_t t = 0; t < tris.size(); ++t)
      if (piece[t] == p) sub.triangles.push_back(tris[t]);
    for (std::size_t r = 0; r < rings.size(); ++r)
      if (ring_piece[r] == p) sub.rings.push_back(rings[r]);
    if (cavity_volume(sub, x) >= 0) continue;
    for (std::size_t t = 0; t < tris.size(); ++t)
      if (piece[t] == p) std::swap(tris[t][1], tris[t][2]), flip[t] = !flip[t];
    for (std::size_t r = 0; r < rings.size(); ++r)
      if (ring_piece[r] == p) std::reverse(rings[r].begin(), rings[r].end());
  }
  rep.flipped_triangles = static_cast<int>(std::count(flip.begin(), flip.end(), 1));
  rep.openings = static_cast<int>(rings.size());
  out.cavity.triangles = std::move(tris);
  out.cavity.rings = std::move(rings);
  return out;
}

}  // namespace heart
