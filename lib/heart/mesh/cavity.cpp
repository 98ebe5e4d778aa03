#include "heart/mesh/cavity.h"

#include <Eigen/Geometry>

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

}  // namespace

double cavity_volume(const Cavity& cavity, const Points& x) {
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

Eigen::SparseMatrix<double> cavity_volume_hessian(const Cavity& cavity, const Points& x) {
  const auto C = barycentres(cavity, x);
  auto pos = [&](int v) -> Eigen::Vector3d {
    return v >= 0 ? Eigen::Vector3d(x.col(v)) : C[-v - 1];
  };
  std::vector<Eigen::Triplet<double>> trip;
  // Adds block H (rows: vertex p, columns: vertex q), spreading barycentres over their rings.
  auto add_block = [&](int p, int q, const Eigen::Matrix3d& H) {
    auto nodes = [&](int v, auto&& f) {
      if (v >= 0) return f(v, 1.0);
      const auto& ring = cavity.rings[-v - 1];
      for (int n : ring) f(n, 1.0 / static_cast<double>(ring.size()));
    };
    nodes(p, [&](int i, double wi) {
      nodes(q, [&](int j, double wj) {
        for (int r = 0; r < 3; ++r)
          for (int s = 0; s < 3; ++s)
            if (H(r, s) != 0) trip.emplace_back(3 * i + r, 3 * j + s, wi * wj * H(r, s));
      });
    });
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
  Eigen::SparseMatrix<double> H(3 * x.cols(), 3 * x.cols());
  H.setFromTriplets(trip.begin(), trip.end());
  return H;
}

}  // namespace heart
