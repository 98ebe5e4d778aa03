#include "heart/mesh/chord_correction.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "heart/mesh/tet_mesh_ops.h"

namespace heart {

ChordCorrection correct_chords(TetMesh& mesh, const std::vector<Triangle>& faces,
                               const std::vector<int>& kind) {
  Points& x = mesh.points;
  const auto n = static_cast<std::size_t>(x.cols());
  constexpr int kNone = -1, kMixed = -2;
  std::vector<int> node_kind(n, kNone);
  std::vector<Eigen::Vector3d> normal(n, Eigen::Vector3d::Zero());
  std::vector<std::vector<int>> around(n);                 // faces at each node
  std::vector<Eigen::Vector3d> face_normal(faces.size());  // unit
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const Triangle& t = faces[f];
    const Eigen::Vector3d a = (x.col(t[1]) - x.col(t[0])).cross(x.col(t[2]) - x.col(t[0]));
    face_normal[f] = a.normalized();
    for (int v : t) {
      int& k = node_kind[v];
      k = k == kNone || k == kind[f] ? kind[f] : kMixed;
      normal[v] += a;  // area-weighted
      around[v].push_back(static_cast<int>(f));
    }
  }
  ChordCorrection out;
  std::vector<Eigen::Vector3d> offset(n, Eigen::Vector3d::Zero());
  std::vector<char> moves(n, 0);
  for (std::size_t v = 0; v < n; ++v) {
    if (node_kind[v] == kNone) continue;
    if (node_kind[v] == kMixed) {
      ++out.pinned;
      continue;
    }
    const Eigen::Vector3d nv = normal[v].normalized();
    // Neighbours (each edge counted from both its faces: the same weight for all).
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    double edge = 0;
    int count = 0;
    bool crease = false;
    for (int f : around[v]) {
      const Triangle& t = faces[f];
      crease |= face_normal[f].dot(nv) < std::cos(M_PI / 6);
      for (int w : t)
        if (w != static_cast<int>(v)) {
          centroid += x.col(w);
          edge += (x.col(w) - x.col(v)).norm();
          ++count;
        }
    }
    if (crease || count == 0) {
      ++out.pinned;
      continue;
    }
    centroid /= count;
    edge /= count;
    const double depth = (centroid - x.col(v)).dot(nv);  // > 0 where the surface bends toward nv
    const double move = std::clamp(-0.25 * depth, -0.05 * edge, 0.05 * edge);
    if (std::abs(move) < 1e-9 * edge) {  // flat: round-off only
      ++out.pinned;
      continue;
    }
    offset[v] = move * nv;
    moves[v] = 1;
  }
  // Cells at moved nodes keep at least half their volume: the moves of a cell that would not
  // are halved, twice, then dropped (until no cell is left that would not).
  std::vector<int> cells;
  for (std::size_t c = 0; c < mesh.tets.size(); ++c)
    for (int v : mesh.tets[c])
      if (moves[v]) {
        cells.push_back(static_cast<int>(c));
        break;
      }
  std::vector<double> before(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) before[i] = signed_volume(x, mesh.tets[cells[i]]);
  Points moved(3, 4);
  for (int pass = 0;; ++pass) {
    bool changed = false;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const Tetrahedron& t = mesh.tets[cells[i]];
      for (int k = 0; k < 4; ++k) moved.col(k) = x.col(t[k]) + offset[t[k]];
      if (signed_volume(moved, {0, 1, 2, 3}) >= 0.5 * before[i]) continue;
      for (int v : t) offset[v] *= pass < 2 ? 0.5 : 0.0;
      changed = true;
    }
    if (!changed) break;
  }
  double sum = 0;
  for (std::size_t v = 0; v < n; ++v) {
    if (!moves[v]) continue;
    const double d = offset[v].norm();
    if (d == 0) {
      ++out.pinned;
      continue;
    }
    x.col(v) += offset[v];
    ++out.moved;
    sum += d;
    out.max_offset = std::max(out.max_offset, d);
  }
  if (out.moved) out.mean_offset = sum / out.moved;
  return out;
}

}  // namespace heart
