#include "heart/phantom/beating_sample.h"

#include <spdlog/spdlog.h>
#include <Eigen/Geometry>

#include <cmath>

#include "heart/cli/output_files.h"
#include "heart/cli/progress.h"
#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/csv.h"
#include "heart/io/image_files.h"
#include "heart/io/vtk_files.h"
#include "heart/mesh/tet_mesh_ops.h"
#include "heart/phantom/beating.h"

namespace heart::phantom {
namespace fs = std::filesystem;

namespace {

std::string frame_name(int k, const char* ext) {
  return fmt::format("frame_{:03d}{}", k, ext);
}

// A surface as two patches split at the x-z plane, each with its own copy of the seam
// vertices, the second patch wound the other way.
SurfaceMesh as_two_patches(const SurfaceMesh& s, const Eigen::Vector3d& axis_point) {
  SurfaceMesh out;
  std::vector<std::vector<int>> local(2, std::vector<int>(s.points.cols(), -1));
  std::vector<Eigen::Vector3d> pts;
  for (int patch = 0; patch < 2; ++patch)
    for (const auto& t : s.triangles) {
      const Eigen::Vector3d c =
          (s.points.col(t[0]) + s.points.col(t[1]) + s.points.col(t[2])) / 3.0 - axis_point;
      if ((c.y() >= 0) != (patch == 0)) continue;
      Triangle nt;
      for (int k = 0; k < 3; ++k) {
        int& id = local[patch][t[k]];
        if (id < 0) id = static_cast<int>(pts.size()), pts.push_back(s.points.col(t[k]));
        nt[k] = id;
      }
      if (patch == 1) std::swap(nt[1], nt[2]);
      out.triangles.push_back(nt);
    }
  out.points.resize(3, static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) out.points.col(i) = pts[i];
  return out;
}

// Which chamber moves a reference point: the nearer one (they are 20 mm apart).
int chamber_of(const std::vector<Chamber>& ch, const Eigen::Vector3d& p) {
  const double split = 0.5 * (ch[0].shell.offset.x() + ch[0].shell.epi.r_short +
                              ch[1].shell.offset.x() - ch[1].shell.epi.r_short);
  return p.x() < split ? 0 : 1;
}

}  // namespace

void write_beating_sample(const fs::path& folder, const BeatingSampleOptions& o) {
  using units::mm;
  if (o.frames < 3) fail_input("--frames {}: at least 3 frames", o.frames);
  if (!(o.period > 0)) fail_input("--period must be positive");
  if (o.field_extension != ".mha" && o.field_extension != ".nii.gz" && o.field_extension != ".nii")
    fail_input("field format '{}': expected .mha, .nii or .nii.gz", o.field_extension);
  const auto chambers = two_chamber_heart(o.period);

  // End-diastolic mesh and surfaces.
  TetMesh mesh;
  std::vector<Triangle> tagged[5];
  DataArray region{1, true, {}};
  for (int c = 0; c < 2; ++c) {
    const ShellMesh s =
        ellipsoid_shell(chambers[c].shell, o.circumferential, o.longitudinal, o.transmural);
    const int base = static_cast<int>(mesh.points.cols());
    mesh.points.conservativeResize(3, base + s.mesh.points.cols());
    mesh.points.rightCols(s.mesh.points.cols()) = s.mesh.points;
    for (auto t : s.mesh.tets) {
      for (int& v : t) v += base;
      mesh.tets.push_back(t);
      region.values.push_back(c + 1);
    }
    auto shift = [&](std::vector<Triangle> tris) {
      for (auto& t : tris)
        for (int& v : t) v += base;
      return tris;
    };
    for (const auto& t : shift(s.endo)) tagged[c + 1].push_back(t);
    for (const auto& t : shift(s.epi)) tagged[3].push_back(t);
    for (const auto& t : shift(s.base)) tagged[4].push_back(t);
  }
  mesh.cell_data["region"] = region;
  std::vector<Triangle> all;
  std::vector<int> tags;
  for (int k = 1; k <= 4; ++k)
    for (const auto& t : tagged[k]) all.push_back(t), tags.push_back(k);
  const SurfaceMesh surfaces = extract_surface(mesh.points, all, tags);

  // The field grid: oblique, covering the mesh with a margin of two voxels.
  Image grid;
  grid.components = 3;
  grid.spacing = Eigen::Vector3d::Constant(o.field_spacing);
  grid.direction =
      Eigen::AngleAxisd(0.35, Eigen::Vector3d(1, 1, 1).normalized()).toRotationMatrix();
  {
    const Points local = grid.direction.transpose() * mesh.points;
    const Eigen::Vector3d lo = local.rowwise().minCoeff().array() - 2 * o.field_spacing;
    const Eigen::Vector3d hi = local.rowwise().maxCoeff().array() + 2 * o.field_spacing;
    grid.origin = grid.direction * lo;
    for (int a = 0; a < 3; ++a)
      grid.size[a] = static_cast<int>(std::ceil((hi[a] - lo[a]) / o.field_spacing)) + 1;
  }

  cli::OutputFiles out;
  io::write_tet_mesh(out.add(folder / "mesh" / "mesh.vtu"), mesh);
  io::write_surface(out.add(folder / "mesh" / "surfaces.vtp"), surfaces);

  const SurfaceMesh lv_surface =
      ellipsoid_surface(chambers[0].shell.endo, o.surface_circumferential, o.surface_longitudinal);
  const SurfaceMesh lv_patches = as_two_patches(lv_surface, Eigen::Vector3d::Zero());
  SurfaceMesh rv_surface =
      ellipsoid_surface(chambers[1].shell.endo, o.surface_circumferential, o.surface_longitudinal);
  rv_surface.points.colwise() += chambers[1].shell.offset;

  std::vector<io::SeriesEntry> entries;
  std::vector<double> t(o.frames), v_lv(o.frames), v_rv(o.frames), q_lv(o.frames), q_rv(o.frames);
  const double v0_lv = enclosed_volume(chambers[0].shell.endo);
  const double v0_rv = enclosed_volume(chambers[1].shell.endo);
  cli::Progress progress("sample frames", o.frames);
  for (int k = 0; k < o.frames; ++k) {
    t[k] = k * o.period / o.frames;
    v_lv[k] = v0_lv * chambers[0].law.fraction(t[k]) / units::mL;
    v_rv[k] = v0_rv * chambers[1].law.fraction(t[k]) / units::mL;
    q_lv[k] = -v0_lv * chambers[0].law.fraction_rate(t[k]) / units::mL;
    q_rv[k] = -v0_rv * chambers[1].law.fraction_rate(t[k]) / units::mL;

    Image field = grid;
    field.data.assign(grid.voxels() * 3, 0.0f);
    for (int kk = 0; kk < grid.size[2]; ++kk)
      for (int j = 0; j < grid.size[1]; ++j)
        for (int i = 0; i < grid.size[0]; ++i) {
          const Eigen::Vector3d p = grid.index_to_point(Eigen::Vector3d(i, j, kk));
          const Chamber& ch = chambers[chamber_of(chambers, p)];
          const Eigen::Vector3d u = (ch.move(p, t[k]) - p) / mm;  // ITK fields are in mm
          float* d = &field.data[3 * grid.offset(i, j, kk)];
          d[0] = static_cast<float>(u[0]), d[1] = static_cast<float>(u[1]),
          d[2] = static_cast<float>(u[2]);
        }
    io::write_image(out.add(folder / "fields" / frame_name(k, o.field_extension.c_str())), field);

    SurfaceMesh lv = lv_patches, rv = rv_surface;
    for (Eigen::Index i = 0; i < lv.points.cols(); ++i)
      lv.points.col(i) = chambers[0].move(lv.points.col(i), t[k]);
    for (Eigen::Index i = 0; i < rv.points.cols(); ++i)
      rv.points.col(i) = chambers[1].move(rv.points.col(i), t[k]);
    io::write_surface(out.add(folder / "lv" / frame_name(k, ".vtk")), lv, 42);
    io::write_surface(out.add(folder / "rv" / frame_name(k, ".vtp")), rv);

    TetMesh moved = mesh;
    for (Eigen::Index i = 0; i < moved.points.cols(); ++i) {
      const Eigen::Vector3d p = mesh.points.col(i);
      moved.points.col(i) = chambers[chamber_of(chambers, p)].move(p, t[k]);
    }
    const fs::path frame_file = folder / "series" / frame_name(k, ".vtu");
    io::write_tet_mesh(out.add(frame_file), moved);
    entries.push_back({t[k], frame_file});
    progress.advance();
  }
  io::write_pvd(out.add(folder / "series.pvd"), entries, folder);

  io::Table truth;
  std::vector<double> frame(o.frames);
  for (int k = 0; k < o.frames; ++k) frame[k] = k;
  truth.add("frame", frame);
  truth.add("t_s", t);
  truth.add("V_LV_mL", v_lv);
  truth.add("V_RV_mL", v_rv);
  truth.add("q_LV_mL_s", q_lv);
  truth.add("q_RV_mL_s", q_rv);
  io::write_csv(out.add(folder / "truth.csv"), truth);
  out.commit();
  spdlog::info("wrote the beating sample ({} frames, {} tetrahedra, {}x{}x{} field grid) to {}",
               o.frames, mesh.tets.size(), grid.size[0], grid.size[1], grid.size[2],
               folder.string());
}

}  // namespace heart::phantom
