#include "heart/ep/eikonal.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/mesh/tet_mesh_ops.h"

namespace heart {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Face (p0, p1, p2) with times t0..t2: min over the face of T(p) + sqrt((x-p)' K (x-p)), T
// linear on the face; p = l0 p0 + l1 p1 + (1 - l0 - l1) p2 is returned in *l.
double face_solve(const Eigen::Vector3d& x, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                  const Eigen::Vector3d& p2, double t0, double t1, double t2,
                  const Eigen::Matrix3d& K, Eigen::Vector2d* l) {
  Eigen::Matrix<double, 3, 2> E;
  E.col(0) = p0 - p2;
  E.col(1) = p1 - p2;
  const Eigen::Vector3d y = x - p2;
  const Eigen::Matrix<double, 2, 3> EtK = E.transpose() * K;
  const Eigen::Matrix2d A = EtK * E;
  const double det = A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0);
  if (!(det > 1e-30 * A.squaredNorm())) return kInf;
  const Eigen::Matrix2d Ai = Eigen::Matrix2d{{A(1, 1), -A(0, 1)}, {-A(1, 0), A(0, 0)}} / det;
  const Eigen::Vector2d b = EtK * y, g(t0 - t2, t1 - t2);
  const double denom = 1 - g.dot(Ai * g);
  if (!(denom > 0)) return kInf;
  // (x - p)' K (x - p) at the K-projection of x on the face's plane: y' K y - b' A^-1 b.
  const double s = std::sqrt(std::max(0.0, y.dot(K * y) - b.dot(Ai * b)) / denom);
  *l = Ai * (b - s * g);
  if ((*l)[0] < 0 || (*l)[1] < 0 || (*l)[0] + (*l)[1] > 1) return kInf;
  return t2 + g.dot(*l) + s;
}

// Edge (p0, p1): as face_solve; p = p0 + mu (p1 - p0).
double edge_solve(const Eigen::Vector3d& x, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                  double t0, double t1, const Eigen::Matrix3d& K, double* mu) {
  const Eigen::Vector3d e = p1 - p0, y = x - p0;
  const double A = e.dot(K * e);
  if (!(A > 0)) return kInf;
  const double b = e.dot(K * y), g = t1 - t0;
  const double denom = 1 - g * g / A;
  if (!(denom > 0)) return kInf;
  const double s = std::sqrt(std::max(0.0, y.dot(K * y) - b * b / A) / denom);
  *mu = (b - s * g) / A;
  if (*mu < 0 || *mu > 1) return kInf;
  return t0 + g * *mu + s;
}

double metric_length(const Eigen::Vector3d& d, const Eigen::Matrix3d& K) {
  return std::sqrt(d.dot(K * d));
}

}  // namespace

void EikonalSeeds::append(const EikonalSeeds& other) {
  const int shift = static_cast<int>(sources.size());
  sources.insert(sources.end(), other.sources.begin(), other.sources.end());
  for (Node n : other.nodes) {
    if (n.source >= 0) n.source += shift;
    nodes.push_back(n);
  }
}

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
  // Node -> cells (compressed rows, cells in increasing order).
  const std::size_t nn = static_cast<std::size_t>(mesh.points.cols());
  cell_offsets_.assign(nn + 1, 0);
  for (const auto& t : mesh.tets)
    for (int a : t) ++cell_offsets_[a + 1];
  for (std::size_t v = 0; v < nn; ++v) cell_offsets_[v + 1] += cell_offsets_[v];
  cells_of_node_.resize(cell_offsets_[nn]);
  std::vector<int> fill(cell_offsets_.begin(), cell_offsets_.end() - 1);
  for (std::size_t c = 0; c < nc; ++c)
    for (int a : mesh.tets[c]) cells_of_node_[fill[a]++] = static_cast<int>(c);
}

double EikonalSolver::source_distance(int node, int src, const EikonalSeeds& seeds) const {
  const auto& S = seeds.sources[src];
  return metric_length(mesh_.points.col(node) - S.x, K_[S.cell]);
}

EikonalSolver::Candidate EikonalSolver::face_update(int c, int w, int v, const State& st,
                                                    const EikonalSeeds& seeds) const {
  ++updates_;
  const Eigen::Matrix3d& K = K_[c];
  int o[3] = {v, -1, -1}, n = 1;  // the node that changed first
  for (int a : mesh_.tets[c])
    if (a != w && a != v) o[n++] = a;
  const double t[3] = {st.T[o[0]], st.T[o[1]], st.T[o[2]]};
  const int s[3] = {st.source[o[0]], st.source[o[1]], st.source[o[2]]};
  const Eigen::Vector3d x = mesh_.points.col(w);
  const Eigen::Vector3d p[3] = {mesh_.points.col(o[0]), mesh_.points.col(o[1]),
                                mesh_.points.col(o[2])};
  // The source-factoring correction T0(q) - linear(T0)(q) <= 0 at the face point q, with the
  // nodes' T0 cached for their own source.
  auto deficit = [&](int src, const Eigen::Vector3d& q, const double* weights, const int* idx,
                     int count) {
    double lin = 0;
    for (int k = 0; k < count; ++k) {
      const int a = o[idx[k]];
      lin += weights[k] * (st.source[a] == src ? st.r0[a] : source_distance(a, src, seeds));
    }
    const auto& S = seeds.sources[src];
    return metric_length(q - S.x, K_[S.cell]) - lin;
  };
  // The function minimised is convex on the face: an interior minimum is the face's minimum,
  // and its edges and vertices need no look.
  if (std::isfinite(t[0]) && std::isfinite(t[1]) && std::isfinite(t[2])) {
    Eigen::Vector2d l;
    const double f = face_solve(x, p[0], p[1], p[2], t[0], t[1], t[2], K, &l);
    if (std::isfinite(f)) {
      const double wts[3] = {l[0], l[1], 1 - l[0] - l[1]};
      const int idx[3] = {0, 1, 2};
      const Eigen::Vector3d q = wts[0] * p[0] + wts[1] * p[1] + wts[2] * p[2];
      Candidate best{f, -1};
      for (int i = 0; i < 3; ++i)
        if (s[i] >= 0 && (i == 0 || (s[i] != s[0] && (i == 1 || s[i] != s[1])))) {
          const double fi = f + deficit(s[i], q, wts, idx, 3);
          if (fi < best.t) best = {fi, s[i]};
        }
      return best;
    }
  }
  // Only the vertex and edges that contain the changed node are new: the others were solved
  // when their own nodes last changed.
  Candidate best{t[0] + metric_length(x - p[0], K), s[0]};
  for (int j = 1; j < 3; ++j) {
    double mu;
    double e = std::isfinite(t[j]) ? edge_solve(x, p[0], p[j], t[0], t[j], K, &mu) : kInf;
    if (!std::isfinite(e)) continue;
    if (e < best.t) best = {e, -1};
    const double wts[2] = {1 - mu, mu};
    const int idx[2] = {0, j};
    for (int src : {s[0], s[j]})
      if (src >= 0) {
        const double ej = e + deficit(src, (1 - mu) * p[0] + mu * p[j], wts, idx, 2);
        if (ej < best.t) best = {ej, src};
      }
  }
  return best;
}

EikonalSeeds EikonalSolver::point_onset(const Eigen::Vector3d& p, double t0) const {
  // The containing cell (barycentric coordinates all >= -tol).
  int found = -1;
  for (std::size_t c = 0; c < mesh_.tets.size() && found < 0; ++c) {
    const auto& t = mesh_.tets[c];
    Eigen::Vector3d lo = mesh_.points.col(t[0]), hi = lo;
    for (int a : t) {
      lo = lo.cwiseMin(mesh_.points.col(a));
      hi = hi.cwiseMax(mesh_.points.col(a));
    }
    const double pad = 1e-9 * (hi - lo).norm();
    if ((p.array() < lo.array() - pad).any() || (p.array() > hi.array() + pad).any()) continue;
    Eigen::Matrix3d J;
    for (int k = 0; k < 3; ++k) J.col(k) = mesh_.points.col(t[k + 1]) - mesh_.points.col(t[0]);
    const Eigen::Vector3d l = J.fullPivLu().solve(p - mesh_.points.col(t[0]));
    if (l.minCoeff() >= -1e-9 && l.sum() <= 1 + 1e-9) found = static_cast<int>(c);
  }
  if (found < 0) {
    const Eigen::Vector3d q = p / units::mm;
    fail_input("onset point ({:.3f}, {:.3f}, {:.3f}) mm lies outside the mesh", q[0], q[1], q[2]);
  }
  // Exact values on the cell's nodes and every node within onset_radius of the point, reached
  // through cells.
  const auto& t = mesh_.tets[found];
  std::vector<int> nodes(t.begin(), t.end()), frontier = nodes;
  std::vector<char> seen(mesh_.points.cols(), 0);
  for (int a : nodes) seen[a] = 1;
  while (!frontier.empty()) {
    std::vector<int> next;
    for (int a : frontier)
      for (int k = cell_offsets_[a]; k < cell_offsets_[a + 1]; ++k)
        for (int b : mesh_.tets[cells_of_node_[k]]) {
          if (seen[b] || (mesh_.points.col(b) - p).norm() > onset_radius_) continue;
          seen[b] = 1;
          nodes.push_back(b);
          next.push_back(b);
        }
    frontier.swap(next);
  }
  std::sort(nodes.begin(), nodes.end());
  EikonalSeeds seeds;
  seeds.sources.push_back({p, found});
  for (int a : nodes)
    seeds.nodes.push_back({a, t0 + metric_length(mesh_.points.col(a) - p, K_[found]), 0});
  return seeds;
}

std::vector<double> EikonalSolver::solve(const EikonalSeeds& seeds) const {
  updates_ = 0;
  const std::size_t nn = static_cast<std::size_t>(mesh_.points.cols());
  State st{std::vector<double>(nn, kInf), std::vector<int>(nn, -1), std::vector<double>(nn, 0)};
  auto set = [&](int node, double t, int src) {
    st.T[node] = t;
    st.source[node] = src;
    if (src >= 0) st.r0[node] = source_distance(node, src, seeds);
  };
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  for (const auto& n : seeds.nodes) {
    if (n.node < 0 || static_cast<std::size_t>(n.node) >= nn)
      fail_runtime("onset node {} out of range", n.node);
    if (n.source >= static_cast<int>(seeds.sources.size()))
      fail_runtime("onset source {} out of range", n.source);
    if (n.t < st.T[n.node]) {
      set(n.node, n.t, n.source);
      heap.emplace(n.t, n.node);
    }
  }
  constexpr double tol = 1e-13;  // s
  while (!heap.empty()) {
    const auto [tv, v] = heap.top();
    heap.pop();
    if (tv > st.T[v]) continue;  // superseded by a later, earlier arrival
    for (int k = cell_offsets_[v]; k < cell_offsets_[v + 1]; ++k) {
      const int c = cells_of_node_[k];
      for (int w : mesh_.tets[c]) {
        if (w == v) continue;
        // A face whose times are all at or above T[w] cannot lower it: its interpolated time
        // is no lower, and the travel time across is positive. This skips the cells behind
        // the front, most of the work.
        double lowest = kInf;
        for (int a : mesh_.tets[c])
          if (a != w) lowest = std::min(lowest, st.T[a]);
        if (lowest >= st.T[w]) continue;
        const Candidate q = face_update(c, w, v, st, seeds);
        if (q.t < st.T[w] - tol) {
          set(w, q.t, q.source);
          heap.emplace(q.t, w);
        }
      }
    }
  }
  for (std::size_t v = 0; v < nn; ++v)
    if (!std::isfinite(st.T[v]))
      fail_input("node {} is never reached: the mesh has a part without an onset", v);
  return std::move(st.T);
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
