#include "heart/fibres/rule_based.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "heart/core/error.h"
#include "heart/fibres/laplace.h"

namespace heart {

FibreField rule_based_fibres(const TetMesh& mesh, const SurfaceMesh& s, const FibreOptions& o,
                             const std::string& source) {
  std::vector<int> nodes_of[5];
  for (int t = 1; t <= 4; ++t)
    nodes_of[t] = unique_nodes(tagged_mesh_triangles(s, t, mesh.points.cols(), source));
  if (nodes_of[1].empty())
    fail_input("{}: no LV endocardium (tag 1): heart-fibres needs tags 1 and 3", source);
  if (nodes_of[3].empty())
    fail_input("{}: no epicardium (tag 3): heart-fibres needs tags 1 and 3", source);
  const bool has_rv = !nodes_of[2].empty();

  auto potential = [&](int one) {
    std::vector<std::pair<int, double>> bc;
    for (int t : {1, 2, 3})
      for (int v : nodes_of[t]) bc.emplace_back(v, t == one ? 1.0 : 0.0);
    // A node on two surfaces (a ring) takes the last value: endocardia before epicardium.
    return solve_laplace(mesh, bc);
  };
  const auto phi_lv = potential(1), phi_epi = potential(3);
  const auto phi_rv = has_rv ? potential(2) : std::vector<double>(mesh.points.cols(), 0.0);

  // Long axis: apex (the LV's epicardial node farthest from the base) to the base, the barycentre
  // of the LV's mitral and aortic ring nodes (of all ring nodes if there are none).
  FibreField out;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  int n_ring = 0;
  if (auto it = s.point_data.find("valve"); it != s.point_data.end()) {
    const auto& valve = it->second.values;
    const auto& ids = s.point_data.at("mesh_point_id").values;  // present: checked above
    const bool lv_rings =
        std::any_of(valve.begin(), valve.end(), [](double v) { return v == 1 || v == 2; });
    for (Eigen::Index i = 0; i < s.points.cols(); ++i)
      if (lv_rings ? (valve[i] == 1 || valve[i] == 2) : valve[i] > 0) {
        if (!(ids[i] >= 0 && ids[i] < static_cast<double>(mesh.points.cols())))
          fail_input("{}: mesh_point_id {} is not a mesh point", source, ids[i]);
        base += mesh.points.col(static_cast<int>(ids[i])), ++n_ring;
      }
  }
  if (!n_ring)
    fail_input("{}: no point array 'valve' marking the rings (heart-mesh writes it)", source);
  base /= n_ring;
  // The LV apex: among epicardial nodes nearer the LV endocardium than the RV's.
  auto points_of = [&](const std::vector<int>& nodes) {
    Points p(3, static_cast<Eigen::Index>(nodes.size()));
    for (std::size_t i = 0; i < nodes.size(); ++i) p.col(i) = mesh.points.col(nodes[i]);
    return p;
  };
  const Points lv_endo = points_of(nodes_of[1]), rv_endo = points_of(nodes_of[2]);
  double far = -1;
  for (int v : nodes_of[3]) {
    const Eigen::Vector3d x = mesh.points.col(v);
    const double d = (x - base).norm();
    if (d <= far) continue;
    const double to_lv = (lv_endo.colwise() - x).colwise().squaredNorm().minCoeff();
    if (has_rv && (rv_endo.colwise() - x).colwise().squaredNorm().minCoeff() < to_lv) continue;
    far = d;
    out.apex = x;
  }
  const Eigen::Vector3d u = (base - out.apex).normalized();
  out.long_axis = u;

  std::vector<double> e_node_lv(phi_lv.size()), e_node_rv(phi_rv.size());
  for (std::size_t v = 0; v < phi_lv.size(); ++v)
    e_node_lv[v] = 1 - phi_lv[v], e_node_rv[v] = 1 - phi_rv[v];
  const auto grad_lv = cell_gradients(mesh, e_node_lv), grad_rv = cell_gradients(mesh, e_node_rv);
  const double deg = M_PI / 180;
  for (std::size_t c = 0; c < mesh.tets.size(); ++c) {
    double lv = 0, rv = 0, epi = 0;
    for (int v : mesh.tets[c]) lv += phi_lv[v] / 4, rv += phi_rv[v] / 4, epi += phi_epi[v] / 4;
    const bool rv_wall = has_rv && rv > lv && epi > lv;
    const double e = std::clamp(rv_wall ? 1 - rv : 1 - lv, 0.0, 1.0);
    Eigen::Vector3d r = rv_wall ? grad_rv[c] : grad_lv[c];
    r = r.norm() > 0 ? r.normalized() : Eigen::Vector3d::UnitX();
    Eigen::Vector3d circ = u.cross(r);
    if (circ.norm() < 1e-6) circ = r.unitOrthogonal();  // at the apex, r is along u
    circ.normalize();
    const Eigen::Vector3d u_perp = r.cross(circ).normalized();  // u minus its r part, unit
    const double alpha = (o.endo_angle + (o.epi_angle - o.endo_angle) * e) * deg;
    out.fibre.push_back((std::cos(alpha) * circ + std::sin(alpha) * u_perp).normalized());
    out.transmural.push_back(e);
  }
  return out;
}

}  // namespace heart
