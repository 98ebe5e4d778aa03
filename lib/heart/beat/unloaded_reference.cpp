#include "heart/beat/unloaded_reference.h"

#include <spdlog/spdlog.h>

#include "heart/core/error.h"
#include "heart/core/units.h"

namespace heart::beat {

UnloadedReference unload_reference(const TetMesh& mesh, const SurfaceMesh& surfaces,
                                   const BeatParameters& params, const ModelOptions& model,
                                   const std::string& source, const Points* start,
                                   const mech::UnloadOptions& options) {
  if (start && (start->rows() != 3 || start->cols() != mesh.points.cols()))
    fail_input("{}: the starting reference has {} points, the mesh {}", source, start->cols(),
               mesh.points.cols());
  UnloadedReference u;
  // The cavities (built on the mesh, whatever the reference) and pressures of the first model.
  std::vector<Cavity> cavities;
  auto load = [&](const Points& X, const Points* guess) {
    BeatModel m(mesh, surfaces, params, model, source, &X);
    if (cavities.empty()) {
      cavities = m.cavities;
      for (int v = 0; v < m.ventricles(); ++v) u.preload_pressure[v] = m.preload_pressure[v];
    }
    Points x = m.preload(guess);
    u.solver.add(m.solver->totals());
    return x;
  };
  try {
    u.reference =
        mech::unload(mesh.points, start ? *start : mesh.points, mesh.tets, load, options, u.report);
  } catch (const RuntimeError& e) {
    fail_runtime("{}: unloading to the end-diastolic pressures failed: {}", source, e.what());
  }
  u.ventricles = static_cast<int>(cavities.size());
  for (int v = 0; v < u.ventricles; ++v) {
    u.image_volume[v] = cavity_volume(cavities[v], mesh.points);
    u.reference_volume[v] = cavity_volume(cavities[v], u.reference);
    spdlog::info("{} unloaded from {:.2f} mL at {:.3f} kPa to {:.2f} mL ({:+.1f}%)",
                 v == 0 ? "LV" : "RV", u.image_volume[v] / units::mL,
                 u.preload_pressure[v] / units::kPa, u.reference_volume[v] / units::mL,
                 100 * (u.reference_volume[v] / u.image_volume[v] - 1));
  }
  spdlog::info("unloaded in {} iterations ({:.1f} s): largest distance {:.3g} mm",
               u.report.iterations, u.report.seconds, u.report.residuals.back() / units::mm);
  return u;
}

TetMesh unloaded_mesh(const TetMesh& mesh, const Points& reference) {
  TetMesh out = mesh;
  out.points = reference;
  out.point_data["displacement_mm"] = displacement_mm(reference, mesh.points);
  return out;
}

Points reference_positions(const TetMesh& file, const TetMesh& mesh, const std::string& source) {
  if (file.points.cols() != mesh.points.cols() || file.tets != mesh.tets)
    fail_input(
        "{}: a reference must have the mesh's points and cells ({} points and {} cells, the "
        "mesh {} and {}): unload this mesh",
        source, file.points.cols(), file.tets.size(), mesh.points.cols(), mesh.tets.size());
  return file.points;
}

std::vector<std::pair<std::string, double>> unload_rows(const UnloadedReference& u) {
  std::vector<std::pair<std::string, double>> rows;
  const char* names[2] = {"LV", "RV"};
  for (int v = 0; v < u.ventricles; ++v) {
    const std::string n = names[v];
    rows.insert(rows.end(),
                {{"unload_P_" + n + "_kPa", u.preload_pressure[v] / units::kPa},
                 {"unload_image_V_" + n + "_mL", u.image_volume[v] / units::mL},
                 {"unload_reference_V_" + n + "_mL", u.reference_volume[v] / units::mL}});
  }
  rows.insert(rows.end(), {{"unload_iterations", double(u.report.iterations)},
                           {"unload_distance_mm", u.report.residuals.back() / units::mm},
                           {"unload_newton_iterations", double(u.solver.iterations)},
                           {"unload_s", u.report.seconds}});
  return rows;
}

}  // namespace heart::beat
