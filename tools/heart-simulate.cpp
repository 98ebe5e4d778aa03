// heart-simulate: the mechanics of the heart. This version runs static problems (--static):
// the verification problems of the FEM core; the beat (issue 5) comes next.
#include <malloc.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <optional>

#include "heart/cli/output_files.h"
#include "heart/cli/tool.h"
#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/csv.h"
#include "heart/io/vtk_files.h"
#include "heart/mech/static_problem.h"

int main(int argc, char** argv) {
  heart::cli::Tool tool(
      "heart-simulate",
      "Static large-deformation mechanics on a tetrahedral mesh (--static PROBLEM.yaml):\n"
      "Guccione or Mooney-Rivlin matrix, nodal-pressure (Bonet-Burton) or plain P1 volumetric\n"
      "term, cavity pressure (closed at the valve rings) or follower pressure on an open face,\n"
      "active fibre tension, fixed surfaces; load stages solved by Newton with line search.\n"
      "Writes the load path with the probe positions (CSV) and, with --deformed, the mesh with\n"
      "the point array displacement_mm.",
      "  heart-simulate --static samples/verification/land2015_p2.yaml --mesh land.vtu \\\n"
      "                 --surfaces land_surfaces.vtp -o p2.csv --deformed p2.vtu");
  auto& app = tool.app();
  std::string problem_path, mesh_path, surfaces_path, output, deformed, summary;
  app.add_option("--static", problem_path, "Static problem (YAML)")->required();
  app.add_option("--mesh", mesh_path, "mesh.vtu")->required();
  app.add_option("--surfaces", surfaces_path, "surfaces.vtp (cell tag, point mesh_point_id)")
      ->required();
  app.add_option("-o,--output", output, "Load path CSV")->required();
  app.add_option("--deformed", deformed, "Deformed mesh to write (.vtu)");
  app.add_option("--summary", summary, "Solver figures (quantity,value CSV)");
  std::string initial_path;
  app.add_option("--initial", initial_path,
                 "Start from a deformed state (.vtu with point displacement_mm, as --deformed "
                 "writes), to continue a load path; the first stage should begin at its loads");
  return tool.run(argc, argv, [&] {
    using namespace heart;
    // Every factorisation allocates and frees the same large buffers: keeping freed memory in
    // the process instead of returning it to the kernel (glibc's default for blocks over
    // 128 kB) saves the page faults, a third of the run time on this machine.
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    const mech::StaticProblem problem = mech::read_static_problem(problem_path);
    TetMesh mesh = io::read_tet_mesh(mesh_path);
    const SurfaceMesh surfaces = io::read_surface(surfaces_path);
    std::optional<Points> initial;
    if (!initial_path.empty()) {
      const TetMesh d = io::read_tet_mesh(initial_path);
      const auto& u = require_array(d.point_data, "displacement_mm", 3,
                                    static_cast<std::size_t>(mesh.points.cols()), initial_path);
      initial = mesh.points;
      for (Eigen::Index n = 0; n < mesh.points.cols(); ++n)
        for (int k = 0; k < 3; ++k) (*initial)(k, n) += u.values[3 * n + k] * units::mm;
    }
    const auto start = std::chrono::steady_clock::now();
    const mech::StaticResult r =
        mech::run_static_problem(problem, mesh, surfaces, mesh_path, initial ? &*initial : nullptr);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    spdlog::info(
        "{} tetrahedra, {} free dofs: {} Newton iterations, {} factorisations, {:.2f} s "
        "(assembly {:.2f} s, linear solves {:.2f} s); factor nonzeros {:.3g}",
        mesh.tets.size(), r.free_dofs, r.iterations, r.factorisations, seconds, r.assembly_seconds,
        r.solve_seconds, r.factor_nonzeros);
    cli::OutputFiles out;
    io::write_csv(out.add(output), r.path);
    if (!deformed.empty()) {
      DataArray u{3, false, {}};
      for (Eigen::Index n = 0; n < mesh.points.cols(); ++n)
        for (int k = 0; k < 3; ++k) u.values.push_back((r.x(k, n) - mesh.points(k, n)) / units::mm);
      mesh.point_data["displacement_mm"] = std::move(u);
      io::write_tet_mesh(out.add(deformed), mesh);
    }
    if (!summary.empty())
      io::write_csv(
          out.add(summary),
          io::quantity_table({{"tetrahedra", double(mesh.tets.size())},
                              {"free_dofs", double(r.free_dofs)},
                              {"matrix_blocks", double(r.blocks)},
                              {"factor_nonzeros", r.factor_nonzeros},
                              {"newton_iterations", double(r.iterations)},
                              {"factorisations", double(r.factorisations)},
                              {"lu_factorisations", double(r.lu_factorisations)},
                              {"shifted_factorisations", double(r.shifted_factorisations)},
                              {"cg_iterations", double(r.cg_iterations)},
                              {"assembly_s", r.assembly_seconds},
                              {"linear_solve_s", r.solve_seconds},
                              {"total_s", seconds}}));
    out.commit();
  });
}
