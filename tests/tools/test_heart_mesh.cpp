// heart-mesh end to end on the phantom: tags, rings, volumes, quality, determinism, bad input.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>

#include "heart/core/units.h"
#include "heart/io/csv.h"
#include "heart/io/image_files.h"
#include "heart/io/vtk_files.h"
#include "heart/mesh/tet_mesh_ops.h"
#include "heart/phantom/biventricular.h"
#include "support/test_support.h"

using namespace heart;
namespace fs = std::filesystem;

namespace {

struct Meshed {
  fs::path dir;
  double exact_lv = 0, exact_rv = 0;
};

class HeartMesh : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    m_ = new Meshed{test::temp_dir()};
    const auto d = m_->dir;
    auto r = test::run_tool(
        "heart-phantom",
        fmt::format("-q -o {}/phantom.mha --volumes {}/exact.csv", d.string(), d.string()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const io::Table exact = io::read_csv(d / "exact.csv");
    m_->exact_lv = exact.numbers("LV_cavity_mL")[0];
    m_->exact_rv = exact.numbers("RV_cavity_mL")[0];
    r = test::run_tool("heart-mesh",
                       fmt::format("-q {0}/phantom.mha -o {0}/mesh.vtu --surfaces "
                                   "{0}/surfaces.vtp --target-cells 20000 --quality {0}/q.csv",
                                   d.string()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete m_; }
  static double quality(const std::string& name) {
    const io::Table q = io::read_csv(m_->dir / "q.csv");
    const auto& names = q.text("quantity");
    const auto values = q.numbers("value");
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return values[i];
    ADD_FAILURE() << "no " << name;
    return 0;
  }
  static Meshed* m_;
};
Meshed* HeartMesh::m_ = nullptr;

// The mean of a closed polyline's nodes (its first node repeated last).
Eigen::Vector3d ring_centre(const io::PolylineSet& rings, std::size_t l) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k + 1 < rings.lines[l].size(); ++k)
    c += rings.points.col(rings.lines[l][k]);
  return c / static_cast<double>(rings.lines[l].size() - 1);
}

void expect_refused(const std::string& args, const std::string& message) {
  const fs::path out = test::temp_dir();
  const auto r = test::run_tool(
      "heart-mesh", args + fmt::format(" -o {0}/m.vtu --surfaces {0}/s.vtp", out.string()));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << "expected '" << message << "' in:\n"
                                                    << r.err;
  EXPECT_FALSE(fs::exists(out / "m.vtu"));
  EXPECT_FALSE(fs::exists(out / "s.vtp"));
}

}  // namespace

TEST_F(HeartMesh, TagsRingsVolumesAndQuality) {
  const TetMesh mesh = io::read_tet_mesh(m_->dir / "mesh.vtu");
  EXPECT_NEAR(static_cast<double>(mesh.tets.size()) / 20000, 1.0, 0.25);
  const SurfaceMesh s = io::read_surface(m_->dir / "surfaces.vtp");
  std::map<int, int> tags;
  for (double t : s.cell_data.at("tag").values) ++tags[static_cast<int>(t)];
  for (int t = 1; t <= 4; ++t) EXPECT_GT(tags[t], 50) << "tag " << t;
  const auto rings = io::read_polylines(m_->dir / "rings.vtp");
  ASSERT_EQ(rings.lines.size(), 4u);
  std::vector<double> valves = rings.cell_data.at("valve").values;
  std::sort(valves.begin(), valves.end());
  EXPECT_EQ(valves, (std::vector<double>{1, 2, 3, 4}));
  for (const auto& l : rings.lines) EXPECT_EQ(l.front(), l.back());  // closed
  // Point valve in surfaces.vtp marks ring nodes.
  const auto& pv = s.point_data.at("valve").values;
  EXPECT_GT(std::count_if(pv.begin(), pv.end(), [](double v) { return v > 0; }), 60);
  // Cavities within 3% of the phantom's exact volumes, wall thicknesses as built.
  EXPECT_NEAR(quality("LV_cavity_mesh_mL") / m_->exact_lv, 1.0, 0.03);
  EXPECT_NEAR(quality("RV_cavity_mesh_mL") / m_->exact_rv, 1.0, 0.03);
  EXPECT_NEAR(quality("LV_wall_mean_mm"), 10, 1.5);
  EXPECT_NEAR(quality("RV_wall_mean_mm"), 4.5, 1.5);
  EXPECT_GT(quality("min_dihedral_deg"), 5);
  EXPECT_EQ(quality("inverted"), 0);
  for (const auto& t : mesh.tets) ASSERT_GT(signed_volume(mesh.points, t), 0);
}

TEST_F(HeartMesh, SameImageSameMesh) {
  const fs::path d = test::temp_dir();
  const auto r = test::run_tool(
      "heart-mesh", fmt::format("-q {}/phantom.mha -o {}/mesh.vtu --surfaces {}/surfaces.vtp "
                                "--target-cells 20000",
                                m_->dir.string(), d.string(), d.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"mesh.vtu", "surfaces.vtp", "rings.vtp"})
    EXPECT_EQ(test::read_text(d / f), test::read_text(m_->dir / f)) << f;
}

// Nodes along a space-filling curve, cells by their nodes: a cell's nodes lie close in the
// numbering, and so do consecutive cells' (CGAL's own order put them a median half the mesh
// apart, which made assembly miss the cache on every node).
TEST_F(HeartMesh, NumberedForMemoryLocality) {
  const TetMesh mesh = io::read_tet_mesh(m_->dir / "mesh.vtu");
  const auto nodes = static_cast<double>(mesh.points.cols());
  std::vector<int> span, jump;
  int previous = 0;
  for (const auto& t : mesh.tets) {
    const auto [lo, hi] = std::minmax_element(t.begin(), t.end());
    span.push_back(*hi - *lo);
    jump.push_back(std::abs(*lo - previous));
    previous = *lo;
  }
  auto median = [](std::vector<int> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  EXPECT_LT(median(span), 0.02 * nodes);
  EXPECT_LE(median(jump), 1);
  for (std::size_t c = 1; c < mesh.tets.size(); ++c) {
    auto a = mesh.tets[c - 1], b = mesh.tets[c];
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    ASSERT_LE(a, b) << "cell " << c;
  }
}

TEST_F(HeartMesh, ObliqueAnisotropicNiftiImage) {
  const fs::path d = test::temp_dir();
  auto r = test::run_tool(
      "heart-phantom",
      fmt::format("-q -o {}/cine.nii.gz --voxel 1.25,1.25,2.5 --rotate 25", d.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = test::run_tool("heart-mesh",
                     fmt::format("-q {0}/cine.nii.gz -o {0}/mesh.vtu --surfaces {0}/s.vtp "
                                 "--target-cells 20000 --quality {0}/q.csv",
                                 d.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::Table q = io::read_csv(d / "q.csv");
  const auto v = q.numbers("value");
  const auto& n = q.text("quantity");
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (n[i] == "LV_cavity_mesh_mL") {
      EXPECT_NEAR(v[i] / m_->exact_lv, 1.0, 0.03);
    }
    if (n[i] == "RV_cavity_mesh_mL") {
      EXPECT_NEAR(v[i] / m_->exact_rv, 1.0, 0.03);
    }
  }
  // The mesh sits in the physical frame: the LV apex near (0, 0, -72) mm whatever the grid.
  const TetMesh mesh = io::read_tet_mesh(d / "mesh.vtu");
  EXPECT_NEAR(mesh.points.row(2).minCoeff() / units::mm, -72, 1.5);
}

TEST_F(HeartMesh, ThinWallLeakIsSealedAndReported) {
  // A tunnel of LV label through the lateral LV wall to the outside.
  Image img = io::read_image(m_->dir / "phantom.mha");
  const Eigen::Vector3d c = img.point_to_index(Eigen::Vector3d(-30e-3, 0, -10e-3));
  const int j = static_cast<int>(std::lround(c[1])), k = static_cast<int>(std::lround(c[2]));
  for (int i = 0; i < img.size[0]; ++i) {
    const double x = img.index_to_point(Eigen::Vector3d(i, j, k)).x();
    if (x > -40e-3 && x < -25e-3) img.data[img.offset(i, j, k)] = 2;
  }
  const fs::path d = test::temp_dir();
  io::write_image(d / "leaky.mha", img);
  const auto r =
      test::run_tool("heart-mesh", fmt::format("{0}/leaky.mha -o {0}/m.vtu --surfaces {0}/s.vtp "
                                               "--target-cells 20000 --quality {0}/q.csv",
                                               d.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("1 leaks sealed"), std::string::npos) << r.err;
  EXPECT_EQ(io::read_polylines(d / "rings.vtp").lines.size(), 4u);
}

TEST_F(HeartMesh, LandmarksNameTheValves) {
  // Landmarks at the phantom's mitral and aortic channels, but swapped: the rings follow them.
  const fs::path d = test::temp_dir();
  std::ofstream(d / "landmarks.csv") << "valve,x_mm,y_mm,z_mm\naortic,-9,-3,23\nmitral,14,8,23\n";
  const auto r = test::run_tool("heart-mesh",
                                fmt::format("-q {}/phantom.mha -o {}/m.vtu --surfaces {}/s.vtp "
                                            "--target-cells 20000 --landmarks {}/landmarks.csv",
                                            m_->dir.string(), d.string(), d.string(), d.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rings = io::read_polylines(d / "rings.vtp");
  for (std::size_t l = 0; l < rings.lines.size(); ++l) {
    const Eigen::Vector3d c = ring_centre(rings, l);
    const int valve = static_cast<int>(rings.cell_data.at("valve").values[l]);
    if (valve == 1) {
      EXPECT_GT(c.x(), 5e-3);  // "mitral" now at the aortic channel (x = 14 mm)
    } else if (valve == 2) {
      EXPECT_LT(c.x(), 0.0);  // "aortic" at the mitral channel (x = -9 mm)
    }
  }
  std::ofstream(d / "bad.csv") << "valve,x_mm,y_mm,z_mm\nmitrale,0,0,0\n";
  expect_refused((m_->dir / "phantom.mha").string() + " --landmarks " + (d / "bad.csv").string(),
                 "valve 'mitrale' is not mitral, aortic, tricuspid or pulmonary");
}

TEST_F(HeartMesh, BadInput) {
  const fs::path d = test::temp_dir();
  Image img = io::read_image(m_->dir / "phantom.mha");
  Image no_myo = img;
  for (float& v : no_myo.data) v = v == 1 ? 0 : v;
  io::write_image(d / "no_myo.mha", no_myo);
  expect_refused((d / "no_myo.mha").string(), "no voxel has the myocardium label 1");
  // Close the valve channels: the endocardia have no opening.
  Image closed = img;
  for (int k = 0; k < img.size[2]; ++k)
    for (int jj = 0; jj < img.size[1]; ++jj)
      for (int i = 0; i < img.size[0]; ++i)
        if (img.index_to_point(Eigen::Vector3d(i, jj, k)).z() > 17e-3 &&
            closed.data[img.offset(i, jj, k)] > 1)
          closed.data[img.offset(i, jj, k)] = 1;
  io::write_image(d / "closed.mha", closed);
  expect_refused((d / "closed.mha").string() + " --target-cells 20000",
                 "endocardium has no opening");
  // An RV pool away from the myocardium.
  Image apart = img;
  for (float& v : apart.data) v = v == 3 ? 0 : v;
  apart.data[apart.offset(1, 1, 1)] = 3;
  io::write_image(d / "apart.mha", apart);
  expect_refused((d / "apart.mha").string(),
                 "RV blood pool (label 3) never touches the myocardium");
  ASSERT_EQ(
      test::run_tool("heart-phantom", fmt::format("-q -o {}/coarse.mha --voxel 3", d.string()))
          .exit_code,
      0);
  expect_refused((d / "coarse.mha").string() + " --target-cells 3000000", "cannot be met");
  expect_refused((m_->dir / "phantom.mha").string() + " --labels myo=1,lv=1",
                 "three different values");
  expect_refused("/nonexistent.mha", "no such file");
}

// What real end-diastolic label maps have (issue 22): an open base whose mitral and aortic
// openings touch, an RV free wall of 2.5 mm (one or two 1.5 mm voxels), or none at all.
class SegmentationLike : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::temp_dir());
    const auto d = dir_->string();
    for (const auto& [name, extra] :
         {std::pair{"seg", "--voxel 1.5"}, std::pair{"nowall", "--voxel 1.5 --rv-wall 0"},
          std::pair{"stack", "--voxel 1.5,1.5,8 --slice-shift 2"}}) {
      const auto r =
          test::run_tool("heart-phantom", fmt::format("-q -o {0}/{1}.mha --segmentation {2} "
                                                      "--volumes {0}/{1}_exact.csv",
                                                      d, name, extra));
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
  }
  static void TearDownTestSuite() { delete dir_; }
  struct Result {
    fs::path dir;
    std::map<std::string, double> q;
    std::string log;
  };
  static Result mesh(const std::string& image, const std::string& args) {
    Result out{test::temp_dir(), {}, {}};
    const auto r = test::run_tool("heart-mesh",
                                  fmt::format("{0}/{1}.mha {3} -o {2}/m.vtu --surfaces {2}/s.vtp "
                                              "--quality {2}/q.csv",
                                              dir_->string(), image, out.dir.string(), args));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    out.log = r.err;
    if (r.exit_code != 0) return out;
    const io::Table q = io::read_csv(out.dir / "q.csv");
    const auto values = q.numbers("value");
    for (std::size_t i = 0; i < values.size(); ++i) out.q[q.text("quantity")[i]] = values[i];
    return out;
  }
  static double exact(const std::string& image, const char* column) {
    return io::read_csv(*dir_ / (image + "_exact.csv")).numbers(column)[0];
  }
  static void expect_four_rings(const fs::path& d) {
    const auto rings = io::read_polylines(d / "rings.vtp");
    std::vector<double> valves = rings.cell_data.at("valve").values;
    std::sort(valves.begin(), valves.end());
    EXPECT_EQ(valves, (std::vector<double>{1, 2, 3, 4}));
  }
  static fs::path* dir_;
};
fs::path* SegmentationLike::dir_ = nullptr;

TEST_F(SegmentationLike, FourRingsClosedWallsAndVolumesAtEveryTarget) {
  // Measured (1.5 mm voxels): 10k is held at about 14k cells by the thin wall (LV -1.6%; -5.1%
  // with the nodes on the chords, --on-surface), 20k, 40k, 80k within 0.7%.
  for (int target : {10000, 20000, 40000, 80000}) {
    SCOPED_TRACE(target);
    const Result m = mesh("seg", fmt::format("--target-cells {}", target));
    if (m.q.empty()) continue;
    expect_four_rings(m.dir);
    EXPECT_EQ(m.q.at("LV_openings_split"), 1);  // mitral and aortic: one opening
    EXPECT_EQ(m.q.at("RV_openings_split"), 0);
    EXPECT_EQ(m.q.at("LV_perforations"), 0);
    EXPECT_EQ(m.q.at("RV_perforations"), 0);
    EXPECT_GT(m.q.at("min_dihedral_deg"), 5);
    EXPECT_EQ(m.q.at("inverted"), 0);
    EXPECT_NEAR(m.q.at("LV_cavity_mesh_mL") / exact("seg", "LV_cavity_mL"), 1, 0.03);
    EXPECT_NEAR(m.q.at("RV_cavity_mesh_mL") / exact("seg", "RV_cavity_mL"), 1, 0.03);
    EXPECT_GT(m.q.at("chord_nodes_moved"), 1000);
    const double n = m.q.at("tetrahedra");
    if (m.q.at("target_held_by_thin_walls") == 1) {
      EXPECT_LT(n, 1.6 * target);
      EXPECT_NE(m.log.find("thin walls"), std::string::npos);
    } else {
      EXPECT_NEAR(n / target, 1, 0.25);
    }
    EXPECT_GT(m.q.at("thickened_wall_voxels"), 0);  // the 2.5 mm wall's one-voxel stretches
    // Cells through the walls below the valves (measured: LV 3, septum 3, RV 1 at 20k-80k).
    EXPECT_GE(m.q.at("cells_through_RV_free_wall_min"), 1);
    if (target >= 20000) {
      EXPECT_GE(m.q.at("cells_through_LV_free_wall_min"), 2);
      EXPECT_GE(m.q.at("cells_through_septum_min"), 2);
    }
  }
}

TEST_F(SegmentationLike, SameLabelsSameMesh) {
  const Result a = mesh("seg", "-q --target-cells 20000"),
               b = mesh("seg", "-q --target-cells 20000");
  for (const char* f : {"m.vtu", "s.vtp", "rings.vtp"})
    EXPECT_EQ(test::read_text(a.dir / f), test::read_text(b.dir / f)) << f;
}

TEST_F(SegmentationLike, LandmarksPlaceTheSplitOfAMergedOpening) {
  // Landmarks at the phantom's mitral (-9, -3) and aortic openings, swapped: the rings follow.
  const phantom::BiventricularShape s = phantom::segmentation_like();
  const Eigen::Vector2d m = s.valves[0].centre / units::mm, a = s.valves[1].centre / units::mm;
  const fs::path d = test::temp_dir();
  std::ofstream(d / "l.csv") << fmt::format(
      "valve,x_mm,y_mm,z_mm\naortic,{},{},14\nmitral,{},{},14\n", m.x(), m.y(), a.x(), a.y());
  const Result r =
      mesh("seg", fmt::format("--target-cells 20000 --landmarks {}", (d / "l.csv").string()));
  ASSERT_FALSE(r.q.empty());
  EXPECT_NE(r.log.find("between the nodes nearer each landmark"), std::string::npos) << r.log;
  const auto rings = io::read_polylines(r.dir / "rings.vtp");
  for (std::size_t l = 0; l < rings.lines.size(); ++l) {
    const Eigen::Vector3d c = ring_centre(rings, l);
    const int valve = static_cast<int>(rings.cell_data.at("valve").values[l]);
    const Eigen::Vector2d at = c.head<2>() / units::mm;
    if (valve == 1) {
      EXPECT_LT((at - a).norm(), (at - m).norm());  // "mitral" at the aortic lobe
    } else if (valve == 2) {
      EXPECT_LT((at - m).norm(), (at - a).norm());
    }
  }
}

TEST_F(SegmentationLike, RvFreeWallSynthesisedWhenTheLabelsHaveNone) {
  // ACDC-style: no RV myocardium, so the RV pool meets the background; --rv-wall grows one.
  const Result r = mesh("nowall", "--target-cells 20000 --rv-wall 2.5");
  ASSERT_FALSE(r.q.empty());
  expect_four_rings(r.dir);
  EXPECT_GT(r.q.at("synthetic_RV_wall_voxels"), 1000);
  EXPECT_NE(r.log.find("RV free wall synthesised"), std::string::npos);
  EXPECT_EQ(r.q.at("RV_openings_split"), 1);  // no RV plate: the whole RV base is open
  EXPECT_EQ(r.q.at("RV_perforations"), 0);
  EXPECT_NEAR(r.q.at("RV_cavity_mesh_mL") / exact("nowall", "RV_cavity_mL"), 1, 0.03);
  EXPECT_NEAR(r.q.at("LV_cavity_mesh_mL") / exact("nowall", "LV_cavity_mL"), 1, 0.03);
}

TEST_F(SegmentationLike, ShortAxisStackOfMisalignedEightMillimetreSlices) {
  // 1.5 x 1.5 x 8 mm, slices shifted by up to 2 mm: realigned, interpolated by shape. Measured
  // against the exact heart (the stack's own labels lose about 2%): LV -3.6, -2.5, -2.4, -2.3%
  // at 10k (held at 12.8k cells), 20k, 40k, 80k; RV about -2%. At 80k the first mesh
  // perforates the RV free wall (6.6 mm^2) and is meshed again finer there (docs/meshing.md).
  for (int target : {10000, 20000, 40000, 80000}) {
    SCOPED_TRACE(target);
    const Result m = mesh("stack", fmt::format("--target-cells {}", target));
    if (m.q.empty()) continue;
    expect_four_rings(m.dir);
    EXPECT_GT(m.q.at("slice_shift_max_mm"), 1.0);
    if (target == 80000) {
      EXPECT_GE(m.q.at("wall_repairs"), 1);
      EXPECT_NE(m.log.find("a thin wall was perforated at"), std::string::npos) << m.log;
    }
    EXPECT_EQ(m.q.at("LV_perforations") + m.q.at("RV_perforations"), 0);
    EXPECT_GT(m.q.at("min_dihedral_deg"), 5);
    EXPECT_NEAR(m.q.at("LV_cavity_mesh_mL") / exact("stack", "LV_cavity_mL"), 1, 0.05);
    EXPECT_NEAR(m.q.at("RV_cavity_mesh_mL") / exact("stack", "RV_cavity_mL"), 1, 0.05);
  }
}

TEST_F(SegmentationLike, RunawaySurfaceStopsAtTheVertexBound) {
  const fs::path d = test::temp_dir();
  const auto r = test::run_tool(
      "heart-mesh", fmt::format("{0}/seg.mha --facet-distance 0.002 --facet-size 5 --cell-size 5 "
                                "-o {1}/m.vtu --surfaces {1}/s.vtp",
                                dir_->string(), d.string()));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("meshing stopped at its bound"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "m.vtu"));
}
