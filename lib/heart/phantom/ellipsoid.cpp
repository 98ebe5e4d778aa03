#include "heart/phantom/ellipsoid.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include "heart/core/error.h"

#include "heart/mesh/tet_mesh_ops.h"

namespace heart::phantom {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

double enclosed_volume(const TruncatedEllipsoid& e) {
  const double a = e.r_short, c = e.r_long, h = e.base_z;
  return kPi * a * a * ((h + c) - (h * h * h + c * c * c) / (3 * c * c));
}

SurfaceMesh ellipsoid_surface(const TruncatedEllipsoid& e, int nc, int nl) {
  if (nc < 3 || nl < 1) fail_runtime("ellipsoid resolution {}x{} is too coarse", nc, nl);
  if (!(std::abs(e.base_z) < e.r_long)) fail_runtime("base plane outside the ellipsoid");
  SurfaceMesh s;
  const double mu_base = -std::acos(e.base_z / e.r_long);
  s.points.resize(3, 1 + nc * nl);
  s.points.col(0) = Eigen::Vector3d(0, 0, -e.r_long);
  for (int i = 1; i <= nl; ++i) {
    const double mu = -kPi + (mu_base + kPi) * i / nl;
    for (int k = 0; k < nc; ++k) {
      const double th = 2 * kPi * k / nc;
      const double z = i == nl ? e.base_z : e.r_long * std::cos(mu);
      s.points.col(1 + (i - 1) * nc + k) = Eigen::Vector3d(
          e.r_short * std::sin(mu) * std::cos(th), e.r_short * std::sin(mu) * std::sin(th), z);
    }
  }
  auto id = [&](int i, int k) { return 1 + (i - 1) * nc + (k % nc); };
  for (int k = 0; k < nc; ++k) s.triangles.push_back({0, id(1, k + 1), id(1, k)});
  for (int i = 1; i < nl; ++i)
    for (int k = 0; k < nc; ++k) {
      s.triangles.push_back({id(i, k), id(i, k + 1), id(i + 1, k + 1)});
      s.triangles.push_back({id(i, k), id(i + 1, k + 1), id(i + 1, k)});
    }
  // Outward at the apex means pointing to -z; the winding above depends on the sign of sin(mu).
  const Triangle& t0 = s.triangles.front();
  const Eigen::Vector3d n =
      (s.points.col(t0[1]) - s.points.col(t0[0])).cross(s.points.col(t0[2]) - s.points.col(t0[0]));
  if (n.z() > 0)
    for (auto& t : s.triangles) std::swap(t[1], t[2]);
  return s;
}

ShellMesh ellipsoid_shell(const Shell& shell, int nc, int nl, int nt, bool mirrored) {
  if (nt < 1) fail_runtime("a shell needs at least one transmural layer");
  ShellMesh out;
  const int per_layer = 1 + nc * nl;
  std::vector<Triangle> layer_tris;
  out.mesh.points.resize(3, per_layer * (nt + 1));
  for (int j = 0; j <= nt; ++j) {
    const double f = static_cast<double>(j) / nt;
    TruncatedEllipsoid e{(1 - f) * shell.endo.r_short + f * shell.epi.r_short,
                         (1 - f) * shell.endo.r_long + f * shell.epi.r_long,
                         (1 - f) * shell.endo.base_z + f * shell.epi.base_z};
    const SurfaceMesh s = ellipsoid_surface(e, nc, nl);
    if (j == 0) layer_tris = s.triangles;
    out.mesh.points.middleCols(j * per_layer, per_layer) = s.points.colwise() + shell.offset;
  }
  // Prism (a,b,c) below, (a',b',c') above, split into 3 tets by the lowest-index rule.
  for (int j = 0; j < nt; ++j)
    for (const auto& t : layer_tris) {
      int v[6] = {t[0] + j * per_layer,       t[1] + j * per_layer,
                  t[2] + j * per_layer,       t[0] + (j + 1) * per_layer,
                  t[1] + (j + 1) * per_layer, t[2] + (j + 1) * per_layer};
      // Rotate/mirror the prism so that its smallest vertex (in the layer's order) is v[0].
      const bool reversed = mirrored && j % 2 == 1;
      int key[6];
      // Mirrored: the order within a layer reversed, the order of the layers kept.
      for (int i = 0; i < 6; ++i) key[i] = reversed ? v[i] - 2 * (v[i] % per_layer) : v[i];
      static constexpr int kPerm[6][6] = {{0, 1, 2, 3, 4, 5}, {1, 2, 0, 4, 5, 3},
                                          {2, 0, 1, 5, 3, 4}, {3, 5, 4, 0, 2, 1},
                                          {4, 3, 5, 1, 0, 2}, {5, 4, 3, 2, 1, 0}};
      const int m = static_cast<int>(std::min_element(key, key + 6) - key);
      int p[6], k[6];
      for (int i = 0; i < 6; ++i) p[i] = v[kPerm[m][i]], k[i] = key[kPerm[m][i]];
      if (std::min(k[1], k[5]) < std::min(k[2], k[4])) {
        out.mesh.tets.push_back({p[0], p[1], p[2], p[5]});
        out.mesh.tets.push_back({p[0], p[1], p[5], p[4]});
      } else {
        out.mesh.tets.push_back({p[0], p[1], p[2], p[4]});
        out.mesh.tets.push_back({p[0], p[4], p[2], p[5]});
      }
      out.mesh.tets.push_back({p[0], p[4], p[5], p[3]});
    }
  orient_positively(out.mesh.points, out.mesh.tets);
  for (const auto& f : boundary_faces(out.mesh)) {
    const int l0 = f.tri[0] / per_layer, l1 = f.tri[1] / per_layer, l2 = f.tri[2] / per_layer;
    if (l0 == 0 && l1 == 0 && l2 == 0)
      out.endo.push_back(f.tri);
    else if (l0 == nt && l1 == nt && l2 == nt)
      out.epi.push_back(f.tri);
    else
      out.base.push_back(f.tri);
  }
  return out;
}

}  // namespace heart::phantom
