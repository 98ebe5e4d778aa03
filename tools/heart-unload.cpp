// heart-unload: the stress-free reference of the end-diastolic mesh (the backward displacement
// method), from which the beat's preload gives the image's geometry back.
#include <spdlog/spdlog.h>

#include <optional>

#include "heart/beat/unloaded_reference.h"
#include "heart/cli/output_files.h"
#include "heart/cli/tool.h"
#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/csv.h"
#include "heart/io/parameters.h"
#include "heart/io/vtk_files.h"
#include "heart/mech/static_problem.h"

int main(int argc, char** argv) {
  heart::cli::Tool tool(
      "heart-unload",
      "The unloaded (stress-free) reference of a mesh seen under load: the image's\n"
      "end-diastolic mesh is a heart already filled at its end-diastolic pressures. Finds the\n"
      "positions X from which heart-simulate's preload (the cavities at lv.P_at0 and rv.P_at0,\n"
      "the muscle relaxed, the passive parameters of --params) gives the mesh back, by the\n"
      "backward displacement method with Aitken relaxation; each iteration is one preload,\n"
      "warm-started from the last. Writes the mesh's cells and arrays at X with the point\n"
      "array displacement_mm from X to the image; heart-simulate --reference starts the beat\n"
      "from it. Fibres are pulled back to X inside the beat, so the mesh's stay the image's.\n"
      "With --static PROBLEM.yaml: the reference from which that static problem's loads give\n"
      "the mesh (verification).",
      "  heart-unload --mesh fibred.vtu --surfaces surfaces.vtp --params params.yaml \\\n"
      "               -o unloaded.vtu --summary unload.csv\n"
      "  heart-simulate --static land2015_p2.yaml --mesh e.vtu --surfaces s.vtp -o p2.csv \\\n"
      "                 --deformed inflated.vtu\n"
      "  heart-unload --static land2015_p2.yaml --mesh inflated.vtu --displaced --surfaces s.vtp "
      "\\\n"
      "               -o unloaded.vtu");
  auto& app = tool.app();
  std::string mesh_path, surfaces_path, params_path, output, summary, start_path, problem_path;
  heart::mech::UnloadOptions options;
  double tolerance_mm = 1e-3;
  bool plain_p1 = false, displaced = false;
  app.add_option("--mesh", mesh_path, "The loaded mesh (.vtu; cell fibre for the beat)")
      ->required();
  app.add_option("--surfaces", surfaces_path, "surfaces.vtp (cell tag, point mesh_point_id)")
      ->required();
  app.add_option("-o,--output", output, "The unloaded mesh to write (.vtu)")->required();
  auto* static_opt =
      app.add_option("--static", problem_path, "Unload this static problem's loads instead");
  app.add_option("--params", params_path,
                 "Beat parameters (YAML): the passive law, the base and pericardium, and the "
                 "end-diastolic pressures lv.P_at0, rv.P_at0 (defaults for the rest)")
      ->excludes(static_opt);
  app.add_option("--start", start_path,
                 "A first reference to try (.vtu: another unloading of this mesh, e.g. at "
                 "nearby parameters); default the mesh itself");
  app.add_option("--tolerance", tolerance_mm,
                 "Largest distance (mm) between the reloaded reference and the mesh")
      ->capture_default_str();
  app.add_option("--max-iterations", options.max_iterations, "Reference updates at most")
      ->capture_default_str();
  app.add_option("--memory", options.memory,
                 "Anderson acceleration's history (0: the plain backward displacement iteration)")
      ->capture_default_str();
  app.add_flag("--plain-p1", plain_p1, "The solid of heart-simulate --plain-p1")
      ->excludes(static_opt);
  app.add_flag("--displaced", displaced,
               "The loaded geometry is the mesh moved by its point array displacement_mm (as "
               "heart-simulate --deformed writes it)");
  app.add_option("--summary", summary, "Iterations, distance, volumes (quantity,value CSV)");
  return tool.run(argc, argv, [&] {
    using namespace heart;
    if (!(tolerance_mm > 0)) fail_input("--tolerance must be positive (mm), got {}", tolerance_mm);
    if (options.max_iterations < 1) fail_input("--max-iterations must be at least 1");
    options.tolerance = tolerance_mm * units::mm;
    TetMesh mesh = io::read_tet_mesh(mesh_path);
    if (displaced) {
      mesh.points = displaced_points(mesh.points, mesh.point_data, mesh_path);
      mesh.point_data.erase("displacement_mm");
    }
    const SurfaceMesh surfaces = io::read_surface(surfaces_path);
    cli::OutputFiles out;
    std::vector<std::pair<std::string, double>> rows = {{"tetrahedra", double(mesh.tets.size())}};
    Points X;
    if (!problem_path.empty()) {
      if (!start_path.empty()) fail_input("--start belongs to the beat's unloading");
      const mech::StaticProblem problem = mech::read_static_problem(problem_path);
      mech::UnloadReport report;
      X = mech::unload_static_problem(problem, mesh, surfaces, mesh_path, options, report);
      spdlog::info("unloaded in {} iterations ({:.1f} s): largest distance {:.3g} mm",
                   report.iterations, report.seconds, report.residuals.back() / units::mm);
      rows.insert(rows.end(), {{"unload_iterations", double(report.iterations)},
                               {"unload_distance_mm", report.residuals.back() / units::mm},
                               {"unload_s", report.seconds}});
    } else {
      const io::Parameters params = params_path.empty()
                                        ? io::Parameters(beat::beat_schema())
                                        : io::read_parameters(params_path, beat::beat_schema());
      std::optional<Points> start;
      if (!start_path.empty())
        start = beat::reference_positions(io::read_tet_mesh(start_path), mesh, start_path);
      beat::ModelOptions model;
      model.plain_p1 = plain_p1;
      const beat::UnloadedReference u =
          beat::unload_reference(mesh, surfaces, beat::beat_parameters(params), model, mesh_path,
                                 start ? &*start : nullptr, options);
      X = u.reference;
      const auto r = beat::unload_rows(u);
      rows.insert(rows.end(), r.begin(), r.end());
    }
    io::write_tet_mesh(out.add(output), beat::unloaded_mesh(mesh, X));
    if (!summary.empty()) io::write_csv(out.add(summary), io::quantity_table(rows));
    out.commit();
  });
}
