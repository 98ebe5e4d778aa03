// heart-volumes end to end on the beating sample: both modes, and bad input.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <fstream>

#include "heart/io/csv.h"
#include "heart/io/image_files.h"
#include "heart/io/vtk_files.h"
#include "support/test_support.h"

using namespace heart;
namespace fs = std::filesystem;

namespace {

class HeartVolumes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sample_ = new fs::path(test::temp_dir() / "sample");
    const auto r = test::run_tool("heart-phantom", "--quiet --beating " + sample_->string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete sample_; }
  static const fs::path& sample() { return *sample_; }

  static std::string frames(const std::string& sub, const std::string& ext) {
    std::string out;
    for (int k = 0; k < 30; ++k)
      out += fmt::format(" {}/{}/frame_{:03d}{}", sample().string(), sub, k, ext);
    return out;
  }

  // Volumes relative to frame 0 follow the analytic law exactly (affine motion).
  static void expect_follows_truth(const io::Table& v, double tol) {
    const io::Table truth = io::read_csv(sample() / "truth.csv");
    for (const char* side : {"V_LV_mL", "V_RV_mL"}) {
      const auto a = v.numbers(side), b = truth.numbers(side);
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t k = 0; k < a.size(); ++k)
        EXPECT_NEAR(a[k] / a[0], b[k] / b[0], tol) << side << " frame " << k;
      // The polyhedral cavity is within 1% of the smooth ellipsoid's.
      EXPECT_NEAR(a[0] / b[0], 1.0, 0.01) << side;
    }
  }

  static fs::path* sample_;
};
fs::path* HeartVolumes::sample_ = nullptr;

}  // namespace

TEST_F(HeartVolumes, SurfaceSeriesMode) {
  const fs::path out = test::temp_dir() / "volumes.csv";
  const auto r = test::run_tool("heart-volumes", "--lv" + frames("lv", ".vtk") + " --rv" +
                                                     frames("rv", ".vtp") + " --period 0.93 -o " +
                                                     out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The LV comes as two patches with duplicated seams, one flipped: reported, then repaired.
  EXPECT_NE(r.err.find("2 patch(es), 1 component(s), 1 opening(s), 65 welded vertices"),
            std::string::npos)
      << r.err;
  const io::Table v = io::read_csv(out);
  EXPECT_EQ(v.columns(), (std::vector<std::string>{"frame", "t_s", "V_LV_mL", "V_RV_mL",
                                                   "q_LV_mL_s", "q_RV_mL_s"}));
  EXPECT_NEAR(v.numbers("t_s")[29], 0.93 * 29 / 30, 1e-12);
  expect_follows_truth(v, 1e-8);  // exact, but for the CSVs' 10 digits
}

TEST_F(HeartVolumes, DisplacementFieldAndPvdSeriesModesAgree) {
  const fs::path a = test::temp_dir() / "fields.csv", b = test::temp_dir() / "series.csv";
  const std::string mesh = " --mesh " + (sample() / "mesh" / "mesh.vtu").string() + " --surfaces " +
                           (sample() / "mesh" / "surfaces.vtp").string();
  auto r = test::run_tool("heart-volumes", mesh + " --fields" + frames("fields", ".mha") +
                                               " --period 0.93 -o " + a.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = test::run_tool("heart-volumes", mesh + " --series " + (sample() / "series.pvd").string() +
                                          " --period 0.93 -o " + b.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::Table va = io::read_csv(a), vb = io::read_csv(b);
  expect_follows_truth(va, 1e-6);  // fields are stored as float
  expect_follows_truth(vb, 1e-8);
  const auto la = va.numbers("V_LV_mL"), lb = vb.numbers("V_LV_mL");
  for (std::size_t k = 0; k < la.size(); ++k) EXPECT_NEAR(la[k], lb[k], 1e-4) << k;
  EXPECT_EQ(va.numbers("t_s"), vb.numbers("t_s"));
}

TEST_F(HeartVolumes, NiftiFieldsWithRasVectorsOption) {
  const fs::path dir = test::temp_dir() / "nii";
  auto r = test::run_tool("heart-phantom",
                          "--quiet --frames 6 --field-format .nii.gz --beating " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string fields;
  for (int k = 0; k < 6; ++k)
    fields += fmt::format(" {}/fields/frame_{:03d}.nii.gz", dir.string(), k);
  const std::string common = " --mesh " + (dir / "mesh" / "mesh.vtu").string() + " --surfaces " +
                             (dir / "mesh" / "surfaces.vtp").string() + " --fields" + fields +
                             " --period 0.93 -o ";
  const fs::path lps = dir / "lps.csv", ras = dir / "ras.csv";
  ASSERT_EQ(test::run_tool("heart-volumes", common + lps.string()).exit_code, 0);
  ASSERT_EQ(
      test::run_tool("heart-volumes", common + ras.string() + " --vector-frame ras").exit_code, 0);
  const io::Table truth = io::read_csv(dir / "truth.csv");
  const auto v = io::read_csv(lps).numbers("V_LV_mL"), t = truth.numbers("V_LV_mL");
  for (std::size_t k = 0; k < v.size(); ++k) EXPECT_NEAR(v[k] / v[0], t[k] / t[0], 1e-6);
  // The same LPS field read as RAS moves the mesh wrongly: volumes differ.
  EXPECT_GT(std::abs(io::read_csv(ras).numbers("V_LV_mL")[2] - v[2]), 0.1);
}

// ------------------------------------------------------------------ bad input: exit 2,
// a message naming the problem, no output file.

namespace {
void expect_refused(const std::string& args, const std::string& message) {
  const fs::path out = test::temp_dir() / "out.csv";
  const auto r = test::run_tool("heart-volumes", args + " -o " + out.string());
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << "expected '" << message << "' in:\n"
                                                    << r.err;
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    EXPECT_EQ(e.path().filename().string().rfind(".tmp-", 0), std::string::npos) << e.path();
}
}  // namespace

TEST_F(HeartVolumes, MissingFile) {
  expect_refused("--lv /nonexistent/frame.vtk --period 1", "/nonexistent/frame.vtk: no such file");
}

TEST_F(HeartVolumes, EmptySurface) {
  const fs::path f = test::temp_dir() / "empty.vtp";
  SurfaceMesh s;
  s.points = Points::Zero(3, 3);
  io::write_surface(f, s);
  expect_refused("--lv " + f.string() + " " + f.string() + " " + f.string() + " --period 1",
                 "empty.vtp: the surface has no triangles");
}

TEST_F(HeartVolumes, NonManifoldSurface) {
  const fs::path f = test::temp_dir() / "fin.vtp";
  SurfaceMesh s;
  s.points.resize(3, 5);
  s.points << 0, 1, 0, 0, 0, 0, 0, 1, 0, -1, 0, 0, 0, 1, 0.5;
  s.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  io::write_surface(f, s);
  expect_refused("--lv " + f.string() + " " + f.string() + " " + f.string() + " --period 1",
                 "fin.vtp: non-manifold surface");
}

TEST_F(HeartVolumes, MismatchedTopologyBetweenFrames) {
  const std::string lv0 = (sample() / "lv" / "frame_000.vtk").string();
  const std::string rv1 = (sample() / "rv" / "frame_001.vtp").string();
  expect_refused("--lv " + lv0 + " " + rv1 + " " + lv0 + " --period 1",
                 "frame_001.vtp: 2049 points");
}

TEST_F(HeartVolumes, FieldWithWrongNumberOfComponents) {
  const fs::path f = test::temp_dir() / "scalar.mha";
  Image img = io::read_image(sample() / "fields" / "frame_003.mha");
  img.components = 1;
  img.data.resize(img.voxels());
  io::write_image(f, img);
  expect_refused(" --mesh " + (sample() / "mesh" / "mesh.vtu").string() + " --surfaces " +
                     (sample() / "mesh" / "surfaces.vtp").string() + " --fields " + f.string() +
                     " " + f.string() + " " + f.string() + " --period 1",
                 "scalar.mha: a displacement field needs 3 components per voxel, the image has 1");
}

TEST_F(HeartVolumes, SurfacesWithoutTags) {
  const fs::path f = test::temp_dir() / "untagged.vtp";
  SurfaceMesh s = io::read_surface(sample() / "mesh" / "surfaces.vtp");
  s.cell_data.clear();
  io::write_surface(f, s);
  expect_refused(" --mesh " + (sample() / "mesh" / "mesh.vtu").string() + " --surfaces " +
                     f.string() + " --series " + (sample() / "series.pvd").string(),
                 "untagged.vtp: no array 'tag'");
}

TEST_F(HeartVolumes, UnknownTimingAndUsageErrors) {
  const std::string lv = frames("lv", ".vtk");
  expect_refused("--lv" + lv, "give --period SECONDS");
  expect_refused("--lv" + lv + " --period 1 --mesh x.vtu", "either --lv/--rv surface series");
  expect_refused("--period 1", "either --lv/--rv");
  expect_refused("--lv" + lv + " --period 1 --vector-frame xyz", "--vector-frame");
}

TEST(HeartTools, HelpAndVersion) {
  for (const char* tool : {"heart-volumes", "heart-observe", "heart-phantom"}) {
    const fs::path out = test::temp_dir() / "help.txt";
    const auto r = test::run_tool(tool, "--help > " + out.string());
    EXPECT_EQ(r.exit_code, 0) << tool;
    EXPECT_NE(test::read_text(out).find("Example:"), std::string::npos) << tool;
    const auto v = test::run_tool(tool, "--version > " + out.string());
    EXPECT_EQ(v.exit_code, 0) << tool;
    EXPECT_NE(test::read_text(out).find("(heartcal)"), std::string::npos) << tool;
  }
}
