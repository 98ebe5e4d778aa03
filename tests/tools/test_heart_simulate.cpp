// heart-simulate --static end to end: the beam's load path, and refusals.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <fstream>

#include "heart/io/csv.h"
#include "support/test_support.h"

using namespace heart;
namespace fs = std::filesystem;

namespace {
const char* kBeam = R"(material: {law: guccione, C: 2 kPa, bf: 8, bt: 2, bfs: 4}
volume: {treatment: nodal, K: 2 MPa}
fixed: [1]
face: 2
stages:
  - {steps: 4, face_pressure: 0.001 kPa}
probes:
  tip: [10, 0.5, 1]
)";
}

TEST(HeartSimulate, StaticBeamWritesTheLoadPathAndRefusesBadInput) {
  const fs::path d = test::temp_dir();
  auto r = test::run_tool(
      "heart-phantom",
      fmt::format("-q --land-beam 0.5 -o {0}/b.vtu --surfaces {0}/s.vtp", d.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ofstream(d / "p.yaml") << kBeam;
  const std::string mesh = fmt::format("--mesh {0}/b.vtu --surfaces {0}/s.vtp", d.string());
  r = test::run_tool("heart-simulate", fmt::format("-q --static {0}/p.yaml {1} -o {0}/path.csv "
                                                   "--summary {0}/sum.csv --deformed {0}/def.vtu",
                                                   d.string(), mesh));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::Table t = io::read_csv(d / "path.csv");
  const auto z = t.numbers("tip_z_mm"), p = t.numbers("face_pressure_kPa");
  ASSERT_GE(z.size(), 4u);
  EXPECT_NEAR(p.back(), 0.001, 1e-12);
  for (std::size_t i = 1; i < z.size(); ++i) EXPECT_GT(z[i], z[i - 1]);  // the tip rises
  EXPECT_TRUE(fs::exists(d / "def.vtu"));
  // Refusals: exit 2, no output.
  std::ofstream(d / "bad.yaml") << std::string(kBeam) + "bogus: 1\n";
  r = test::run_tool("heart-simulate",
                     fmt::format("-q --static {0}/bad.yaml {1} -o {0}/bad.csv", d.string(), mesh));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bogus"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "bad.csv"));
  std::ofstream(d / "notag.yaml") << std::string(kBeam).replace(std::string(kBeam).find("face: 2"),
                                                                7, "face: 9");
  r = test::run_tool("heart-simulate", fmt::format("-q --static {0}/notag.yaml {1} -o {0}/bad.csv",
                                                   d.string(), mesh));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("tag 9"), std::string::npos) << r.err;
}
