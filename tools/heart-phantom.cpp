// heart-phantom: synthetic patients and benchmark geometries.
#include <spdlog/spdlog.h>
#include <Eigen/Geometry>

#include <optional>

#include "heart/cli/output_files.h"
#include "heart/cli/tool.h"
#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/csv.h"
#include "heart/io/gmsh_files.h"
#include "heart/io/image_files.h"
#include "heart/io/vtk_files.h"
#include "heart/mesh/heart_surfaces.h"
#include "heart/phantom/beating_sample.h"
#include "heart/phantom/benchmarks.h"
#include "heart/phantom/biventricular.h"

namespace {

Eigen::Vector3d parse_triplet(const std::string& text, char sep, const char* option) {
  Eigen::Vector3d v;
  std::stringstream in(text);
  std::string item;
  int k = 0;
  while (std::getline(in, item, sep)) {
    try {
      if (k < 3) v[k] = std::stod(item);
    } catch (const std::exception&) {
      heart::fail_input("{} '{}': '{}' is not a number", option, text, item);
    }
    ++k;
  }
  if (k == 1) return Eigen::Vector3d::Constant(v[0]);
  if (k != 3) heart::fail_input("{} '{}': expected one or three numbers", option, text);
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  heart::cli::Tool tool(
      "heart-phantom",
      "Synthetic patients and benchmark geometries.\n"
      "Default: a labelled image of an analytic biventricular heart (0 background, 1\n"
      "myocardium, 2 LV pool, 3 RV pool; --labels to change), LV 10 mm and RV 4 mm walls, the\n"
      "RV wrapping the LV, a basal cap pierced by four valve channels. Its exact cavity volumes\n"
      "(valve channels included) go to stderr and, with --volumes, to a CSV.\n"
      "--land-ellipsoid: the Land et al. 2015 truncated ellipsoid as mesh.vtu + surfaces.vtp.\n"
      "--land-beam H: the Land et al. 2015 beam at spacing H mm, mesh.vtu + surfaces.vtp.\n"
      "--arostica-ellipsoid: the Arostica et al. 2025 elastodynamics benchmark's ventricle (long\n"
      "axis x, apex at -x, cell fibre and sheet as the benchmark defines them) as mesh.vtu +\n"
      "surfaces.vtp (tags 1 endocardium, 3 epicardium, 4 base); with --gmsh FILE.msh on a Gmsh\n"
      "mesh of it (samples/verification/arostica_ellipsoid.geo makes one as the benchmark's\n"
      "toolkit does; mm, physical surfaces 1, 3, 4).\n"
      "--slab LxWxH: a box of tetrahedra with a uniform fibre (for Eikonal checks).\n"
      "--beating DIR: a two-chamber heart beating by an analytic affine motion (cavity volumes\n"
      "known exactly), as the inputs heart-volumes takes.\n"
      "--segmentation: the heart as real end-diastolic label maps show it: an open base (no\n"
      "cap: a 4 mm basal plate with the valve openings), the mitral and aortic openings\n"
      "touching (one opening of two lobes), an RV free wall of 2.5 mm (--rv-wall; 0 for none,\n"
      "as ACDC-style maps have it); with --voxel 1.5,1.5,8 --slice-shift 2 a short-axis stack\n"
      "misaligned by breath-holds.",
      "  heart-phantom -o phantom.mha --voxel 1\n"
      "  heart-phantom -o cine.nii.gz --voxel 1.5,1.5,8 --rotate 20 --volumes volumes.csv\n"
      "  heart-phantom -o sax.nii.gz --segmentation --voxel 1.5,1.5,8 --slice-shift 2\n"
      "  heart-phantom --land-ellipsoid --resolution 2 -o land.vtu --surfaces land_surfaces.vtp\n"
      "  heart-phantom --land-beam 0.25 -o beam.vtu --surfaces beam_surfaces.vtp\n"
      "  heart-phantom --arostica-ellipsoid --resolution 2 -o lv.vtu --surfaces lv_surfaces.vtp\n"
      "  gmsh -3 -setnumber h 5 samples/verification/arostica_ellipsoid.geo -o lv.msh\n"
      "  heart-phantom --arostica-ellipsoid --gmsh lv.msh -o lv.vtu --surfaces lv_surfaces.vtp\n"
      "  heart-phantom --slab 20x7x3 --spacing 0.5 --fibre 1,0,0 -o slab.vtu\n"
      "  heart-phantom --beating sample/ --frames 30 --period 0.93");
  auto& app = tool.app();
  std::string output, surfaces, beating, slab, voxel = "1", labels_text, volumes_path, gmsh;
  std::string fibre = "1,0,0";
  bool land = false, mirrored = false, arostica = false;
  double beam_spacing_mm = 0;
  int resolution = 1, wall_layers = 0;
  double spacing_mm = 0.5, scale = 1, rotate_deg = 0;
  heart::phantom::BeatingSampleOptions o;
  double field_spacing_mm = o.field_spacing / heart::units::mm;
  app.add_option("-o,--output", output, "Image (.mha, .nii.gz) or mesh (.vtu) to write");
  app.add_option("--voxel", voxel, "Voxel size in mm: one value or x,y,z")->capture_default_str();
  app.add_option("--scale", scale, "Scale factor on every length of the heart")
      ->capture_default_str();
  app.add_option("--rotate", rotate_deg, "Rotate the image grid by this angle (deg) about (1,1,1)");
  app.add_option("--labels", labels_text, "Label values, e.g. myo=1,lv=2,rv=3");
  app.add_option("--volumes", volumes_path, "CSV of the exact cavity and wall volumes");
  bool segmentation = false;
  std::optional<double> rv_wall_mm;
  double slice_shift_mm = 0;
  unsigned seed = 1;
  app.add_flag("--segmentation", segmentation,
               "Open base, touching mitral and aortic openings, 2.5 mm RV free wall");
  app.add_option("--rv-wall", rv_wall_mm, "RV free wall thickness in mm (0: no RV myocardium)");
  app.add_option("--slice-shift", slice_shift_mm,
                 "Shift each slice in its plane by up to this many mm (breath-hold misalignment)");
  app.add_option("--seed", seed, "Seed of the slice shifts")->capture_default_str();
  app.add_flag("--land-ellipsoid", land, "Write the Land 2015 truncated ellipsoid mesh");
  app.add_flag("--arostica-ellipsoid", arostica,
               "Write the Arostica 2025 benchmark's ventricle (3312, 27072, 92016 tetrahedra at N "
               "= 1, 2, 3)");
  app.add_option("--gmsh", gmsh,
                 "Arostica ellipsoid: the Gmsh mesh (.msh 4.1 or 2.2, mm) to put it on, in place "
                 "of --resolution's structured one");
  app.add_option("--land-beam", beam_spacing_mm,
                 "Write the Land 2015 beam (10 x 1 x 1 mm) at this spacing in mm, with surfaces "
                 "tagged 1 (clamped x = 0), 2 (pressurised z = 0), 3 (the rest)");
  app.add_option("--resolution", resolution,
                 "Land ellipsoid: N layers through the wall; Arostica ellipsoid: 2 N layers")
      ->capture_default_str();
  app.add_option("--wall-layers", wall_layers,
                 "Land ellipsoid: transmural layers, if not N (the surface keeps --resolution)");
  app.add_flag("--mirrored-layers", mirrored,
               "Land ellipsoid: split the prisms of every other layer the other way");
  app.add_option("--surfaces", surfaces, "Land ellipsoid: surfaces.vtp to write");
  app.add_option("--slab", slab, "Write a slab of LxWxH mm");
  app.add_option("--spacing", spacing_mm, "Slab: grid spacing in mm")->capture_default_str();
  app.add_option("--fibre", fibre, "Slab: fibre direction x,y,z")->capture_default_str();
  app.add_option("--beating", beating, "Folder to write the beating sample into");
  app.add_option("--frames", o.frames, "Beating: frames over one beat")->capture_default_str();
  app.add_option("--period", o.period, "Beating: heart period in s")->capture_default_str();
  app.add_option("--field-spacing", field_spacing_mm, "Beating: voxel size of the fields in mm")
      ->capture_default_str();
  app.add_option("--field-format", o.field_extension, "Beating: .mha, .nii or .nii.gz")
      ->capture_default_str();

  return tool.run(argc, argv, [&] {
    using namespace heart;
    const bool beam = beam_spacing_mm != 0;
    const int modes = !beating.empty() + land + arostica + !slab.empty() + beam;
    if (!gmsh.empty() && !arostica) fail_input("--gmsh goes with --arostica-ellipsoid");
    if (!gmsh.empty() && app.count("--resolution"))
      fail_input("--gmsh and --resolution: the mesh is either Gmsh's or the structured one");
    if (modes > 1)
      fail_input(
          "choose one of --beating, --land-ellipsoid, --arostica-ellipsoid, --land-beam, --slab");
    if (!beating.empty()) {
      o.field_spacing = field_spacing_mm * units::mm;
      phantom::write_beating_sample(beating, o);
      return;
    }
    if (output.empty()) fail_input("-o/--output is required");
    cli::OutputFiles out;
    if (land || beam || arostica) {
      if (surfaces.empty())
        fail_input("--land-ellipsoid, --arostica-ellipsoid and --land-beam need --surfaces");
      const auto benchmark = [&]() -> phantom::TaggedMesh {
        if (land) return phantom::land_ellipsoid(resolution, wall_layers, mirrored);
        if (!arostica) return phantom::land_beam(beam_spacing_mm * units::mm);
        if (gmsh.empty()) return phantom::arostica_ellipsoid(resolution);
        auto g = io::read_gmsh(gmsh);
        return phantom::arostica_ellipsoid(std::move(g.mesh), g.triangles, g.triangle_tags, gmsh);
      };
      const phantom::TaggedMesh m = benchmark();
      io::write_tet_mesh(out.add(output), m.mesh);
      io::write_surface(out.add(surfaces), m.surfaces);
      spdlog::info("{}: {} tetrahedra, {} points",
                   land       ? "Land 2015 ellipsoid"
                   : arostica ? "Arostica 2025 ellipsoid"
                              : "Land 2015 beam",
                   m.mesh.tets.size(), m.mesh.points.cols());
    } else if (!slab.empty()) {
      const Eigen::Vector3d size = parse_triplet(slab, 'x', "--slab") * units::mm;
      const TetMesh m =
          phantom::slab(size, spacing_mm * units::mm, parse_triplet(fibre, ',', "--fibre"));
      io::write_tet_mesh(out.add(output), m);
      spdlog::info("slab: {} tetrahedra, {} points", m.tets.size(), m.points.cols());
    } else {
      phantom::BiventricularShape shape =
          segmentation ? phantom::segmentation_like() : phantom::BiventricularShape{};
      if (rv_wall_mm) {
        if (!(*rv_wall_mm >= 0 && *rv_wall_mm <= 10))
          fail_input("--rv-wall {}: expected 0 to 10 mm", *rv_wall_mm);
        shape.rv_wall = *rv_wall_mm * units::mm;
      }
      if (!(slice_shift_mm >= 0 && slice_shift_mm <= 10))
        fail_input("--slice-shift {}: expected 0 to 10 mm", slice_shift_mm);
      shape.scale = scale;
      const Eigen::Vector3d spacing = parse_triplet(voxel, ',', "--voxel") * units::mm;
      // A stack's basal-most slice of myocardium is the plate: at least a slice thick.
      if (shape.open_base) shape.plate = std::max(shape.plate, spacing.z() / scale);
      if (!(scale > 0)) fail_input("--scale must be positive");
      phantom::Labels labels;
      if (!labels_text.empty()) {
        const HeartLabels l = parse_labels(labels_text);
        labels = {l.myocardium, l.lv, l.rv};
      }
      const Eigen::Matrix3d direction =
          Eigen::AngleAxisd(rotate_deg * M_PI / 180, Eigen::Vector3d(1, 1, 1).normalized())
              .toRotationMatrix();
      const Image img = phantom::biventricular_image(shape, labels, spacing, direction,
                                                     slice_shift_mm * units::mm, seed);
      io::write_image(out.add(output), img);
      const auto v = phantom::volumes(shape);
      spdlog::info(
          "phantom {}x{}x{} voxels; exact volumes: LV cavity {:.1f} mL, RV cavity {:.1f} "
          "mL, myocardium {:.1f} mL (valve channels included in the cavities)",
          img.size[0], img.size[1], img.size[2], v.lv / units::mL, v.rv / units::mL,
          v.myocardium / units::mL);
      if (!volumes_path.empty()) {
        io::Table t;
        t.add("LV_cavity_mL", {v.lv / units::mL});
        t.add("RV_cavity_mL", {v.rv / units::mL});
        t.add("myocardium_mL", {v.myocardium / units::mL});
        io::write_csv(out.add(volumes_path), t);
      }
    }
    out.commit();
  });
}
