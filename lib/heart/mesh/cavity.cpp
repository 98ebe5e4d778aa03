#include "heart/mesh/cavity.h"

#include <Eigen/Geometry>

#include "heart/core/error.h"
#include "heart/mesh/quadratic_mesh.h"
#include "heart/mesh/quadratic_triangle.h"

namespace heart {
namespace {

// A vertex of the closed surface: a node, or (negative) the barycentre of ring -(v + 1).
using ClosedTriangle = std::array<int, 3>;
inline int barycentre_of(int ring) {
  return -(ring + 1);
}

template <class F>
void for_each_closed_triangle(const Cavity& c, F&& f) {
  for (const auto& t : c.triangles) f(ClosedTriangle{t[0], t[1], t[2]});
  for (std::size_t r = 0; r < c.rings.size(); ++r) {
    const auto& ring = c.rings[r];
    const std::size_t n = ring.size();
    for (std::size_t k = 0; k < n; ++k)
      f(ClosedTriangle{ring[(k + 1) % n], ring[k], barycentre_of(static_cast<int>(r))});
  }
}

std::vector<Eigen::Vector3d> barycentres(const Cavity& c, const Points& x) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& ring : c.rings) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int v : ring) sum += x.col(v);
    out.push_back(sum / static_cast<double>(ring.size()));
  }
  return out;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Quadratic surfaces. Nodes are numbered in an extended set: the mesh's nodes, then one
// barycentre per ring (N + r). A patch's node is a point or the midpoint of two of them.
struct PatchNode {
  int a, b;  // the midpoint of a and b (a == b: the point itself)
};
using Patch = std::array<PatchNode, 6>;  // vertices 0 1 2, edges 01 12 20

template <class F>
void for_each_quadratic_patch(const Cavity& c, int N, F&& f) {
  for (std::size_t i = 0; i < c.triangles.size(); ++i) {
    const auto& t = c.triangles[i];
    const auto& e = c.edge_nodes[i];
    f(Patch{PatchNode{t[0], t[0]},
            {t[1], t[1]},
            {t[2], t[2]},
            {e[0], e[0]},
            {e[1], e[1]},
            {e[2], e[2]}});
  }
  for (std::size_t r = 0; r < c.rings.size(); ++r) {
    const auto& ring = c.rings[r];
    const int n = static_cast<int>(ring.size()), C = N + static_cast<int>(r);
    for (int k = 0; k < n; ++k) {
      const int q1 = ring[(k + 1) % n], q0 = ring[k], m = c.ring_edge_nodes[r][k];
      f(Patch{PatchNode{q1, q1}, {q0, q0}, {C, C}, {m, m}, {q0, C}, {C, q1}});
    }
  }
}

// The extended positions: the nodes, then the ring barycentres.
Points extended_positions(const Cavity& c, const Points& x) {
  Points X(3, x.cols() + static_cast<Eigen::Index>(c.rings.size()));
  X.leftCols(x.cols()) = x;
  const auto C = barycentres(c, x);
  for (std::size_t r = 0; r < C.size(); ++r) X.col(x.cols() + r) = C[r];
  return X;
}

// Maps a 3 (N + R) gradient or matrix on the extended set back to the nodes: P (3(N+R) x 3N).
Eigen::SparseMatrix<double> extension(const Cavity& c, Eigen::Index N) {
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index i = 0; i < 3 * N; ++i) t.emplace_back(i, i, 1.0);
  for (std::size_t r = 0; r < c.rings.size(); ++r) {
    const double w = 1.0 / static_cast<double>(c.rings[r].size());
    for (int v : c.rings[r])
      for (int k = 0; k < 3; ++k) t.emplace_back(3 * (N + r) + k, 3 * v + k, w);
  }
  Eigen::SparseMatrix<double> P(3 * (N + static_cast<Eigen::Index>(c.rings.size())), 3 * N);
  P.setFromTriplets(t.begin(), t.end());
  return P;
}

// One pass over the closed quadratic surface: at each rule point, f(w, N, Nx, Ne, x, t1, t2,
// patch) with x and its tangents t1 = dx/dxi, t2 = dx/deta.
template <class F>
void for_each_quadratic_point(const Cavity& c, const Points& X, Eigen::Index N, F&& f) {
  for_each_quadratic_patch(c, static_cast<int>(N), [&](const Patch& p) {
    Eigen::Matrix<double, 3, 6> P;
    for (int a = 0; a < 6; ++a) P.col(a) = 0.5 * (X.col(p[a].a) + X.col(p[a].b));
    for (const auto& q : kTriangleRule4) {
      double Nv[6], Nx[6], Ne[6];
      quadratic_triangle_shape(q.xi, q.eta, Nv, Nx, Ne);
      const Eigen::Vector3d x = P * Eigen::Map<const Eigen::Matrix<double, 6, 1>>(Nv);
      const Eigen::Vector3d t1 = P * Eigen::Map<const Eigen::Matrix<double, 6, 1>>(Nx);
      const Eigen::Vector3d t2 = P * Eigen::Map<const Eigen::Matrix<double, 6, 1>>(Ne);
      f(q.w, Nv, Nx, Ne, x, t1, t2, p);
    }
  });
}

double quadratic_volume(const Cavity& c, const Points& x) {
  Points X = extended_positions(c, x);
  X.colwise() -= Eigen::Vector3d(x.col(c.triangles.empty() ? 0 : c.triangles[0][0]));
  double V = 0;
  for_each_quadratic_point(
      c, X, x.cols(),
      [&](double w, const double*, const double*, const double*, const Eigen::Vector3d& p,
          const Eigen::Vector3d& t1, const Eigen::Vector3d& t2,
          const Patch&) { V += w / 3 * p.dot(t1.cross(t2)); });
  return V;
}

Eigen::VectorXd quadratic_gradient(const Cavity& c, const Points& x) {
  const Eigen::Index N = x.cols();
  const Points X = extended_positions(c, x);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(X.size());
  for_each_quadratic_point(
      c, X, N,
      [&](double w, const double* Nv, const double* Nx, const double* Ne, const Eigen::Vector3d& p,
          const Eigen::Vector3d& t1, const Eigen::Vector3d& t2, const Patch& patch) {
        const Eigen::Vector3d n = t1.cross(t2), a = t2.cross(p), b = p.cross(t1);
        for (int k = 0; k < 6; ++k) {
          const Eigen::Vector3d d = w / 3 * (Nv[k] * n + Nx[k] * a + Ne[k] * b);
          g.segment<3>(3 * patch[k].a) += 0.5 * d;
          g.segment<3>(3 * patch[k].b) += 0.5 * d;
        }
      });
  return extension(c, N).transpose() * g;
}

Eigen::SparseMatrix<double> quadratic_hessian(const Cavity& c, const Points& x) {
  const Eigen::Index N = x.cols();
  const Points X = extended_positions(c, x);
  std::vector<Eigen::Triplet<double>> trip;
  for_each_quadratic_patch(c, static_cast<int>(N), [&](const Patch& patch) {
    Eigen::Matrix<double, 3, 6> P;
    for (int a = 0; a < 6; ++a) P.col(a) = 0.5 * (X.col(patch[a].a) + X.col(patch[a].b));
    // The second derivative of [x, t1, t2] / 3 in the patch's nodes k (rows) and l (columns),
    // summed over the rule's points.
    Eigen::Matrix<double, 18, 18> H = Eigen::Matrix<double, 18, 18>::Zero();
    for (const auto& q : kTriangleRule4) {
      double Nv[6], Nx[6], Ne[6];
      quadratic_triangle_shape(q.xi, q.eta, Nv, Nx, Ne);
      const Eigen::Matrix3d S1 = skew(P * Eigen::Map<const Eigen::Matrix<double, 6, 1>>(Nx));
      const Eigen::Matrix3d S2 = skew(P * Eigen::Map<const Eigen::Matrix<double, 6, 1>>(Ne));
      const Eigen::Matrix3d Sx = skew(P * Eigen::Map<const Eigen::Matrix<double, 6, 1>>(Nv));
      for (int k = 0; k < 6; ++k)
        for (int l = 0; l < 6; ++l)
          H.block<3, 3>(3 * k, 3 * l) +=
              q.w / 3 *
              ((Nx[k] * Nv[l] - Nv[k] * Nx[l]) * S2 + (Nv[k] * Ne[l] - Ne[k] * Nv[l]) * S1 +
               (Ne[k] * Nx[l] - Nx[k] * Ne[l]) * Sx);
    }
    // A patch node is a point (weight 1) or a midpoint (1/2 on each end).
    auto ends = [&](const PatchNode& n, auto&& f) {
      if (n.a == n.b) {
        f(n.a, 1.0);
      } else {
        f(n.a, 0.5);
        f(n.b, 0.5);
      }
    };
    for (int k = 0; k < 6; ++k)
      for (int l = 0; l < 6; ++l)
        ends(patch[k], [&](int i, double wi) {
          ends(patch[l], [&](int j, double wj) {
            for (int r = 0; r < 3; ++r)
              for (int s = 0; s < 3; ++s)
                trip.emplace_back(3 * i + r, 3 * j + s, wi * wj * H(3 * k + r, 3 * l + s));
          });
        });
  });
  Eigen::SparseMatrix<double> He(X.size(), X.size());
  He.setFromTriplets(trip.begin(), trip.end());
  const Eigen::SparseMatrix<double> P = extension(c, N);
  return Eigen::SparseMatrix<double>(P.transpose() * He * P);
}

}  // namespace

Cavity quadratic_cavity(const Cavity& linear, const QuadraticMesh& mesh) {
  Cavity q = linear;
  q.edge_nodes.clear();
  for (const auto& t : linear.triangles) {
    const QuadraticTriangle e = mesh.triangle(t);
    if (e[3] < 0 || e[4] < 0 || e[5] < 0)
      fail_input("a cavity triangle ({}, {}, {}) is not on the mesh's cells", t[0], t[1], t[2]);
    q.edge_nodes.push_back({e[3], e[4], e[5]});
  }
  q.ring_edge_nodes.clear();
  for (const auto& ring : linear.rings) {
    std::vector<int> m;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const int node = mesh.edge_node(ring[k], ring[(k + 1) % ring.size()]);
      if (node < 0)
        fail_input("a ring edge ({}, {}) is not on the mesh's cells", ring[k],
                   ring[(k + 1) % ring.size()]);
      m.push_back(node);
    }
    q.ring_edge_nodes.push_back(std::move(m));
  }
  return q;
}

double cavity_volume(const Cavity& cavity, const Points& x) {
  if (cavity.quadratic()) return quadratic_volume(cavity, x);
  const auto C = barycentres(cavity, x);
  // Relative to a point near the surface: the sum is translation invariant for a closed
  // surface, and this keeps round-off small far from the origin.
  const Eigen::Vector3d o = cavity.triangles.empty()
                                ? Eigen::Vector3d::Zero()
                                : Eigen::Vector3d(x.col(cavity.triangles[0][0]));
  auto pos = [&](int v) -> Eigen::Vector3d {
    return (v >= 0 ? Eigen::Vector3d(x.col(v)) : C[-v - 1]) - o;
  };
  double six_v = 0;
  for_each_closed_triangle(
      cavity, [&](const ClosedTriangle& t) { six_v += pos(t[0]).dot(pos(t[1]).cross(pos(t[2]))); });
  return six_v / 6.0;
}

Eigen::VectorXd cavity_volume_gradient(const Cavity& cavity, const Points& x) {
  if (cavity.quadratic()) return quadratic_gradient(cavity, x);
  const auto C = barycentres(cavity, x);
  auto pos = [&](int v) -> Eigen::Vector3d {
    return v >= 0 ? Eigen::Vector3d(x.col(v)) : C[-v - 1];
  };
  Eigen::VectorXd g = Eigen::VectorXd::Zero(3 * x.cols());
  std::vector<Eigen::Vector3d> g_bary(C.size(), Eigen::Vector3d::Zero());
  auto add = [&](int v, const Eigen::Vector3d& d) {
    if (v >= 0)
      g.segment<3>(3 * v) += d;
    else
      g_bary[-v - 1] += d;
  };
  for_each_closed_triangle(cavity, [&](const ClosedTriangle& t) {
    const Eigen::Vector3d a = pos(t[0]), b = pos(t[1]), c = pos(t[2]);
    add(t[0], b.cross(c) / 6.0);
    add(t[1], c.cross(a) / 6.0);
    add(t[2], a.cross(b) / 6.0);
  });
  for (std::size_t r = 0; r < cavity.rings.size(); ++r) {
    const double w = 1.0 / static_cast<double>(cavity.rings[r].size());
    for (int v : cavity.rings[r]) g.segment<3>(3 * v) += w * g_bary[r];
  }
  return g;
}

void for_each_volume_hessian_block(
    const Cavity& cavity, const Points& x,
    const std::function<void(int, int, const Eigen::Matrix3d&)>& add) {
  if (cavity.quadratic()) {
    // The quadratic surface's Hessian, from its sparse form, one scalar at a time.
    const Eigen::SparseMatrix<double> H = quadratic_hessian(cavity, x);
    for (int k = 0; k < H.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(H, k); it; ++it) {
        Eigen::Matrix3d B = Eigen::Matrix3d::Zero();
        B(it.row() % 3, it.col() % 3) = it.value();
        add(static_cast<int>(it.row() / 3), static_cast<int>(it.col() / 3), B);
      }
    return;
  }
  const auto C = barycentres(cavity, x);
  auto pos = [&](int v) -> Eigen::Vector3d {
    return v >= 0 ? Eigen::Vector3d(x.col(v)) : C[-v - 1];
  };
  // Adds block H (rows: vertex p, columns: vertex q), spreading barycentres over their rings.
  auto add_block = [&](int p, int q, const Eigen::Matrix3d& H) {
    auto nodes = [&](int v, auto&& f) {
      if (v >= 0) return f(v, 1.0);
      const auto& ring = cavity.rings[-v - 1];
      for (int n : ring) f(n, 1.0 / static_cast<double>(ring.size()));
    };
    nodes(p,
          [&](int i, double wi) { nodes(q, [&](int j, double wj) { add(i, j, wi * wj * H); }); });
  };
  for_each_closed_triangle(cavity, [&](const ClosedTriangle& t) {
    // V = a.(b x c)/6: d2V/da db = -[c]x/6 and cyclically; the transposes fill the other side.
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
      const Eigen::Matrix3d H = -skew(pos(c)) / 6.0;
      add_block(a, b, H);
      add_block(b, a, H.transpose());
    }
  });
}

Eigen::SparseMatrix<double> cavity_volume_hessian(const Cavity& cavity, const Points& x) {
  if (cavity.quadratic()) return quadratic_hessian(cavity, x);
  std::vector<Eigen::Triplet<double>> trip;
  for_each_volume_hessian_block(cavity, x, [&](int i, int j, const Eigen::Matrix3d& B) {
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s)
        if (B(r, s) != 0) trip.emplace_back(3 * i + r, 3 * j + s, B(r, s));
  });
  Eigen::SparseMatrix<double> H(3 * x.cols(), 3 * x.cols());
  H.setFromTriplets(trip.begin(), trip.end());
  return H;
}

}  // namespace heart
