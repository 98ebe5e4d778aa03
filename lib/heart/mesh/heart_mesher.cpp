#include "heart/mesh/heart_mesher.h"

#include <spdlog/spdlog.h>

#include <cmath>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/mesh/cavity.h"
#include "heart/mesh/surface_repair.h"

namespace heart {
namespace {

double cavity_of(const Points& x, const std::vector<Triangle>& faces) {
  if (faces.empty()) return 0;
  return cavity_volume(repair_surface(x, faces, 0.0, "cavity").cavity, x);
}

// Sizes for a target: facet and cell sizes h, facet distance h / 6; a first guess from the
// myocardial volume (CGAL's meshes hold about 0.2 h^3 per tetrahedron), then corrected by the
// count obtained.
MeshingCriteria with_size(MeshingCriteria c, double h) {
  c.facet_size = c.cell_size = h;
  c.facet_distance = h / 6;
  return c;
}

}  // namespace

HeartMesh mesh_heart(Image image, const HeartMeshOptions& o, const std::string& source) {
  HeartMesh out;
  if (o.resample) image = resample_labels(image, *o.resample);
  out.preprocess = preprocess_labels(image, o.labels, source);
  const double voxel = image.spacing.prod();
  std::size_t n_myo = 0, n_lv = 0, n_rv = 0;
  for (float v : image.data) {
    n_myo += v == o.labels.myocardium;
    n_lv += v == o.labels.lv;
    n_rv += v == o.labels.rv;
  }
  out.label_lv = n_lv * voxel;
  out.label_rv = n_rv * voxel;

  out.criteria = o.criteria;
  if (o.target_cells) {
    const double target = *o.target_cells;
    if (target < 100) fail_input("--target-cells {} is too small", *o.target_cells);
    double h = std::cbrt(n_myo * voxel / (0.2 * target));
    // Cells much smaller than a voxel resolve nothing the image holds.
    const double h_min = 0.5 * image.spacing.minCoeff();
    for (int run = 1;; ++run) {
      if (h < h_min)
        fail_input(
            "--target-cells {} cannot be met: it needs cells of {:.2f} mm, smaller than "
            "half a voxel ({:.2f} mm); resample the image finer (--resample) or ask for "
            "fewer cells",
            *o.target_cells, h / units::mm, h_min / units::mm);
      out.criteria = with_size(o.criteria, h);
      out.labelled = mesh_labelled_image(image, o.labels.myocardium, out.criteria);
      out.meshing_runs = run;
      const double n = static_cast<double>(out.labelled.mesh.tets.size());
      spdlog::info("meshing run {}: size {:.2f} mm gave {} tetrahedra (target {})", run,
                   h / units::mm, n, target);
      if (std::abs(n / target - 1) < 0.10) break;
      if (run == 4) {
        if (std::abs(n / target - 1) < 0.25) break;
        fail_input(
            "--target-cells {}: the closest mesh has {} tetrahedra; the target cannot "
            "be met within 25% for this image (its voxels or thin walls limit the sizes)",
            *o.target_cells, n);
      }
      h *= std::cbrt(n / target);
    }
  } else {
    out.labelled = mesh_labelled_image(image, o.labels.myocardium, out.criteria);
  }
  out.surfaces = tag_heart_surfaces(out.labelled, o.labels, out.preprocess.has_lv,
                                    out.preprocess.has_rv, o.landmarks, source);
  out.quality = mesh_quality(out.labelled.mesh);
  const Points& x = out.labelled.mesh.points;
  out.mesh_lv = cavity_of(x, out.surfaces.by_tag[1]);
  out.mesh_rv = cavity_of(x, out.surfaces.by_tag[2]);
  const auto th =
      wall_thickness(x, out.surfaces.by_tag[3], {out.surfaces.by_tag[1], out.surfaces.by_tag[2]});
  out.lv_wall = th[0];
  out.rv_wall = th[1];
  return out;
}

io::Table quality_table(const HeartMesh& m) {
  using units::mL;
  using units::mm;
  const auto& q = m.quality;
  std::vector<std::pair<std::string, double>> rows = {
      {"tetrahedra", double(q.tets)},
      {"points", double(q.points)},
      {"min_dihedral_deg", q.min_dihedral_deg},
      {"mean_dihedral_deg", q.mean_dihedral_deg},
      {"max_dihedral_deg", q.max_dihedral_deg},
      {"max_radius_edge_ratio", q.max_radius_edge},
      {"slivers_below_10deg", double(q.slivers)},
      {"inverted", double(q.inverted)},
      {"cell_size_mm", m.criteria.cell_size / mm},
      {"meshing_runs", double(m.meshing_runs)},
      {"rings", double(m.surfaces.rings.size())},
      {"LV_cavity_mesh_mL", m.mesh_lv / mL},
      {"LV_cavity_labels_mL", m.label_lv / mL},
      {"RV_cavity_mesh_mL", m.mesh_rv / mL},
      {"RV_cavity_labels_mL", m.label_rv / mL},
      {"LV_wall_min_mm", m.lv_wall.min / mm},
      {"LV_wall_mean_mm", m.lv_wall.mean / mm},
      {"LV_wall_max_mm", m.lv_wall.max / mm},
      {"RV_wall_min_mm", m.rv_wall.min / mm},
      {"RV_wall_mean_mm", m.rv_wall.mean / mm},
      {"RV_wall_max_mm", m.rv_wall.max / mm},
      {"removed_fragment_voxels", double(m.preprocess.removed_fragment_voxels)},
      {"filled_hole_voxels", double(m.preprocess.filled_hole_voxels)},
      {"sealed_leaks", double(m.preprocess.sealed_leaks)},
      {"sealed_voxels", double(m.preprocess.sealed_voxels)},
  };
  return io::quantity_table(rows);
}

void log_quality(const HeartMesh& m) {
  using units::mL;
  using units::mm;
  const auto& q = m.quality;
  spdlog::info(
      "{} tetrahedra, {} points; dihedral angles {:.1f} (min) {:.1f} (mean) {:.1f} "
      "(max) deg; max radius-edge {:.2f}; {} slivers (< 10 deg); {} inverted",
      q.tets, q.points, q.min_dihedral_deg, q.mean_dihedral_deg, q.max_dihedral_deg,
      q.max_radius_edge, q.slivers, q.inverted);
  for (const auto& r : m.surfaces.rings)
    spdlog::info("ring {}: {} nodes, {:.1f} mm^2", valve_name(r.valve), r.nodes.size(),
                 r.area / (mm * mm));
  spdlog::info(
      "cavities (mesh surfaces closed at the rings / label voxels, valve channels "
      "included): LV {:.1f} / {:.1f} mL, RV {:.1f} / {:.1f} mL",
      m.mesh_lv / mL, m.label_lv / mL, m.mesh_rv / mL, m.label_rv / mL);
  spdlog::info(
      "wall thickness: LV {:.1f}-{:.1f} mm (mean {:.1f}), RV {:.1f}-{:.1f} mm (mean {:.1f})",
      m.lv_wall.min / mm, m.lv_wall.max / mm, m.lv_wall.mean / mm, m.rv_wall.min / mm,
      m.rv_wall.max / mm, m.rv_wall.mean / mm);
  const auto& p = m.preprocess;
  if (p.removed_fragment_voxels || p.filled_hole_voxels || p.sealed_leaks)
    spdlog::warn(
        "label clean-up: {} fragment voxels removed, {} hole voxels filled, {} leaks "
        "sealed ({} voxels)",
        p.removed_fragment_voxels, p.filled_hole_voxels, p.sealed_leaks, p.sealed_voxels);
}

}  // namespace heart
