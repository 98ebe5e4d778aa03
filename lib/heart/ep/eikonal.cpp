#include "heart/ep/eikonal.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/mesh/tet_mesh_ops.h"

namespace heart {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Face (p0, p1, p2) with times t0..t2: min over the face of T(p) + sqrt((x-p)' K (x-p)).
double face_solve(const Eigen::Vector3d& x, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                  const Eigen::Vector3d& p2, double t0, double t1, double t2,
                  const Eigen::Matrix3d& K) {
  Eigen::Matrix<double, 3, 2> E;
  E.col(0) = p0 - p2;
  E.col(1) = p1 - p2;
  const Eigen::Vector3d y = x - p2;
  const Eigen::Matrix2d A = E.transpose() * K * E;
  const double det = A.determinant();
  if (!(det > 1e-30 * A.squaredNorm())) return kInf;
  const Eigen::Matrix2d Ai = A.inverse();
  const Eigen::Vector2d b = E.transpose() * K * y, g(t0 - t2, t1 - t2);
  const double denom = 1 - g.dot(Ai * g);
  if (!(denom > 0)) return kInf;
  const Eigen::Vector3d d0 = y - E * (Ai * b);
  const double s = std::sqrt(std::max(0.0, d0.dot(K * d0)) / denom);
  const Eigen::Vector2d lambda = Ai * (b - s * g);
  if (lambda[0] < 0 || lambda[1] < 0 || lambda[0] + lambda[1] > 1) return kInf;
  return t2 + g.dot(lambda) + s;
}

double edge_solve(const Eigen::Vector3d& x, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                  double t0, double t1, const Eigen::Matrix3d& K) {
  const Eigen::Vector3d e = p1 - p0, y = x - p0;
  const double A = e.dot(K * e);
  if (!(A > 0)) return kInf;
  const double b = e.dot(K * y), g = t1 - t0;
  const double denom = 1 - g * g / A;
  if (!(denom > 0)) return kInf;
  const double s = std::sqrt(std::max(0.0, y.dot(K * y) - b * b / A) / denom);
  const double mu = (b - s * g) / A;
  if (mu < 0 || mu > 1) return kInf;
  return t0 + g * mu + s;
}

double vertex_solve(const Eigen::Vector3d& x, const Eigen::Vector3d& p0, double t0,
                    const Eigen::Matrix3d& K) {
  const Eigen::Vector3d y = x - p0;
  return t0 + std::sqrt(y.dot(K * y));
}

}  // namespace

EikonalSolver::EikonalSolver(const TetMesh& mesh, const std::vector<Eigen::Vector3d>& fibres,
                             const EikonalMedium& m)
    : mesh_(mesh), onset_radius_(m.onset_radius) {
  if (!(m.onset_radius >= 0)) fail_input("the onset radius must not be negative");
  if (!(m.velocity > 0))
    fail_input("the conduction velocity must be positive, not {} mm/s", m.velocity / units::mm);
  if (!(m.anisotropy > 0 && m.anisotropy <= 1))
    fail_input("the anisotropy ratio r must be in (0, 1], not {}", m.anisotropy);
  const std::size_t nc = mesh.tets.size();
  if (m.anisotropy < 1 && fibres.size() != nc)
    fail_input("an anisotropic medium (r = {}) needs one fibre per cell ({} cells, {} fibres)",
               m.anisotropy, nc, fibres.size());
  K_.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
    if (m.anisotropy < 1) {
      const Eigen::Vector3d f = fibres[c].normalized();
      const Eigen::Matrix3d ff = f * f.transpose();
      M = ff + (Eigen::Matrix3d::Identity() - ff) / m.anisotropy;
    }
    K_[c] = M / (m.velocity * m.velocity);
  }
  // Node -> cells and node -> neighbour nodes (sorted, for a deterministic order).
  const std::size_t nn = static_cast<std::size_t>(mesh.points.cols());
  std::vector<std::vector<int>> cells(nn), nbrs(nn);
  for (std::size_t c = 0; c < nc; ++c)
    for (int a : mesh.tets[c]) {
      cells[a].push_back(static_cast<int>(c));
      for (int b : mesh.tets[c])
        if (b != a) nbrs[a].push_back(b);
    }
  cell_offsets_.push_back(0);
  node_offsets_.push_back(0);
  for (std::size_t v = 0; v < nn; ++v) {
    cells_of_node_.insert(cells_of_node_.end(), cells[v].begin(), cells[v].end());
    cell_offsets_.push_back(static_cast<int>(cells_of_node_.size()));
    std::sort(nbrs[v].begin(), nbrs[v].end());
    nbrs[v].erase(std::unique(nbrs[v].begin(), nbrs[v].end()), nbrs[v].end());
    neighbours_.insert(neighbours_.end(), nbrs[v].begin(), nbrs[v].end());
    node_offsets_.push_back(static_cast<int>(neighbours_.size()));
  }
}

double EikonalSolver::local_update(int v, const std::vector<double>& T) const {
  ++updates_;
  const Eigen::Vector3d x = mesh_.points.col(v);
  double best = kInf;
  for (int k = cell_offsets_[v]; k < cell_offsets_[v + 1]; ++k) {
    const int c = cells_of_node_[k];
    const Eigen::Matrix3d& K = K_[c];
    int o[3], n = 0;
    for (int a : mesh_.tets[c])
      if (a != v) o[n++] = a;
    const double t[3] = {T[o[0]], T[o[1]], T[o[2]]};
    const Eigen::Vector3d p[3] = {mesh_.points.col(o[0]), mesh_.points.col(o[1]),
                                  mesh_.points.col(o[2])};
    // The function minimised is convex on the face: an interior minimum is the face's minimum,
    // and its edges and vertices need no look.
    if (std::isfinite(t[0]) && std::isfinite(t[1]) && std::isfinite(t[2])) {
      const double f = face_solve(x, p[0], p[1], p[2], t[0], t[1], t[2], K);
      if (std::isfinite(f)) {
        best = std::min(best, f);
        continue;
      }
    }
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3;
      if (std::isfinite(t[i]) && std::isfinite(t[j]))
        best = std::min(best, edge_solve(x, p[i], p[j], t[i], t[j], K));
      if (std::isfinite(t[i])) best = std::min(best, vertex_solve(x, p[i], t[i], K));
    }
  }
  return best;
}

std::vector<std::pair<int, double>> EikonalSolver::point_onset(const Eigen::Vector3d& p,
                                                               double t0) const {
  // The containing cell (barycentric coordinates all >= -tol).
  int found = -1;
  for (std::size_t c = 0; c < mesh_.tets.size() && found < 0; ++c) {
    const auto& t = mesh_.tets[c];
    Eigen::Matrix3d J;
    for (int k = 0; k < 3; ++k) J.col(k) = mesh_.points.col(t[k + 1]) - mesh_.points.col(t[0]);
    const Eigen::Vector3d l = J.fullPivLu().solve(p - mesh_.points.col(t[0]));
    if (l.minCoeff() >= -1e-9 && l.sum() <= 1 + 1e-9) found = static_cast<int>(c);
  }
  if (found < 0) {
    const Eigen::Vector3d q = p / units::mm;
    fail_input("onset point ({:.3f}, {:.3f}, {:.3f}) mm lies outside the mesh", q[0], q[1], q[2]);
  }
  // Exact values on the cell's nodes and every node within onset_radius of the point.
  const auto& t = mesh_.tets[found];
  const double radius = onset_radius_;
  std::vector<int> nodes(t.begin(), t.end()), frontier = nodes;
  std::vector<char> seen(mesh_.points.cols(), 0);
  for (int a : nodes) seen[a] = 1;
  while (!frontier.empty()) {
    std::vector<int> next;
    for (int a : frontier)
      for (int k = node_offsets_[a]; k < node_offsets_[a + 1]; ++k) {
        const int b = neighbours_[k];
        if (seen[b] || (mesh_.points.col(b) - p).norm() > radius) continue;
        seen[b] = 1;
        nodes.push_back(b);
        next.push_back(b);
      }
    frontier.swap(next);
  }
  std::sort(nodes.begin(), nodes.end());
  std::vector<std::pair<int, double>> out;
  const Eigen::Matrix3d& K = K_[found];
  for (int a : nodes) {
    const Eigen::Vector3d d = mesh_.points.col(a) - p;
    out.emplace_back(a, t0 + std::sqrt(d.dot(K * d)));
  }
  return out;
}

std::vector<double> EikonalSolver::solve(
    const std::vector<std::pair<int, double>>& prescribed) const {
  updates_ = 0;
  const std::size_t nn = static_cast<std::size_t>(mesh_.points.cols());
  // Prescribed times are upper bounds: a front that arrives earlier (from another onset)
  // still lowers them, so the earliest arrival wins everywhere.
  std::vector<double> T(nn, kInf);
  std::vector<char> seed(nn, 0), listed(nn, 0);
  const std::vector<char> fixed(nn, 0);
  for (const auto& [v, t] : prescribed) {
    if (v < 0 || static_cast<std::size_t>(v) >= nn) fail_runtime("onset node {} out of range", v);
    if (t < T[v]) T[v] = t;
    seed[v] = 1;
  }
  std::vector<int> active;
  for (std::size_t v = 0; v < nn; ++v)
    if (seed[v])
      for (int k = node_offsets_[v]; k < node_offsets_[v + 1]; ++k) {
        const int w = neighbours_[k];
        if (!listed[w]) listed[w] = 1, active.push_back(w);
      }
  constexpr double tol = 1e-13;  // s
  while (!active.empty()) {
    std::vector<int> next;
    for (int v : active) {
      const double old = T[v];
      const double q = std::min(old, local_update(v, T));
      T[v] = q;
      if (std::abs(old - q) > tol * (1 + std::abs(q)) && std::isfinite(q)) {
        next.push_back(v);  // not converged yet: stays active
        continue;
      }
      listed[v] = 0;
      for (int k = node_offsets_[v]; k < node_offsets_[v + 1]; ++k) {
        const int w = neighbours_[k];
        if (fixed[w] || listed[w]) continue;
        const double p = local_update(w, T);
        if (p < T[w] - tol * (1 + std::abs(p))) {
          T[w] = p;
          listed[w] = 1;
          next.push_back(w);
        }
      }
    }
    for (int v : next) listed[v] = 1;
    active.swap(next);
  }
  for (std::size_t v = 0; v < nn; ++v)
    if (!std::isfinite(T[v]))
      fail_input("node {} is never reached: the mesh has a part without an onset", v);
  return T;
}

double restitution_apd(double apd_max, double tau, double period, int* beats) {
  if (!(apd_max > 0 && tau > 0 && period > apd_max * 0.1))
    fail_input("restitution needs APD_max > 0, tau > 0 and a heart period above 10% of APD_max");
  double apd = apd_max;
  for (int n = 1; n <= 1000; ++n) {
    const double di = period - apd;
    if (!(di > 0))
      fail_input("APD {} ms does not fit in the period {} ms", apd / units::ms, period / units::ms);
    const double next = apd_max * (1 - std::exp(-di / tau));
    if (std::abs(next - apd) < 1e-9) {
      if (beats) *beats = n;
      return next;
    }
    apd = next;
  }
  fail_runtime("the restitution iteration did not converge (alternans?)");
}

}  // namespace heart
