#include "heart/observe/cavity_series.h"

#include <spdlog/spdlog.h>

#include <cmath>

#include "heart/cli/progress.h"
#include "heart/core/error.h"
#include "heart/io/vtk_files.h"

namespace heart {

SurfaceSeriesVolumes surface_series_volumes(const std::vector<std::filesystem::path>& files,
                                            double weld_tolerance) {
  SurfaceSeriesVolumes out;
  if (files.empty()) return out;
  const SurfaceMesh first = io::read_surface(files[0]);
  RepairedSurface repaired =
      repair_surface(first.points, first.triangles, weld_tolerance, files[0].string());
  out.report = repaired.report;
  out.volume.push_back(cavity_volume(repaired.cavity, first.points));
  cli::Progress progress("volumes " + files[0].parent_path().filename().string(), files.size());
  progress.advance();
  for (std::size_t k = 1; k < files.size(); ++k) {
    const SurfaceMesh s = io::read_surface(files[k]);
    if (s.points.cols() != first.points.cols() || s.triangles != first.triangles)
      fail_input(
          "{}: {} points and {} triangles, frame 0 ({}) has {} and {}, with the same "
          "connectivity expected: a series must share one topology",
          files[k].string(), s.points.cols(), s.triangles.size(), files[0].string(),
          first.points.cols(), first.triangles.size());
    out.volume.push_back(cavity_volume(repaired.cavity, s.points));
    progress.advance();
  }
  return out;
}

std::vector<NamedCavity> mesh_cavities(const SurfaceMesh& surfaces, const std::string& source,
                                       Eigen::Index n_mesh_points) {
  const std::size_t nt = surfaces.triangles.size();
  const DataArray& tag = require_array(surfaces.cell_data, "tag", 1, nt, source);
  const DataArray& ids = require_array(surfaces.point_data, "mesh_point_id", 1,
                                       static_cast<std::size_t>(surfaces.points.cols()), source);
  for (double id : ids.values)
    if (id < 0 || id >= static_cast<double>(n_mesh_points) || id != std::floor(id))
      fail_input(
          "{}: mesh_point_id {} is not a point of the mesh ({} points): surfaces and "
          "mesh do not belong together",
          source, id, n_mesh_points);
  std::vector<NamedCavity> out;
  for (const auto& [name, value] : {std::pair{"LV", 1}, std::pair{"RV", 2}}) {
    std::vector<Triangle> tris;
    for (std::size_t t = 0; t < nt; ++t)
      if (tag.values[t] == value) {
        const Triangle& s = surfaces.triangles[t];
        tris.push_back({static_cast<int>(ids.values[s[0]]), static_cast<int>(ids.values[s[1]]),
                        static_cast<int>(ids.values[s[2]])});
      }
    if (tris.empty()) continue;
    // Positions are not needed to orient and find openings from shared indices, but the
    // volume sign is: use the surface's own coordinates, scattered to mesh numbering.
    Points x = Points::Zero(3, n_mesh_points);
    for (Eigen::Index i = 0; i < surfaces.points.cols(); ++i)
      x.col(static_cast<Eigen::Index>(ids.values[i])) = surfaces.points.col(i);
    RepairedSurface r = repair_surface(x, tris, 0.0, fmt::format("{} (tag {})", source, value));
    out.push_back({name, std::move(r.cavity), r.report});
  }
  if (out.empty())
    fail_input("{}: no triangles with tag 1 (LV endocardium) or 2 (RV endocardium)", source);
  return out;
}

}  // namespace heart
