// heart-fibres: transmural coordinate and rule-based fibres.
#include <spdlog/spdlog.h>

#include "heart/cli/output_files.h"
#include "heart/cli/tool.h"
#include "heart/fibres/rule_based.h"
#include "heart/io/vtk_files.h"

int main(int argc, char** argv) {
  heart::cli::Tool tool(
      "heart-fibres",
      "Cell arrays transmural (0 endocardium .. 1 epicardium, from Laplace potentials) and\n"
      "fibre (unit vectors, helix angle linear in the transmural coordinate from --endo-angle\n"
      "to --epi-angle). The septum belongs to the LV wall: from the LV endocardium (0) to the\n"
      "RV endocardium (1). Helix angle = atan2(f.u, f.c), u the long axis from apex to base,\n"
      "c = u x r, r outward: -70 deg at the epicardium is a left-handed helix about u.",
      "  heart-fibres mesh.vtu --surfaces surfaces.vtp -o fibred.vtu");
  auto& app = tool.app();
  std::string mesh_path, surfaces_path, output;
  heart::FibreOptions o;
  app.add_option("mesh", mesh_path, "mesh.vtu")->required();
  app.add_option("--surfaces", surfaces_path, "surfaces.vtp (tags 1, 3, optionally 2; point valve)")
      ->required();
  app.add_option("-o,--output", output, "mesh.vtu to write")->required();
  app.add_option("--endo-angle", o.endo_angle, "Helix angle at the endocardium, deg")
      ->capture_default_str();
  app.add_option("--epi-angle", o.epi_angle, "Helix angle at the epicardium, deg")
      ->capture_default_str();
  return tool.run(argc, argv, [&] {
    using namespace heart;
    TetMesh mesh = io::read_tet_mesh(mesh_path);
    const SurfaceMesh surfaces = io::read_surface(surfaces_path);
    const FibreField f = rule_based_fibres(mesh, surfaces, o, surfaces_path);
    DataArray fibre{3, false, {}}, e{1, false, f.transmural};
    for (const auto& v : f.fibre) fibre.values.insert(fibre.values.end(), {v.x(), v.y(), v.z()});
    mesh.cell_data["fibre"] = std::move(fibre);
    mesh.cell_data["transmural"] = std::move(e);
    spdlog::info("fibres for {} cells; long axis ({:.3f}, {:.3f}, {:.3f})", mesh.tets.size(),
                 f.long_axis.x(), f.long_axis.y(), f.long_axis.z());
    cli::OutputFiles out;
    io::write_tet_mesh(out.add(output), mesh);
    out.commit();
  });
}
