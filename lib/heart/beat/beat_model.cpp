#include "heart/beat/beat_model.h"

#include <spdlog/spdlog.h>

#include "heart/circulation/ventricle_flow.h"
#include "heart/core/error.h"
#include "heart/mech/unloading.h"
#include "heart/mesh/surface_repair.h"
#include "heart/mesh/tet_mesh_ops.h"

namespace heart::beat {
BeatModel::BeatModel(const TetMesh& mesh, const SurfaceMesh& surfaces, const BeatParameters& params,
                     const ModelOptions& options, const std::string& source,
                     const Points* reference)
    : preload_steps(options.preload_steps) {
  const Eigen::Index nn = mesh.points.cols();
  const std::string surf_source = source + " surfaces";
  reference_mesh.tets = mesh.tets;
  reference_mesh.cell_data = mesh.cell_data;
  reference_mesh.points = reference ? *reference : mesh.points;
  if (reference_mesh.points.cols() != nn)
    fail_input("{}: the reference has {} points, the mesh {}", source, reference_mesh.points.cols(),
               nn);
  if (reference) mech::pull_back_fibres(reference_mesh, mesh.points);
  std::vector<Eigen::Matrix3d> frames = mech::fibre_frames(reference_mesh, source);
  for (int tag : {1, 2}) {
    const auto tris = tagged_mesh_triangles(surfaces, tag, nn, surf_source);
    if (tris.empty()) {
      if (tag == 1) fail_input("{}: no LV endocardium (tag 1)", surf_source);
      continue;
    }
    cavities.push_back(
        repair_surface(mesh.points, tris, 0, fmt::format("{} (tag {})", surf_source, tag)).cavity);
  }
  const auto& pp = params.passive;
  solid = std::make_unique<mech::Solid>(
      reference_mesh, std::make_shared<mech::MooneyRivlin>(pp.c1, pp.c2), std::move(frames),
      mech::SolidOptions{
          options.plain_p1 ? mech::VolumeTreatment::element : mech::VolumeTreatment::nodal, pp.K,
          options.plain_p1 ? 0.0 : pp.element_fraction});
  // Boundary conditions.
  constraints.fixed.assign(3 * nn, 0);
  const auto base = tagged_mesh_triangles(surfaces, 4, nn, surf_source);
  if (params.boundary.k_base > 0 || params.boundary.c_base > 0) {
    if (base.empty()) fail_input("{}: no base (tag 4) for the base springs", surf_source);
    const NodeAreas a = node_areas(mesh, base);
    auto& springs = constraints.springs;
    springs.nodes = a.nodes;
    for (double A : a.area) {
      springs.stiffness.push_back(params.boundary.k_base * A);
      if (params.boundary.c_base > 0) springs.damping.push_back(params.boundary.c_base * A);
    }
  }
  if (params.boundary.pericardium_stiffness > 0) {
    const auto epi = tagged_mesh_triangles(surfaces, 3, nn, surf_source);
    if (epi.empty()) fail_input("{}: no epicardium (tag 3) for the pericardium", surf_source);
    const NodeAreas a = node_areas(mesh, epi);
    auto& contact = constraints.contact;
    contact.nodes = a.nodes;
    contact.normals = a.normal;
    // The contact measures from the reference positions: the gap there is the offset plus
    // the image's displacement from the reference along the normal.
    for (std::size_t i = 0; i < a.nodes.size(); ++i) {
      const int n = a.nodes[i];
      contact.gap.push_back(params.boundary.pericardium_offset +
                            (mesh.points.col(n) - reference_mesh.points.col(n)).dot(a.normal[i]));
      contact.stiffness.push_back(params.boundary.pericardium_stiffness * a.area[i]);
    }
  }
  std::vector<mech::CavityLoad> loads;
  const circulation::VentricleCirculation* circ[2] = {&params.lv, &params.rv};
  for (std::size_t v = 0; v < cavities.size(); ++v) {
    preload_pressure[v] = circulation::atrial_pressure(circ[v]->atrium, 0.0);
    loads.push_back({cavities[v], {0, preload_pressure[v]}});
  }
  mechanics =
      std::make_unique<mech::Mechanics>(*solid, constraints, loads, std::vector<mech::FaceLoad>{});
  solver = std::make_unique<mech::StaticSolver>(*mechanics, options.newton);
}

Points BeatModel::preload(const Points* guess) {
  for (int v = 0; v < ventricles(); ++v)
    mechanics->cavity_loads()[v].pressure = {0, preload_pressure[v]};
  if (guess) {
    Points x = *guess;
    try {
      if (solver->newton(x, 1.0).converged) return x;
    } catch (const RuntimeError& e) {
      spdlog::debug("preload from the guess failed ({}): the load ramp instead", e.what());
    }
    solid->reset_linearisation();
  }
  Points x = reference();
  solver->solve(x, preload_steps, nullptr);
  return x;
}

}  // namespace heart::beat
