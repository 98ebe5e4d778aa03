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
  const double h_in_min = image.spacing.minCoeff(), h_in_max = image.spacing.maxCoeff();
  if (o.resample) {
    image = resample_labels(image, *o.resample);
  } else if (h_in_max > 1.5 * h_in_min) {
    // A stack of thick slices: interpolated by shape first, or its steps reach the mesh.
    const double h = std::max(h_in_min, 1e-3);
    spdlog::info(
        "voxels of {:.2f} x {:.2f} x {:.2f} mm: labels interpolated by shape to {:.2f} mm "
        "(--resample to choose)",
        image.spacing[0] / units::mm, image.spacing[1] / units::mm, image.spacing[2] / units::mm,
        h / units::mm);
    std::vector<Eigen::Vector2d> shift;
    if (o.align_slices) {
      shift = slice_misalignment(image, o.labels.lv);
      double worst = 0;
      for (const auto& d : shift)
        worst = std::max(worst, d.cwiseProduct(image.spacing.head<2>()).norm());
      out.slice_shift_max = worst;
      spdlog::info(
          "slices aligned on the LV pool's centroids (a quadratic along the stack): largest "
          "shift {:.2f} mm (--keep-slices not to)",
          worst / units::mm);
    }
    image = resample_labels(image, h, shift);
  }
  out.preprocess = preprocess_labels(image, o.labels, source, o.rv_wall);
  spdlog::debug(
      "clean-up: {} fragment voxels, {} hole voxels, {} leaks sealed ({} voxels), {} "
      "voxels thickened",
      out.preprocess.removed_fragment_voxels, out.preprocess.filled_hole_voxels,
      out.preprocess.sealed_leaks, out.preprocess.sealed_voxels, out.preprocess.thickened_voxels);
  const double voxel = image.spacing.prod();
  out.voxel_volume = voxel;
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
    // The count goes as h^b: b = -3 where the volume fills with cells, nearer -1 where
    // surfaces and thin walls hold most of them. b is taken from the last two runs.
    double b = -3, last_h = 0, last_n = 0;
    constexpr int kRuns = 6;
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
      if (run == kRuns) {
        if (std::abs(n / target - 1) < 0.25) break;
        fail_input(
            "--target-cells {}: the closest mesh has {} tetrahedra; the target cannot "
            "be met within 25% for this image (its voxels or thin walls limit the sizes)",
            *o.target_cells, n);
      }
      if (last_n > 0 && std::abs(std::log(h / last_h)) > 1e-3) {
        const double slope = std::log(n / last_n) / std::log(h / last_h);
        if (n > target && h > last_h && slope > -0.1) {
          // Larger sizes no longer remove cells: the thin walls, sized by their thickness,
          // hold them. This is the smallest mesh that keeps them closed.
          out.thin_wall_floor = true;
          // The smaller of the two sizes (as many cells, a closer surface elsewhere).
          out.criteria = with_size(o.criteria, last_h);
          out.labelled = mesh_labelled_image(image, o.labels.myocardium, out.criteria);
          out.meshing_runs = run + 1;
          spdlog::warn(
              "--target-cells {}: the image's thin walls and the cavities' curvature hold "
              "{} tetrahedra whatever the size elsewhere (cells no larger than the wall is "
              "thick, facets within {:.2f} mm of the surface); meshed with those",
              *o.target_cells, out.labelled.mesh.tets.size(),
              out.criteria.facet_distance / units::mm);
          break;
        }
        b = std::clamp(slope, -3.0, -0.3);
      }
      last_h = h;
      last_n = n;
      // At most a factor of two per run, so that a poor slope cannot throw the size away.
      h *= std::clamp(std::pow(target / n, 1 / b), 0.5, 2.0);
    }
  } else {
    out.labelled = mesh_labelled_image(image, o.labels.myocardium, out.criteria);
  }
  // A thin wall the mesh perforated (the labels' walls are closed: step 4 of the clean-up) is
  // meshed again with its sizes halved around each hole, up to kRepairs times; perforations
  // still left under 2% of the ventricle's largest opening are closed by the cavity's fan and
  // reported, larger ones refuse the mesh as before.
  constexpr int kRepairs = 3;
  for (int repair = 0;; ++repair) {
    if (o.correct_chords)
      out.chords =
          correct_chords(out.labelled.mesh, out.labelled.boundary, out.labelled.label_across);
    std::vector<Eigen::Vector3d> holes;
    try {
      out.surfaces = tag_heart_surfaces(out.labelled, o.labels, out.preprocess.has_lv,
                                        out.preprocess.has_rv, o.landmarks, source);
      for (const auto* r : {&out.surfaces.lv_openings, &out.surfaces.rv_openings})
        holes.insert(holes.end(), r->perforation_centres.begin(), r->perforation_centres.end());
    } catch (const PerforatedWall& e) {
      if (repair == kRepairs)
        fail_input("{} (meshed again {} times with sizes halved around the holes)", e.what(),
                   kRepairs);
      holes = e.centres;
    }
    if (holes.empty() || repair == kRepairs) break;
    const double radius = std::max(8 * units::mm, 3 * out.criteria.cell_size);
    for (const auto& c : holes) {
      out.criteria.finer.push_back({c, radius});
      spdlog::info(
          "a thin wall was perforated at ({:.1f}, {:.1f}, {:.1f}) mm: meshed again with sizes "
          "halved within {:.1f} mm of it",
          c.x() / units::mm, c.y() / units::mm, c.z() / units::mm, radius / units::mm);
    }
    out.labelled = mesh_labelled_image(image, o.labels.myocardium, out.criteria);
    ++out.meshing_runs;
    ++out.wall_repairs;
  }
  if (o.correct_chords)
    spdlog::debug(
        "chords: {} boundary nodes moved, by {:.3f} mm on average, {:.3f} at most; {} stay",
        out.chords.moved, out.chords.mean_offset / units::mm, out.chords.max_offset / units::mm,
        out.chords.pinned);
  out.quality = mesh_quality(out.labelled.mesh);
  const Points& x = out.labelled.mesh.points;
  out.mesh_lv = cavity_of(x, out.surfaces.by_tag[1]);
  out.mesh_rv = cavity_of(x, out.surfaces.by_tag[2]);
  const auto th =
      wall_thickness(x, out.surfaces.by_tag[3], {out.surfaces.by_tag[1], out.surfaces.by_tag[2]});
  out.lv_wall = th[0];
  out.rv_wall = th[1];
  const auto& tag = out.surfaces.by_tag;
  const auto& mesh = out.labelled.mesh;
  // Each wall region between two surfaces; the other two surfaces mark its rims. Only well
  // below the valves (10 mm or four cells under the lowest ring node): valve channels and
  // the basal cap or plate are not walls, and their rounded rims mix the tags.
  double lowest = 1e300;
  for (const auto& r : out.surfaces.rings)
    for (int v : r.nodes) lowest = std::min(lowest, out.surfaces.long_axis.dot(x.col(v)));
  std::vector<char> counted(static_cast<std::size_t>(x.cols()));
  for (Eigen::Index v = 0; v < x.cols(); ++v)
    counted[v] = out.surfaces.long_axis.dot(x.col(v)) <
                 lowest - std::max(10 * units::mm, 4 * out.criteria.cell_size);
  out.layers_lv_wall = cells_through(mesh, tag[1], tag[3], {&tag[2], &tag[4]}, counted);
  out.layers_septum = cells_through(mesh, tag[1], tag[2], {&tag[3], &tag[4]}, counted);
  out.layers_rv_wall = cells_through(mesh, tag[2], tag[3], {&tag[1], &tag[4]}, counted);
  out.meshed_labels = std::move(image);  // no copy of the whole image while meshing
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
      {"chord_nodes_moved", double(m.chords.moved)},
      {"chord_offset_mean_mm", m.chords.mean_offset / mm},
      {"chord_offset_max_mm", m.chords.max_offset / mm},
      {"meshing_runs", double(m.meshing_runs)},
      {"wall_repairs", double(m.wall_repairs)},
      {"target_held_by_thin_walls", double(m.thin_wall_floor)},
      {"rings", double(m.surfaces.rings.size())},
      {"LV_openings_split", double(m.surfaces.lv_openings.split)},
      {"RV_openings_split", double(m.surfaces.rv_openings.split)},
      {"LV_perforations", double(m.surfaces.lv_openings.perforations)},
      {"RV_perforations", double(m.surfaces.rv_openings.perforations)},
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
      {"cells_through_LV_free_wall_min", double(m.layers_lv_wall)},
      {"cells_through_septum_min", double(m.layers_septum)},
      {"cells_through_RV_free_wall_min", double(m.layers_rv_wall)},
      {"removed_fragment_voxels", double(m.preprocess.removed_fragment_voxels)},
      {"filled_hole_voxels", double(m.preprocess.filled_hole_voxels)},
      {"sealed_leaks", double(m.preprocess.sealed_leaks)},
      {"sealed_voxels", double(m.preprocess.sealed_voxels)},
      {"thickened_wall_voxels", double(m.preprocess.thickened_voxels)},
      {"synthetic_RV_wall_voxels", double(m.preprocess.rv_wall_voxels)},
      {"slice_shift_max_mm", m.slice_shift_max / mm},
      {"island_tets_removed", double(m.labelled.island_tets_removed)},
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
  for (const auto& [name, r] :
       {std::pair{"LV", &m.surfaces.lv_openings}, std::pair{"RV", &m.surfaces.rv_openings}}) {
    if (r->split)
      spdlog::info(
          "the {} has one opening for both its valves ({:.1f} mm wide): split by a chord of "
          "{:.1f} mm {}",
          name, r->split_width / mm, r->split_chord / mm,
          r->split_by_landmarks ? "between the nodes nearer each landmark"
                                : "at its narrowest (give --landmarks to place it)");
    if (r->perforations)
      spdlog::warn(
          "the {} endocardium has {} perforations ({:.1f} mm^2 in all) where the meshed wall "
          "did not close; the cavity closes them; more cells (--target-cells) would close "
          "them in the mesh",
          name, r->perforations, r->perforation_area / (mm * mm));
  }
  spdlog::info(
      "cavities (mesh surfaces closed at the rings / label voxels, valve channels "
      "included): LV {:.1f} / {:.1f} mL, RV {:.1f} / {:.1f} mL",
      m.mesh_lv / mL, m.label_lv / mL, m.mesh_rv / mL, m.label_rv / mL);
  spdlog::info(
      "wall thickness: LV {:.1f}-{:.1f} mm (mean {:.1f}), RV {:.1f}-{:.1f} mm (mean {:.1f})",
      m.lv_wall.min / mm, m.lv_wall.max / mm, m.lv_wall.mean / mm, m.rv_wall.min / mm,
      m.rv_wall.max / mm, m.rv_wall.mean / mm);
  spdlog::info(
      "cells through the walls (fewest edges across, rims left out): LV free wall {}, "
      "septum {}, RV free wall {}",
      m.layers_lv_wall, m.layers_septum, m.layers_rv_wall);
  const auto& p = m.preprocess;
  if (p.removed_fragment_voxels || p.filled_hole_voxels || p.sealed_leaks)
    spdlog::warn(
        "label clean-up: {} fragment voxels removed, {} hole voxels filled, {} leaks "
        "sealed ({} voxels)",
        p.removed_fragment_voxels, p.filled_hole_voxels, p.sealed_leaks, p.sealed_voxels);
  if (m.labelled.island_tets_removed)
    spdlog::warn("{} tetrahedra in pieces apart from the heart removed",
                 m.labelled.island_tets_removed);
  if (p.rv_wall_voxels)
    spdlog::info(
        "RV free wall synthesised from the background around the RV pool: {} voxels "
        "({:.1f} mL)",
        p.rv_wall_voxels, p.rv_wall_voxels * m.voxel_volume / mL);
  if (p.thickened_voxels)
    spdlog::info("walls of one voxel thickened outward to two: {} voxels ({:.1f} mL)",
                 p.thickened_voxels, p.thickened_voxels * m.voxel_volume / mL);
}

}  // namespace heart
