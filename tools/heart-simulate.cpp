// heart-simulate: the mechanics of the heart. The heart beat (BCS electromechanics with valves,
// Windkessel and pericardium; --params), and static problems (--static), the verification
// problems of the FEM core.
#include <malloc.h>
#include <spdlog/spdlog.h>

#include <optional>

#include "heart/beat/beat.h"
#include "heart/beat/unloaded_reference.h"
#include "heart/cli/output_files.h"
#include "heart/cli/tool.h"
#include "heart/core/error.h"
#include "heart/core/stopwatch.h"
#include "heart/core/units.h"
#include "heart/io/csv.h"
#include "heart/io/parameters.h"
#include "heart/io/vtk_files.h"
#include "heart/mech/dynamic_problem.h"
#include "heart/mech/static_problem.h"

namespace {

using namespace heart;

// Every factorisation allocates and frees the same large buffers: keeping freed memory in the
// process instead of returning it to the kernel (glibc's default for blocks over 128 kB) saves
// the page faults, a third of the run time on this machine.
void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

struct BeatArguments {
  std::string params, series, summary, reference, unload_start, end_systole;
  int every = 1, beats = 1;
  bool plain_p1 = false, unload = false;
  double unload_tolerance_mm = 1e-3;
};

void run_beat(const BeatArguments& a, const std::string& mesh_path,
              const std::string& surfaces_path, const std::string& output) {
  keep_freed_memory();
  const io::Parameters params = a.params.empty()
                                    ? io::Parameters(beat::beat_schema())
                                    : io::read_parameters(a.params, beat::beat_schema());
  const beat::BeatParameters bp = beat::beat_parameters(params);
  const TetMesh mesh = io::read_tet_mesh(mesh_path);
  const SurfaceMesh surfaces = io::read_surface(surfaces_path);
  cli::OutputFiles out;
  beat::BeatOptions options;
  options.beats = a.beats;
  options.model.plain_p1 = a.plain_p1;
  // The stress-free reference: the mesh itself, a file, or unloaded here.
  std::optional<Points> reference;
  std::optional<beat::UnloadedReference> unloaded;
  if (!a.reference.empty())
    reference = beat::reference_positions(io::read_tet_mesh(a.reference), mesh, a.reference);
  if (a.unload) {
    if (!(a.unload_tolerance_mm > 0))
      fail_input("--unload-tolerance must be positive (mm), got {}", a.unload_tolerance_mm);
    std::optional<Points> start;
    if (!a.unload_start.empty())
      start = beat::reference_positions(io::read_tet_mesh(a.unload_start), mesh, a.unload_start);
    mech::UnloadOptions uo;
    uo.tolerance = a.unload_tolerance_mm * units::mm;
    unloaded = beat::unload_reference(mesh, surfaces, bp, options.model, mesh_path,
                                      start ? &*start : nullptr, uo);
    reference = unloaded->reference;
  }
  options.reference = reference ? &*reference : nullptr;
  if (a.every < 1) fail_input("--every must be at least 1");
  std::vector<io::SeriesEntry> frames;
  TetMesh frame = mesh;
  auto write_frame = [&](int step, double t, const Points& x) {
    if (a.series.empty() || step % a.every != 0) return;
    frame.point_data["displacement_mm"] = displacement_mm(mesh.points, x);
    const std::filesystem::path pvd(a.series);
    const auto name = pvd.parent_path() / fmt::format("{}_{:05d}.vtu", pvd.stem().string(), step);
    io::write_tet_mesh(out.add(name), frame);
    frames.push_back({t, name});
  };
  write_frame(0, 0, mesh.points);
  options.on_step = write_frame;
  const beat::BeatResult r = beat::simulate_beat(mesh, surfaces, bp, options, mesh_path);
  const auto& s = r.summary;
  const char* names[2] = {"LV", "RV"};
  for (int v = 0; v < s.ventricles; ++v)
    spdlog::info(
        "{}: EDV {:.2f} mL, ESV {:.2f} mL, EF {:.1f}%, peak pressure {:.2f} kPa ({:.0f} "
        "mmHg), ejection {:.0f} ms, stroke work {:.3f} J, power {:.2f} W; end volume {:+.2f}% "
        "of EDV",
        names[v], s.EDV[v] / units::mL, s.ESV[v] / units::mL, 100 * s.EF[v],
        s.peak_P[v] / units::kPa, s.peak_P[v] / units::mmHg, 1e3 * s.ejection_time[v],
        s.stroke_work[v], s.power[v], 100 * s.volume_return[v]);
  const beat::EnergyBalance& e = s.energy;
  spdlog::info(
      "energy over the beat: pressure work {:.4f} J + active work {:.4f} J = stored {:+.4f} J + "
      "kinetic {:+.2e} J + boundary {:+.4f} J + viscous dissipation {:.4f} J + dashpots {:.4f} J; "
      "imbalance {:.2e} J ({:.2f}% of the active work: backward Euler's own dissipation)",
      e.pressure_work, e.active_work, e.stored_change, e.kinetic_change, e.boundary_change,
      e.viscous_dissipation, e.boundary_dissipation, e.imbalance(),
      100 * std::abs(e.imbalance()) / e.active_work);
  if (a.beats > 1) spdlog::info("beat-to-beat change of EDV and ESV: {:.3g}%", 100 * s.beat_change);
  spdlog::info(
      "{} tetrahedra, {} steps: {} Newton iterations ({:.2f} per step), {} factorisations ({} "
      "shifted), {} CG iterations on reused factors, largest final residual {:.2e} N; {:.1f} s "
      "(assembly {:.1f} s, linear solves {:.1f} s, of which factorisations {:.1f} s)",
      mesh.tets.size(), s.steps, s.step_iterations, double(s.step_iterations) / s.steps,
      s.solver.factorisations, s.solver.shifted_factorisations, s.solver.cg_iterations,
      s.max_final_residual, s.seconds, s.solver.assembly_seconds, s.solver.solve_seconds,
      s.solver.factor_seconds);
  io::write_csv(out.add(output), r.curves);
  if (!a.series.empty())
    io::write_pvd(out.add(a.series), frames, std::filesystem::path(a.series).parent_path());
  if (!a.end_systole.empty()) {
    TetMesh es = mesh;
    es.point_data["displacement_mm"] = displacement_mm(mesh.points, r.x_end_systole);
    io::write_tet_mesh(out.add(a.end_systole), es);
  }
  if (!a.summary.empty()) {
    std::vector<std::pair<std::string, double>> rows = {{"tetrahedra", double(mesh.tets.size())}};
    const auto beat_rows = beat::summary_rows(s);
    rows.insert(rows.end(), beat_rows.begin(), beat_rows.end());
    if (unloaded) {
      const auto unload_rows = beat::unload_rows(*unloaded);
      rows.insert(rows.end(), unload_rows.begin(), unload_rows.end());
    }
    io::write_csv(out.add(a.summary), io::quantity_table(rows));
  }
  out.commit();
}

// A static or dynamic problem's solver figures: the problem's own rows, the solver's totals,
// the wall time.
void write_summary(const std::filesystem::path& path,
                   std::vector<std::pair<std::string, double>> rows,
                   const mech::SolverTotals& solver, double seconds) {
  const auto solver_rows = solver.rows();
  rows.insert(rows.end(), solver_rows.begin(), solver_rows.end());
  rows.push_back({"total_s", seconds});
  io::write_csv(path, io::quantity_table(rows));
}

}  // namespace

int main(int argc, char** argv) {
  heart::cli::Tool tool(
      "heart-simulate",
      "The heart beat (default): the Bestel-Clement-Sorine active fibre law driven by the\n"
      "activation and repolarisation times, Mooney-Rivlin matrix with viscosity, one\n"
      "circulation per ventricle (valves, 4-element Windkessel, atrial kick), base springs and\n"
      "pericardium; implicit in time, pressures coupled implicitly. Writes curves.csv (volumes,\n"
      "pressures, flows, phases per step), the beat's summary on stderr, and with --series the\n"
      "deformed meshes. --print-defaults writes the parameter schema.\n"
      "Static problems (--static PROBLEM.yaml): Guccione or Mooney-Rivlin, cavity or open-face\n"
      "pressure, active tension, fixed surfaces, load stages; writes the load path (CSV) and,\n"
      "with --deformed, the mesh with the point array displacement_mm.\n"
      "Dynamic problems (--dynamic PROBLEM.yaml): the same solids with inertia, viscosity,\n"
      "spring-dashpot supports and prescribed pressure and active-tension waveforms over time\n"
      "(the Arostica et al. 2025 elastodynamics benchmark); writes the probes' displacements\n"
      "(time,NAME_ux,NAME_uy,NAME_uz,... in s and mm) at the output times.",
      "  heart-simulate --print-defaults params.yaml\n"
      "  heart-simulate --mesh mesh.vtu --surfaces surfaces.vtp --params params.yaml -o "
      "curves.csv\n"
      "  heart-simulate --static samples/verification/land2015_p2.yaml --mesh land.vtu \\\n"
      "                 --surfaces land_surfaces.vtp -o p2.csv --deformed p2.vtu\n"
      "  heart-simulate --dynamic samples/verification/arostica_step_1.yaml --mesh lv.vtu \\\n"
      "                 --surfaces lv_surfaces.vtp -o step_1.csv --summary step_1_solver.csv");
  auto& app = tool.app();
  std::string problem_path, mesh_path, surfaces_path, output, deformed, summary;
  std::string dynamic_path, loads_path;
  auto* static_opt =
      app.add_option("--static", problem_path, "Static problem (YAML) instead of the beat");
  auto* dynamic_opt =
      app.add_option("--dynamic", dynamic_path, "Dynamic problem (YAML) instead of the beat")
          ->excludes(static_opt);
  app.add_option("--loads", loads_path,
                 "Dynamic problems: the loads and Newton iterations at the output times (CSV)")
      ->needs(dynamic_opt);
  BeatArguments beat_args;
  std::string defaults_path;
  app.add_option("--print-defaults", defaults_path,
                 "Write every beat parameter (unit, bounds, Table 1 range, default) to this "
                 "YAML file and stop")
      ->excludes(static_opt)
      ->excludes(dynamic_opt);
  app.add_option("--params", beat_args.params, "Beat parameters (YAML; defaults for the rest)")
      ->excludes(static_opt)
      ->excludes(dynamic_opt);
  app.add_option("--series", beat_args.series, "Deformed meshes over the beat (.pvd)")
      ->excludes(static_opt)
      ->excludes(dynamic_opt);
  app.add_option("--end-systole", beat_args.end_systole,
                 "The mesh at the LV's end-systole of the last beat (.vtu with point "
                 "displacement_mm from the mesh)")
      ->excludes(static_opt)
      ->excludes(dynamic_opt);
  app.add_option("--every", beat_args.every, "Write every K-th step to the series")
      ->excludes(static_opt)
      ->excludes(dynamic_opt);
  app.add_option("--beats", beat_args.beats, "Number of beats")
      ->excludes(static_opt)
      ->excludes(dynamic_opt);
  app.add_flag("--plain-p1", beat_args.plain_p1,
               "The paper's plain tetrahedra (K/2 (J-1)^2 per element, which locks) instead of the "
               "nodal-pressure solid")
      ->excludes(static_opt)
      ->excludes(dynamic_opt);
  auto* reference_opt =
      app.add_option("--reference", beat_args.reference,
                     "Stress-free reference (.vtu from heart-unload): the beat's preload inflates "
                     "it to the mesh's end-diastolic geometry; default the mesh itself")
          ->excludes(static_opt)
          ->excludes(dynamic_opt);
  auto* unload_opt = app.add_flag("--unload", beat_args.unload,
                                  "Unload the mesh first (heart-unload at these parameters) and "
                                  "start from that reference")
                         ->excludes(static_opt)
                         ->excludes(dynamic_opt)
                         ->excludes(reference_opt);
  app.add_option("--unload-start", beat_args.unload_start,
                 "First reference the unloading tries (.vtu, e.g. heart-unload's at nearby "
                 "parameters)")
      ->needs(unload_opt);
  app.add_option("--unload-tolerance", beat_args.unload_tolerance_mm,
                 "Largest distance (mm) between the preloaded reference and the mesh")
      ->needs(unload_opt)
      ->capture_default_str();
  app.add_option("--mesh", mesh_path,
                 "mesh.vtu (beat: cell fibre, point activation_ms and repolarisation_ms)");
  app.add_option("--surfaces", surfaces_path, "surfaces.vtp (cell tag, point mesh_point_id)");
  app.add_option("-o,--output", output, "curves.csv (beat) or the load path CSV (static)");
  app.add_option("--deformed", deformed, "Deformed mesh to write (.vtu)");
  app.add_option("--summary", summary, "Summary figures (quantity,value CSV)");
  std::string initial_path;
  app.add_option("--initial", initial_path,
                 "Start from a deformed state (.vtu with point displacement_mm, as --deformed "
                 "writes), to continue a load path; the first stage should begin at its loads");
  return tool.run(argc, argv, [&] {
    if (!defaults_path.empty()) {
      cli::OutputFiles out;
      io::write_parameters(out.add(defaults_path), io::Parameters(beat::beat_schema()));
      out.commit();
      return;
    }
    for (const auto& [value, flag] :
         {std::pair{&mesh_path, "--mesh"}, std::pair{&surfaces_path, "--surfaces"},
          std::pair{&output, "-o"}})
      if (value->empty()) fail_input("{} is required", flag);
    if (!dynamic_path.empty()) {
      if (!deformed.empty() || !initial_path.empty())
        fail_input("--deformed and --initial belong to --static problems");
      const mech::StaticProblem problem = mech::read_static_problem(dynamic_path);
      if (!problem.dynamics)
        fail_input("{}: no 'dynamics' block: a static problem runs with --static", dynamic_path);
      const TetMesh mesh = io::read_tet_mesh(mesh_path);
      const SurfaceMesh surfaces = io::read_surface(surfaces_path);
      const Stopwatch start;
      const mech::DynamicResult r = mech::run_dynamic_problem(problem, mesh, surfaces, mesh_path);
      const double seconds = start.seconds();
      spdlog::info(
          "{} tetrahedra, {} free dofs: {} steps, {} Newton iterations, {} factorisations, "
          "{} CG iterations, {:.1f} s (assembly {:.1f} s, linear solves {:.1f} s)",
          mesh.tets.size(), r.free_dofs, r.steps, r.solver.iterations, r.solver.factorisations,
          r.solver.cg_iterations, seconds, r.solver.assembly_seconds, r.solver.solve_seconds);
      cli::OutputFiles out;
      io::write_csv(out.add(output), r.series);
      if (!loads_path.empty()) io::write_csv(out.add(loads_path), r.loads);
      if (!summary.empty())
        write_summary(out.add(summary),
                      {{"tetrahedra", double(mesh.tets.size())},
                       {"free_dofs", double(r.free_dofs)},
                       {"steps", double(r.steps)},
                       {"factor_nonzeros", r.factor_nonzeros}},
                      r.solver, seconds);
      out.commit();
      return;
    }
    if (problem_path.empty()) {
      beat_args.summary = summary;
      if (!deformed.empty() || !initial_path.empty())
        fail_input("--deformed and --initial belong to --static problems");
      run_beat(beat_args, mesh_path, surfaces_path, output);
      return;
    }
    keep_freed_memory();
    const mech::StaticProblem problem = mech::read_static_problem(problem_path);
    TetMesh mesh = io::read_tet_mesh(mesh_path);
    const SurfaceMesh surfaces = io::read_surface(surfaces_path);
    std::optional<Points> initial;
    if (!initial_path.empty()) {
      initial =
          displaced_points(mesh.points, io::read_tet_mesh(initial_path).point_data, initial_path);
    }
    const Stopwatch start;
    const mech::StaticResult r =
        mech::run_static_problem(problem, mesh, surfaces, mesh_path, initial ? &*initial : nullptr);
    const double seconds = start.seconds();
    spdlog::info(
        "{} tetrahedra, {} free dofs: {} Newton iterations, {} factorisations, {:.2f} s "
        "(assembly {:.2f} s, linear solves {:.2f} s, of which factorisations {:.2f} s); factor "
        "nonzeros {:.3g}",
        mesh.tets.size(), r.free_dofs, r.solver.iterations, r.solver.factorisations, seconds,
        r.solver.assembly_seconds, r.solver.solve_seconds, r.solver.factor_seconds,
        r.factor_nonzeros);
    cli::OutputFiles out;
    io::write_csv(out.add(output), r.path);
    if (!deformed.empty()) {
      mesh.point_data["displacement_mm"] = displacement_mm(mesh.points, r.x);
      io::write_tet_mesh(out.add(deformed), mesh);
    }
    if (!summary.empty())
      write_summary(out.add(summary),
                    {{"tetrahedra", double(mesh.tets.size())},
                     {"free_dofs", double(r.free_dofs)},
                     {"matrix_blocks", double(r.blocks)},
                     {"factor_nonzeros", r.factor_nonzeros}},
                    r.solver, seconds);
    out.commit();
  });
}
