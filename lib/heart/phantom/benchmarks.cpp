#include "heart/phantom/benchmarks.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/fibres/laplace.h"
#include "heart/mesh/tet_mesh_ops.h"
#include "heart/mesh/tet_quadrature.h"
#include "heart/phantom/ellipsoid.h"

namespace heart::phantom {

namespace {

// The shell's cells as region 1 and its surfaces tagged 1 (endocardium), 3 (epicardium) and
// 4 (base), on out.mesh's points.
void tag_shell(const ShellMesh& s, TaggedMesh& out) {
  out.mesh.cell_data["region"] = {1, true, std::vector<double>(out.mesh.tets.size(), 1.0)};
  std::vector<Triangle> tris;
  std::vector<int> tags;
  for (const auto& [faces, tag] :
       {std::pair{&s.endo, 1}, std::pair{&s.epi, 3}, std::pair{&s.base, 4}})
    for (const auto& t : *faces) tris.push_back(t), tags.push_back(tag);
  out.surfaces = extract_surface(out.mesh.points, tris, tags);
}

// Problem 3's fibre at x (see land_ellipsoid).
Eigen::Vector3d land_fibre(const Eigen::Vector3d& x, double endo_angle, double epi_angle) {
  using units::mm;
  const double rho = std::hypot(x.x(), x.y()), phi = std::atan2(x.y(), x.x());
  // t from (rho / r_s(t))^2 + (z / r_l(t))^2 = 1, which decreases in t: bisection.
  double lo = -0.5, hi = 1.5;
  for (int it = 0; it < 100; ++it) {
    const double tm = 0.5 * (lo + hi), rs = (7 + 3 * tm) * mm, rl = (17 + 3 * tm) * mm;
    (std::pow(rho / rs, 2) + std::pow(x.z() / rl, 2) > 1 ? lo : hi) = tm;
  }
  const double tt = std::clamp(0.5 * (lo + hi), 0.0, 1.0);
  const double rs = (7 + 3 * tt) * mm, rl = (17 + 3 * tt) * mm;
  // The meridian (r_s sin s) e_rho - (r_l cos s) z, s = 0 at the apex; its tangent towards
  // the base is r_s cos s e_rho + r_l sin s z.
  const double sp = std::atan2(rho / rs, -x.z() / rl);
  const Eigen::Vector3d e_rho(std::cos(phi), std::sin(phi), 0);
  const Eigen::Vector3d m =
      (rs * std::cos(sp) * e_rho + rl * std::sin(sp) * Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d c(-std::sin(phi), std::cos(phi), 0);
  const double a = (endo_angle + tt * (epi_angle - endo_angle)) * M_PI / 180;
  return std::cos(a) * c + std::sin(a) * m;
}

}  // namespace

TaggedMesh land_ellipsoid(int n, int layers, bool mirrored, double endo_angle, double epi_angle) {
  using units::mm;
  if (n < 1) fail_input("--resolution must be at least 1");
  if (layers < 0) fail_input("--wall-layers must be at least 1");
  Shell shell;
  shell.endo = {7 * mm, 17 * mm, 5 * mm};
  shell.epi = {10 * mm, 20 * mm, 5 * mm};
  ShellMesh s = ellipsoid_shell(shell, 20 * n, 10 * n, layers > 0 ? layers : n, mirrored);
  TaggedMesh out;
  out.mesh = std::move(s.mesh);
  tag_shell(s, out);
  // Problem 3's fibres at the cell centres and at the points of the quadratic cell's rule.
  DataArray fibre{3, false, {}}, fibre_points{12, false, {}};
  for (const auto& t : out.mesh.tets) {
    Eigen::Matrix<double, 3, 4> v;
    for (int a = 0; a < 4; ++a) v.col(a) = out.mesh.points.col(t[a]);
    const Eigen::Vector3d f = land_fibre(v.rowwise().mean(), endo_angle, epi_angle);
    fibre.values.insert(fibre.values.end(), {f.x(), f.y(), f.z()});
    const Eigen::Matrix<double, 3, 4> p = tet_rule4_points(v);
    for (int q = 0; q < 4; ++q) {
      const Eigen::Vector3d fq = land_fibre(p.col(q), endo_angle, epi_angle);
      fibre_points.values.insert(fibre_points.values.end(), {fq.x(), fq.y(), fq.z()});
    }
  }
  out.mesh.cell_data["fibre"] = std::move(fibre);
  out.mesh.cell_data["fibre_points"] = std::move(fibre_points);
  return out;
}

namespace {

// The benchmark's fibre f and sheet n0 at x (benchmark frame, metres) for the wall coordinate t.
std::pair<Eigen::Vector3d, Eigen::Vector3d> arostica_fibre(const Eigen::Vector3d& x, double t) {
  using units::mm;
  const double rl = (90 + 7 * t) * mm, rs = (25 + 10 * t) * mm;
  const double mu = std::atan2(std::hypot(x.y(), x.z()) / rs, x.x() / rl);
  const double th = M_PI - std::atan2(x.z(), -x.y());
  const Eigen::Vector3d e_mu = Eigen::Vector3d(-rl * std::sin(mu), rs * std::cos(mu) * std::cos(th),
                                               rs * std::cos(mu) * std::sin(th))
                                   .normalized();
  const Eigen::Vector3d e_th(0, -std::sin(th), std::cos(th));
  const double a = (-60 + 120 * t) * M_PI / 180;
  const Eigen::Vector3d f = (std::sin(a) * e_mu + std::cos(a) * e_th).normalized();
  const Eigen::Vector3d s0 = e_mu.cross(e_th).normalized();
  return {f, f.cross(s0).normalized()};
}

// The benchmark's fibres on out.mesh, the wall coordinate from the endocardial (0) and
// epicardial (1) triangles.
void put_arostica_fibres(TaggedMesh& out, const std::vector<Triangle>& endo,
                         const std::vector<Triangle>& epi) {
  // The wall coordinate: Laplace with 0 on the endocardium, 1 on the epicardium.
  std::vector<std::pair<int, double>> dirichlet;
  std::vector<char> seen(out.mesh.points.cols(), 0);
  for (const auto& [faces, value] : {std::pair{&endo, 0.0}, std::pair{&epi, 1.0}})
    for (const auto& t : *faces)
      for (int a : t)
        if (!seen[a]) seen[a] = 1, dirichlet.emplace_back(a, value);
  const std::vector<double> wall = solve_laplace(out.mesh, dirichlet);
  DataArray fibre{3, false, {}}, sheet{3, false, {}}, fibre_points{12, false, {}},
      sheet_points{12, false, {}};
  auto put = [](DataArray& d, const Eigen::Vector3d& v) {
    d.values.insert(d.values.end(), {v.x(), v.y(), v.z()});
  };
  for (const auto& t : out.mesh.tets) {
    Eigen::Matrix<double, 3, 4> v;
    for (int a = 0; a < 4; ++a) v.col(a) = out.mesh.points.col(t[a]);
    double tc = 0;
    for (int a : t) tc += wall[a] / 4;
    const auto [f, sh] = arostica_fibre(v.rowwise().mean(), tc);
    put(fibre, f);
    put(sheet, sh);
    const Eigen::Matrix<double, 3, 4> q = tet_rule4_points(v);
    for (int k = 0; k < 4; ++k) {
      double l[4];
      tet_rule4_barycentric(k, l);
      double tq = 0;
      for (int a = 0; a < 4; ++a) tq += l[a] * wall[t[a]];
      const auto [fq, sq] = arostica_fibre(q.col(k), tq);
      put(fibre_points, fq);
      put(sheet_points, sq);
    }
  }
  out.mesh.cell_data["fibre"] = std::move(fibre);
  out.mesh.cell_data["sheet"] = std::move(sheet);
  out.mesh.cell_data["fibre_points"] = std::move(fibre_points);
  out.mesh.cell_data["sheet_points"] = std::move(sheet_points);
}

}  // namespace

TaggedMesh arostica_ellipsoid(int n) {
  using units::mm;
  if (n < 1) fail_input("--resolution must be at least 1");
  // Built with the long axis z (ellipsoid_shell's), then turned to the benchmark's x by the
  // cyclic map (x, y, z) -> (z, x, y), a rotation.
  Shell shell;
  shell.endo = {25 * mm, 90 * mm, 90 * mm * 5 / 17};
  shell.epi = {35 * mm, 97 * mm, 97 * mm * 5 / 20};
  ShellMesh s = ellipsoid_shell(shell, 24 * n, 12 * n, 2 * n);
  TaggedMesh out;
  out.mesh = std::move(s.mesh);
  Points p(3, out.mesh.points.cols());
  p.row(0) = out.mesh.points.row(2);
  p.row(1) = out.mesh.points.row(0);
  p.row(2) = out.mesh.points.row(1);
  out.mesh.points = p;
  tag_shell(s, out);
  put_arostica_fibres(out, s.endo, s.epi);
  return out;
}

TaggedMesh arostica_ellipsoid(TetMesh mesh, const std::vector<Triangle>& triangles,
                              const std::vector<int>& tags, const std::string& source) {
  if (triangles.size() != tags.size())
    fail_input("{}: {} triangles but {} tags", source, triangles.size(), tags.size());
  TaggedMesh out;
  out.mesh = std::move(mesh);
  orient_positively(out.mesh.points, out.mesh.tets);
  // Every boundary face tagged with one of the benchmark's surfaces, and no other face: an
  // untagged face, or one inside the wall, would be a surface the problem does not define.
  for (std::size_t f = 0; f < triangles.size(); ++f)
    if (tags[f] != 1 && tags[f] != 3 && tags[f] != 4)
      fail_input(
          "{}: triangle {} has the tag {}; the benchmark's surfaces are 1 (endocardium), "
          "3 (epicardium) and 4 (base)",
          source, f + 1, tags[f]);
  for (int tag : {1, 3, 4})
    if (std::find(tags.begin(), tags.end(), tag) == tags.end())
      fail_input("{}: no triangle has the tag {} (1 endocardium, 3 epicardium, 4 base)", source,
                 tag);
  // Each triangle wound outwards as its boundary face; a face claimed twice, or not on the
  // boundary, is refused, and so is a boundary face left without a tag.
  std::map<Triangle, Triangle> boundary = boundary_by_nodes(out.mesh);
  std::vector<Triangle> faces;
  faces.reserve(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const auto it = boundary.find(sorted_nodes(triangles[f]));
    if (it == boundary.end())
      fail_input(
          "{}: triangle {} (tag {}) is not a boundary face of the tetrahedra, or is there "
          "twice",
          source, f + 1, tags[f]);
    faces.push_back(it->second);
    boundary.erase(it);
  }
  if (!boundary.empty())
    fail_input(
        "{}: {} boundary faces of the tetrahedra have no tagged triangle; the benchmark "
        "needs every face on 1 (endocardium), 3 (epicardium) or 4 (base)",
        source, boundary.size());
  std::vector<Triangle> by_tag[5];
  for (std::size_t f = 0; f < faces.size(); ++f) by_tag[tags[f]].push_back(faces[f]);
  out.mesh.cell_data["region"] = {1, true, std::vector<double>(out.mesh.tets.size(), 1.0)};
  out.surfaces = extract_surface(out.mesh.points, faces, tags);
  put_arostica_fibres(out, by_tag[1], by_tag[3]);
  return out;
}

TaggedMesh land_beam(double h) {
  using units::mm;
  TaggedMesh out;
  out.mesh = slab(Eigen::Vector3d(10, 1, 1) * mm, h, {1, 0, 0});
  std::vector<Triangle> tris;
  std::vector<int> tags;
  const double tol = 1e-9 * mm;
  for (const auto& f : boundary_faces(out.mesh)) {
    double xmax = 0, zmax = 0;
    for (int a : f.tri) {
      xmax = std::max(xmax, std::abs(out.mesh.points(0, a)));
      zmax = std::max(zmax, std::abs(out.mesh.points(2, a)));
    }
    tris.push_back(f.tri);
    tags.push_back(xmax < tol ? 1 : zmax < tol ? 2 : 3);
  }
  out.surfaces = extract_surface(out.mesh.points, tris, tags);
  return out;
}

TetMesh slab(const Eigen::Vector3d& size, double h, const Eigen::Vector3d& fibre) {
  if (!(h > 0) || (size.array() <= 0).any()) fail_input("slab size and spacing must be positive");
  if (fibre.norm() == 0) fail_input("--fibre must not be the zero vector");
  int n[3];
  for (int a = 0; a < 3; ++a) {
    n[a] = static_cast<int>(std::lround(size[a] / h));
    if (n[a] < 1 || std::abs(n[a] * h - size[a]) > 1e-9 * size[a])
      fail_input("the slab size must be a multiple of the spacing ({} m / {} m)", size[a], h);
  }
  TetMesh m;
  auto id = [&](int i, int j, int k) { return (k * (n[1] + 1) + j) * (n[0] + 1) + i; };
  m.points.resize(3, (n[0] + 1) * (n[1] + 1) * (n[2] + 1));
  for (int k = 0; k <= n[2]; ++k)
    for (int j = 0; j <= n[1]; ++j)
      for (int i = 0; i <= n[0]; ++i) m.points.col(id(i, j, k)) = Eigen::Vector3d(i, j, k) * h;
  // Kuhn split: the six monotone paths from corner 0 to corner 7 of each cube.
  static constexpr int kPaths[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                       {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        for (const auto& path : kPaths) {
          int c[3] = {i, j, k};
          Tetrahedron t;
          t[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[path[s]];
            t[s + 1] = id(c[0], c[1], c[2]);
          }
          m.tets.push_back(t);
        }
  orient_positively(m.points, m.tets);
  const Eigen::Vector3d f = fibre.normalized();
  DataArray fib{3, false, {}};
  for (std::size_t c = 0; c < m.tets.size(); ++c)
    fib.values.insert(fib.values.end(), {f.x(), f.y(), f.z()});
  m.cell_data["fibre"] = std::move(fib);
  m.cell_data["region"] = {1, true, std::vector<double>(m.tets.size(), 1.0)};
  return m;
}

}  // namespace heart::phantom
