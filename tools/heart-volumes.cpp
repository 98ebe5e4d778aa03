// heart-volumes: cavity volumes over the cardiac cycle (paper, Appendix B.1).
#include <spdlog/spdlog.h>

#include "heart/cli/output_files.h"
#include "heart/cli/progress.h"
#include "heart/cli/tool.h"
#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/image/displacement_field.h"
#include "heart/io/image_files.h"
#include "heart/io/vtk_files.h"
#include "heart/observe/cavity_series.h"
#include "heart/observe/volume_table.h"

namespace {

void log_report(const std::string& what, const heart::SurfaceReport& r) {
  spdlog::info(
      "{}: {} patch(es), {} component(s), {} opening(s), {} welded vertices, {} "
      "flipped and {} dropped triangles",
      what, r.patches, r.components, r.openings, r.welded_vertices, r.flipped_triangles,
      r.dropped_triangles);
}

}  // namespace

int main(int argc, char** argv) {
  heart::cli::Tool tool(
      "heart-volumes",
      "Ventricular cavity volumes and outward flows q = -dV/dt over one beat.\n"
      "Each endocardial surface is closed at its openings (valves) by a fan to the opening's\n"
      "barycentre. Two ways in:\n"
      "  1. deformed surfaces, one file per frame, in frame order (--lv, --rv; .vtk or .vtp),\n"
      "     welded, oriented and closed as needed (patches, seams and flipped patches are fine);\n"
      "  2. the end-diastolic mesh.vtu + surfaces.vtp (tags 1 LV, 2 RV) moved by one\n"
      "     displacement field per frame (--fields), or a .pvd series of deformed meshes.\n"
      "Fields follow ITK's convention and must come from a registration with the END-DIASTOLIC\n"
      "image as the FIXED image: a mesh point p of frame 0 moves to p + u(p) in frame k.\n"
      "List the fields of all frames, frame 0 included (its field is normally zero).\n"
      "q is computed by periodic central differences over one beat (--non-periodic: one-sided\n"
      "at the ends).",
      "  heart-volumes --lv lv/frame_*.vtk --rv rv/frame_*.vtp --period 0.93 -o volumes.csv\n"
      "  heart-volumes --mesh mesh.vtu --surfaces surfaces.vtp --fields fields/frame_*.mha \\\n"
      "                --period 0.93 -o volumes.csv\n"
      "  heart-volumes --mesh mesh.vtu --surfaces surfaces.vtp --series series.pvd -o v.csv");
  auto& app = tool.app();
  std::vector<std::string> lv, rv, fields;
  std::string mesh_path, surfaces_path, series, output, vector_frame = "lps";
  std::optional<double> period, dt;
  double weld_tol_mm = 1e-3;
  bool non_periodic = false;
  app.add_option("--lv", lv, "LV endocardial surfaces, one per frame");
  app.add_option("--rv", rv, "RV endocardial surfaces, one per frame");
  app.add_option("--mesh", mesh_path, "End-diastolic mesh.vtu");
  app.add_option("--surfaces", surfaces_path, "Its surfaces.vtp (cell tag, point mesh_point_id)");
  app.add_option("--fields", fields, "Displacement fields (.mha, .nii, .nii.gz), one per frame");
  app.add_option("--series", series, "A .pvd series of deformed meshes (times from the file)");
  app.add_option("--vector-frame", vector_frame, "Frame of the field vectors: lps (ITK) or ras")
      ->check(CLI::IsMember({"lps", "ras"}));
  app.add_option("--period", period, "Heart period in s: frames evenly spaced over one beat");
  app.add_option("--dt", dt, "Time between frames in s");
  app.add_flag("--non-periodic", non_periodic, "The frames do not cover a whole beat");
  app.add_option("--weld-tol", weld_tol_mm, "Distance in mm under which surface vertices weld")
      ->capture_default_str();
  app.add_option("-o,--output", output, "volumes.csv to write")->required();

  return tool.run(argc, argv, [&] {
    using namespace heart;
    const bool surface_mode = !lv.empty() || !rv.empty();
    const bool mesh_mode = !mesh_path.empty() || !surfaces_path.empty();
    if (surface_mode == mesh_mode)
      fail_input("give either --lv/--rv surface series, or --mesh and --surfaces");
    if (mesh_mode && (mesh_path.empty() || surfaces_path.empty()))
      fail_input("--mesh and --surfaces go together");
    if (mesh_mode && fields.empty() == series.empty())
      fail_input("with --mesh, give either --fields or --series");
    if (surface_mode && (!fields.empty() || !series.empty()))
      fail_input("--fields and --series need --mesh and --surfaces, not --lv/--rv");

    std::vector<VentricleVolumes> ventricles;
    std::vector<double> times;
    std::optional<double> beat;
    if (surface_mode) {
      if (!lv.empty() && !rv.empty() && lv.size() != rv.size())
        fail_input("--lv has {} frames and --rv {}: both need one file per frame", lv.size(),
                   rv.size());
      for (const auto& [name, files] : {std::pair{"LV", &lv}, std::pair{"RV", &rv}}) {
        if (files->empty()) continue;
        std::vector<std::filesystem::path> paths(files->begin(), files->end());
        auto series_volumes = surface_series_volumes(paths, weld_tol_mm * units::mm);
        log_report(fmt::format("{} surface {}", name, paths[0].string()), series_volumes.report);
        ventricles.push_back({name, std::move(series_volumes.volume)});
      }
      std::tie(times, beat) =
          frame_times({period, dt, non_periodic}, ventricles.front().volume.size());
    } else {
      const TetMesh mesh = io::read_tet_mesh(mesh_path);
      const SurfaceMesh surfaces = io::read_surface(surfaces_path);
      auto cavities = mesh_cavities(surfaces, surfaces_path, mesh.points.cols());
      for (const auto& c : cavities) {
        log_report(fmt::format("{} endocardium of {}", c.name, surfaces_path), c.report);
        ventricles.push_back({c.name, {}});
      }
      // Only the cavities' nodes need moving.
      std::vector<Triangle> all;
      for (const auto& c : cavities)
        all.insert(all.end(), c.cavity.triangles.begin(), c.cavity.triangles.end());
      const std::vector<int> used = unique_nodes(all);
      Points ed(3, static_cast<Eigen::Index>(used.size()));
      for (std::size_t i = 0; i < used.size(); ++i) ed.col(i) = mesh.points.col(used[i]);

      auto add_frame = [&](const Points& moved_used) {
        Points x = mesh.points;
        for (std::size_t i = 0; i < used.size(); ++i) x.col(used[i]) = moved_used.col(i);
        for (std::size_t c = 0; c < cavities.size(); ++c)
          ventricles[c].volume.push_back(cavity_volume(cavities[c].cavity, x));
      };
      if (!fields.empty()) {
        const VectorFrame frame = vector_frame == "ras" ? VectorFrame::RAS : VectorFrame::LPS;
        cli::Progress progress("fields", fields.size());
        for (const auto& f : fields) {
          DisplacementField field(io::read_image(f), frame, f);
          add_frame(warp_points(field, ed));
          progress.advance();
        }
        std::tie(times, beat) = frame_times({period, dt, non_periodic}, fields.size());
      } else {
        if (dt) fail_input("--dt does not apply to --series: the times come from {}", series);
        const auto entries = io::read_pvd(series);
        cli::Progress progress("series", entries.size());
        for (const auto& e : entries) {
          const TetMesh m = io::read_tet_mesh(e.file);
          if (m.points.cols() != mesh.points.cols() || m.tets != mesh.tets)
            fail_input(
                "{}: {} points and {} tetrahedra, {} has {} and {}, with the same "
                "connectivity expected",
                e.file.string(), m.points.cols(), m.tets.size(), mesh_path, mesh.points.cols(),
                mesh.tets.size());
          Points moved(3, static_cast<Eigen::Index>(used.size()));
          for (std::size_t i = 0; i < used.size(); ++i) moved.col(i) = m.points.col(used[i]);
          add_frame(moved);
          times.push_back(e.time_s);
          progress.advance();
        }
        if (period && !non_periodic) beat = period;
      }
    }
    Curve check{times, ventricles.front().volume, beat};
    check_curve(check, "frame times");
    for (const auto& v : ventricles) {
      const auto [lo, hi] = std::minmax_element(v.volume.begin(), v.volume.end());
      spdlog::info("{}: {} frames, volume {:.2f} to {:.2f} mL", v.name, v.volume.size(),
                   *lo / units::mL, *hi / units::mL);
      if (*lo <= 0)
        fail_input(
            "{} volume is not positive ({:.3f} mL) in some frame: the surface folds "
            "through itself",
            v.name, *lo / units::mL);
    }
    cli::OutputFiles out;
    io::write_csv(out.add(output), volume_table(times, beat, ventricles));
    out.commit();
  });
}
