// heart-mesh: a labelled image of the ventricles to a tagged tetrahedral mesh (CGAL Mesh_3).
#include <spdlog/spdlog.h>

#include "heart/cli/output_files.h"
#include "heart/cli/tool.h"
#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/image_files.h"
#include "heart/io/vtk_files.h"
#include "heart/mesh/heart_mesher.h"

int main(int argc, char** argv) {
  heart::cli::Tool tool(
      "heart-mesh",
      "Tetrahedral mesh of the myocardium from a labelled image (.mha, .mhd, .nii, .nii.gz;\n"
      "labels: 0 background, myocardium, LV and RV blood pools), with CGAL Mesh_3 on the\n"
      "myocardium's signed distance. A stack of thick slices is realigned and interpolated by\n"
      "shape first. The labels are cleaned: the largest component of each label is kept,\n"
      "holes are filled, a pool touching the outside anywhere but its valve openings (the two\n"
      "largest basal contacts) is sealed, walls one voxel thin are thickened to two, and with\n"
      "--rv-wall an RV free wall is grown (all reported). Sizes are bounded by the local wall\n"
      "thickness; the boundary nodes are then moved off the facets' chords (--on-surface not\n"
      "to), and a mesh that perforated a thin wall is made again finer around the hole.\n"
      "Writes mesh.vtu (cell region), surfaces.vtp (cell tag: 1 LV endocardium, 2 RV\n"
      "endocardium, 3 epicardium, 4 base/other; point mesh_point_id, valve) and rings.vtp (one\n"
      "closed polyline per valve: cell valve 1 mitral, 2 aortic, 3 tricuspid, 4 pulmonary). In\n"
      "each ventricle the larger opening is the inflow valve unless --landmarks says otherwise;\n"
      "one opening holding both valves (an open base) is split in two by a chord.\n"
      "Coordinates in mm, in the image's LPS frame.",
      "  heart-mesh phantom.mha -o mesh.vtu --surfaces surfaces.vtp --target-cells 80000\n"
      "  heart-mesh labels.nii.gz --labels myo=1,lv=2,rv=3 --cell-size 2.5 -o mesh.vtu \\\n"
      "             --surfaces surfaces.vtp --quality quality.csv");
  auto& app = tool.app();
  std::string image_path, mesh_path, surfaces_path, rings_path, quality_path, labels_text,
      landmarks_path;
  heart::MeshingCriteria c;
  double facet_size = c.facet_size / heart::units::mm,
         facet_distance = c.facet_distance / heart::units::mm,
         cell_size = c.cell_size / heart::units::mm;
  std::optional<int> target;
  std::optional<double> resample;
  std::vector<std::string> optimisers = {"perturb", "exude"};
  app.add_option("image", image_path, "Labelled image")->required();
  app.add_option("-o,--output", mesh_path, "mesh.vtu to write")->required();
  app.add_option("--surfaces", surfaces_path, "surfaces.vtp to write")->required();
  app.add_option("--rings", rings_path, "rings.vtp to write (default: beside --surfaces)");
  app.add_option("--quality", quality_path, "Quality report CSV (quantity,value)");
  std::string labels_out;
  app.add_option("--meshed-labels", labels_out,
                 "Image of the labels as meshed (after resampling and clean-up) to write");
  app.add_option("--labels", labels_text, "Label values, e.g. myo=1,lv=2,rv=3");
  app.add_option("--landmarks", landmarks_path, "CSV valve,x_mm,y_mm,z_mm naming the valves");
  app.add_option("--target-cells", target, "Choose sizes to land near N tetrahedra (within 25%)");
  app.add_option("--facet-angle", c.facet_angle_deg, "Minimum facet angle, deg")
      ->capture_default_str();
  app.add_option("--facet-size", facet_size, "Maximum facet size, mm")->capture_default_str();
  app.add_option("--facet-distance", facet_distance,
                 "Maximum facet distance to the label surface, mm")
      ->capture_default_str();
  app.add_option("--cell-ratio", c.cell_radius_edge_ratio, "Maximum cell radius-edge ratio")
      ->capture_default_str();
  app.add_option("--cell-size", cell_size, "Maximum cell size in the myocardium, mm")
      ->capture_default_str();
  app.add_option("--optimisers", optimisers, "Any of perturb, exude, lloyd, odt")
      ->check(CLI::IsMember({"perturb", "exude", "lloyd", "odt", "none"}))
      ->delimiter(',')
      ->capture_default_str();
  std::optional<double> smoothing_mm;
  app.add_option("--smoothing", smoothing_mm,
                 "Gaussian sigma (mm) on the myocardium's signed distance before meshing, "
                 "clipped so that no voxel changes side; 0 for none (default: half the "
                 "largest voxel spacing)");
  double rv_wall_mm = 0;
  app.add_option("--rv-wall", rv_wall_mm,
                 "Synthesise an RV free wall this thick (mm) around the RV pool where it meets "
                 "the background, for label maps without RV myocardium (ACDC, M&Ms)");
  bool on_surface = false;
  app.add_flag("--on-surface", on_surface,
               "Keep the boundary nodes on the label surface (by default they are moved off "
               "the facets' chords, so that coarse facets keep the cavities' volumes)");
  bool keep_slices = false;
  app.add_flag("--keep-slices", keep_slices,
               "Do not realign a stack's slices on the LV pool's centroids before resampling");
  bool uniform_sizes = false;
  app.add_flag("--uniform-sizes", uniform_sizes,
               "Do not bound the sizes by the local wall thickness (thin walls may perforate)");
  bool non_manifold = false;
  app.add_flag("--non-manifold", non_manifold, "Do not refine until the boundary is manifold");
  app.add_option("--resample", resample,
                 "Resample to isotropic voxels of this size (mm) first, by shape (each label's "
                 "signed distance interpolated); default for anisotropic images (a slice gap "
                 "over 1.5 times the in-plane spacing): the smallest spacing, at least 1 mm");

  return tool.run(argc, argv, [&] {
    using namespace heart;
    HeartMeshOptions o;
    if (!labels_text.empty()) o.labels = parse_labels(labels_text);
    if (!landmarks_path.empty()) o.landmarks = read_landmarks(landmarks_path);
    for (double v : {facet_size, facet_distance, cell_size, c.cell_radius_edge_ratio})
      if (!(v > 0)) fail_input("meshing sizes and ratios must be positive");
    if (!(c.facet_angle_deg > 0 && c.facet_angle_deg <= 30))
      fail_input("--facet-angle {}: expected (0, 30] degrees (CGAL guarantees up to 30)",
                 c.facet_angle_deg);
    c.facet_size = facet_size * units::mm;
    c.facet_distance = facet_distance * units::mm;
    c.cell_size = cell_size * units::mm;
    auto has = [&](const char* name) {
      return std::find(optimisers.begin(), optimisers.end(), name) != optimisers.end();
    };
    c.perturb = has("perturb");
    c.exude = has("exude");
    c.lloyd = has("lloyd");
    c.odt = has("odt");
    c.manifold = !non_manifold;
    c.thin_wall_sizing = !uniform_sizes;
    o.align_slices = !keep_slices;
    o.correct_chords = !on_surface;
    if (!(rv_wall_mm >= 0 && rv_wall_mm <= 10))
      fail_input("--rv-wall {}: expected 0 to 10 mm", rv_wall_mm);
    o.rv_wall = rv_wall_mm * units::mm;
    if (smoothing_mm) {
      if (*smoothing_mm < 0) fail_input("--smoothing must not be negative");
      c.smoothing = *smoothing_mm * units::mm;
    }
    o.criteria = c;
    o.target_cells = target;
    if (resample) o.resample = *resample * units::mm;
    if (rings_path.empty())
      rings_path = (std::filesystem::path(surfaces_path).parent_path() / "rings.vtp").string();

    const HeartMesh m = mesh_heart(io::read_image(image_path), o, image_path);
    log_quality(m);
    cli::OutputFiles out;
    io::write_tet_mesh(out.add(mesh_path), m.labelled.mesh);
    io::write_surface(out.add(surfaces_path), m.surfaces.surfaces);
    write_rings(out.add(rings_path), m.labelled.mesh.points, m.surfaces.rings);
    if (!quality_path.empty()) io::write_csv(out.add(quality_path), quality_table(m));
    if (!labels_out.empty()) io::write_image(out.add(labels_out), m.meshed_labels);
    out.commit();
  });
}
