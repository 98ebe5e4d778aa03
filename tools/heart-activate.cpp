// heart-activate: anisotropic multi-front Eikonal depolarisation and restitution repolarisation.
#include <spdlog/spdlog.h>

#include "heart/cli/output_files.h"
#include "heart/cli/tool.h"
#include "heart/core/error.h"
#include "heart/core/stopwatch.h"
#include "heart/core/units.h"
#include "heart/ep/activation.h"
#include "heart/io/vtk_files.h"

int main(int argc, char** argv) {
  heart::cli::Tool tool(
      "heart-activate",
      "Depolarisation times T_d from v sqrt(grad T' D grad T) = 1, D = (1 - r) f f' + r I (f the\n"
      "cell fibres, r the anisotropy ratio), from several onsets (the earliest arrival wins),\n"
      "and repolarisation times T_r = T_d + APD with APD from the restitution curve\n"
      "APD = APD_max (1 - exp(-DI / tau)), DI = period - APD (steady state over beats).\n"
      "Onsets CSV: x_mm,y_mm,z_mm,t_ms (points; exact values around each) or region,t_ms (a\n"
      "surface tag: 1/lv, 2/rv, 3/epi, 4/base; needs --surfaces; every node of it starts at t).\n"
      "Writes the mesh with point arrays activation_ms and repolarisation_ms.",
      "  heart-activate mesh.vtu --onsets onsets.csv --surfaces surfaces.vtp -o activated.vtu \\\n"
      "                 --velocity 900 --anisotropy 0.3 --summary activation.csv");
  auto& app = tool.app();
  std::string mesh_path, onsets_path, surfaces_path, output, summary;
  double velocity_mm_s = 900, r = 1, apd_max_ms = 300, tau_ms = 100, period_s = 0.93;
  app.add_option("mesh", mesh_path, "mesh.vtu (cell fibre needed when r < 1)")->required();
  app.add_option("--onsets", onsets_path, "Onsets CSV")->required();
  app.add_option("--surfaces", surfaces_path, "surfaces.vtp, for region onsets and summaries");
  app.add_option("-o,--output", output, "mesh.vtu to write")->required();
  app.add_option("--velocity", velocity_mm_s, "Conduction velocity along fibres, mm/s")
      ->capture_default_str();
  app.add_option("--anisotropy", r, "Anisotropy ratio r in (0, 1]")->capture_default_str();
  double onset_radius_mm = 2;
  app.add_option("--onset-radius", onset_radius_mm,
                 "Exact times within this distance of onset points, mm")
      ->capture_default_str();
  app.add_option("--apd-max", apd_max_ms, "Restitution APD_max, ms")->capture_default_str();
  app.add_option("--restitution-tau", tau_ms, "Restitution time constant, ms")
      ->capture_default_str();
  app.add_option("--period", period_s, "Heart period, s")->capture_default_str();
  app.add_option("--summary", summary, "Summary CSV (quantity,value)");
  return tool.run(argc, argv, [&] {
    using namespace heart;
    TetMesh mesh = io::read_tet_mesh(mesh_path);
    std::optional<SurfaceMesh> surfaces;
    if (!surfaces_path.empty()) surfaces = io::read_surface(surfaces_path);
    const Onsets onsets = read_onsets(onsets_path);
    const EikonalMedium medium{velocity_mm_s * units::mm, r, onset_radius_mm * units::mm};
    const Restitution rest{apd_max_ms * units::ms, tau_ms * units::ms, period_s};
    const Stopwatch start;
    const Activation a =
        activate(mesh, surfaces ? &*surfaces : nullptr, onsets, medium, rest, mesh_path);
    const double seconds = start.seconds();
    DataArray act{1, false, {}}, rep{1, false, {}};
    for (double t : a.depolarisation) act.values.push_back(t / units::ms);
    for (double t : a.repolarisation) rep.values.push_back(t / units::ms);
    mesh.point_data["activation_ms"] = std::move(act);
    mesh.point_data["repolarisation_ms"] = std::move(rep);
    const auto [lo, hi] = std::minmax_element(a.depolarisation.begin(), a.depolarisation.end());
    spdlog::info(
        "activation {:.1f} to {:.1f} ms ({} face solves for {} nodes; propagation {:.2f} s, "
        "with setup {:.2f} s); APD {:.1f} ms after {} beats",
        *lo / units::ms, *hi / units::ms, a.local_solves, mesh.points.cols(), a.solve_seconds,
        seconds, a.apd / units::ms, a.restitution_beats);
    cli::OutputFiles out;
    io::write_tet_mesh(out.add(output), mesh);
    if (!summary.empty())
      io::write_csv(out.add(summary), activation_summary(a, surfaces ? &*surfaces : nullptr));
    out.commit();
  });
}
