// heart-activate end to end: onsets by point and by region, outputs, and refusals.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "heart/io/csv.h"
#include "heart/io/vtk_files.h"
#include "support/test_support.h"

using namespace heart;
namespace fs = std::filesystem;

namespace {
fs::path slab(const fs::path& d) {
  const auto r = test::run_tool(
      "heart-phantom",
      fmt::format("-q --slab 6x3x2 --spacing 0.5 --fibre 1,0,0 -o {}/slab.vtu", d.string()));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return d / "slab.vtu";
}
int run(const std::string& args, std::string* err = nullptr) {
  const auto r = test::run_tool("heart-activate", args);
  if (err) *err = r.err;
  return r.exit_code;
}
}  // namespace

TEST(HeartActivate, PointOnsetWritesTimesAndSummary) {
  const fs::path d = test::temp_dir();
  const fs::path mesh = slab(d);
  std::ofstream(d / "on.csv") << "x_mm,y_mm,z_mm,t_ms\n0,1.5,1,5\n";
  ASSERT_EQ(run(fmt::format("{} --onsets {}/on.csv --anisotropy 0.5 -o {}/a.vtu --summary {}/s.csv",
                            mesh.string(), d.string(), d.string(), d.string())),
            0);
  const TetMesh m = io::read_tet_mesh(d / "a.vtu");
  const auto& act = m.point_data.at("activation_ms").values;
  const auto& rep = m.point_data.at("repolarisation_ms").values;
  const io::Table s = io::read_csv(d / "s.csv");
  const auto values = s.numbers("value");
  EXPECT_EQ(s.text("quantity")[0], "first_activation_ms");
  EXPECT_NEAR(values[0], 5, 1e-9);
  // The farthest corner, 6 mm along the fibres and 1.8 mm across: sqrt(36 + 3.25 / r) mm at
  // 900 mm/s after the 5 ms onset (source factoring keeps the error at 0.5 mm well under 1%).
  const double last = 5 + std::sqrt(36 + 3.25 / 0.5) / 0.9;
  EXPECT_NEAR(*std::max_element(act.begin(), act.end()), last, 0.01 * (last - 5));
  EXPECT_NEAR(rep[0] - act[0], values[4], 1e-4);  // APD
}

TEST(HeartActivate, Refusals) {
  const fs::path d = test::temp_dir();
  const fs::path mesh = slab(d);
  std::ofstream(d / "on.csv") << "x_mm,y_mm,z_mm,t_ms\n0,1.5,1,0\n";
  std::ofstream(d / "far.csv") << "x_mm,y_mm,z_mm,t_ms\n50,1.5,1,0\n";
  std::ofstream(d / "region.csv") << "region,t_ms\nlv,0\n";
  std::ofstream(d / "bad_region.csv") << "region,t_ms\nseptum,0\n";
  TetMesh nofibre = io::read_tet_mesh(mesh);
  nofibre.cell_data.erase("fibre");
  io::write_tet_mesh(d / "nofibre.vtu", nofibre);
  const std::string out = fmt::format(" -o {}/out.vtu", d.string());
  std::string err;
  const std::string on = " --onsets " + (d / "on.csv").string();
  EXPECT_EQ(run((d / "nofibre.vtu").string() + on + " --anisotropy 0.3" + out, &err), 2);
  EXPECT_NE(err.find("no cell array 'fibre'"), std::string::npos) << err;
  EXPECT_EQ(run(mesh.string() + " --onsets " + (d / "far.csv").string() + out, &err), 2);
  EXPECT_NE(err.find("lies outside the mesh"), std::string::npos) << err;
  EXPECT_EQ(run(mesh.string() + on + " --velocity 0" + out, &err), 2);
  EXPECT_NE(err.find("velocity must be positive"), std::string::npos) << err;
  EXPECT_EQ(run(mesh.string() + on + " --anisotropy 1.5" + out, &err), 2);
  EXPECT_NE(err.find("must be in (0, 1]"), std::string::npos) << err;
  EXPECT_EQ(run(mesh.string() + " --onsets " + (d / "region.csv").string() + out, &err), 2);
  EXPECT_NE(err.find("region onsets need --surfaces"), std::string::npos) << err;
  EXPECT_EQ(run(mesh.string() + " --onsets " + (d / "bad_region.csv").string() + out, &err), 2);
  EXPECT_NE(err.find("'septum' is not 1/lv"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d / "out.vtu"));
}
