// heart-phantom: synthetic patients and benchmark geometries.
#include "heart/cli/tool.h"
#include "heart/core/units.h"
#include "heart/phantom/beating_sample.h"

int main(int argc, char** argv) {
  heart::cli::Tool tool(
      "heart-phantom",
      "Synthetic test patients. --beating writes a two-chamber heart beating by an analytic\n"
      "affine motion (cavity volumes known exactly), as the inputs heart-volumes takes: the\n"
      "end-diastolic mesh.vtu + surfaces.vtp, a displacement field per frame, per-frame\n"
      "endocardial surfaces, a .pvd series of deformed meshes, and truth.csv.",
      "  heart-phantom --beating sample/ --frames 30 --period 0.93");
  auto& app = tool.app();
  std::string folder;
  heart::phantom::BeatingSampleOptions o;
  double spacing_mm = o.field_spacing / heart::units::mm;
  app.add_option("--beating", folder, "Folder to write the beating sample into")->required();
  app.add_option("--frames", o.frames, "Frames over one beat")->capture_default_str();
  app.add_option("--period", o.period, "Heart period in s")->capture_default_str();
  app.add_option("--field-spacing", spacing_mm, "Voxel size of the fields in mm")
      ->capture_default_str();
  app.add_option("--field-format", o.field_extension, "Field files: .mha, .nii or .nii.gz")
      ->capture_default_str();
  return tool.run(argc, argv, [&] {
    o.field_spacing = spacing_mm * heart::units::mm;
    heart::phantom::write_beating_sample(folder, o);
  });
}
