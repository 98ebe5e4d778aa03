// heart-ut and heart-sweep end to end: refusals on study folders with missing, failed or
// inconsistent runs, and a synthetic calibration of the phantom through Makefile.pipeline.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "heart/io/csv.h"
#include "support/test_support.h"

using namespace heart;
namespace fs = std::filesystem;

namespace {

constexpr double kT = 0.93;

// One beat as volumes.csv frames or as a fine curves.csv with its closing sample.
void write_curve(const fs::path& path, int n, bool closing, double depth = 30) {
  io::Table t;
  std::vector<double> ts, lv, rv;
  for (int k = 0; k < n + (closing ? 1 : 0); ++k) {
    const double tk = kT * k / n, p = 2 * M_PI * tk / kT;
    ts.push_back(tk);
    lv.push_back(130 - depth * (1 - std::cos(p)) - 6 * std::sin(2 * p));
    rv.push_back(150 - 0.9 * depth * (1 - std::cos(p)));
  }
  t.add("t_s", ts);
  t.add("V_LV_mL", lv);
  t.add("V_RV_mL", rv);
  io::write_csv(path, t);
}

struct Study {
  fs::path dir, observed;
};

// A sigma-point study of two parameters with fake curves in every run.
Study fake_study() {
  Study s;
  const fs::path root = test::temp_dir();
  s.dir = root / "ut1";
  s.observed = root / "volumes.csv";
  write_curve(s.observed, 30, false);
  const auto r = test::run_tool("heart-ut", "sigma --calibrate active.sigma0,lv.R_p --observed " +
                                                s.observed.string() + " -o " + s.dir.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (int j = 0; j < 5; ++j) {
    const fs::path run = s.dir / fmt::format("runs/{:03d}", j);
    write_curve(run / "curves.csv", 120, true, 28 + j);  // each run a different depth
    std::ofstream(run / "status") << "0\n";
  }
  return s;
}

}  // namespace

TEST(HeartUt, SigmaWritesTheStudyAndTakesThePeriodFromTheData) {
  const Study s = fake_study();
  for (const char* f : {"design.yaml", "base.yaml", "design.csv", "runs/004/params.yaml"})
    EXPECT_TRUE(fs::exists(s.dir / f)) << f;
  EXPECT_FALSE(fs::exists(s.dir / "runs/005"));
  const std::string base = test::read_text(s.dir / "base.yaml");
  EXPECT_NE(base.find("frames: 30"), std::string::npos);
  EXPECT_NE(base.find("period: 0.93 s"), std::string::npos);
}

TEST(HeartUt, UpdateRefusesAFailedRunAndWritesNothing) {
  const Study s = fake_study();
  const fs::path run = s.dir / "runs/003";
  fs::remove(run / "curves.csv");
  std::ofstream(run / "status") << "1\n";
  std::ofstream(run / "log") << "heart-simulate: info: step 1\n"
                             << "heart-simulate: error: element 17 inverted at t = 0.0232 s\n";
  fs::remove(s.dir / "runs/001/curves.csv");
  fs::remove(s.dir / "runs/001/status");
  const auto r =
      test::run_tool("heart-ut", "update " + s.dir.string() + " --observed " + s.observed.string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("2 of 5 runs have no curves"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("runs/003: failed (exit 1): heart-simulate: error: element 17 inverted"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("runs/001: missing"), std::string::npos) << r.err;
  for (const char* f : {"params_new.yaml", "update.yaml", "update.csv", "observations.csv"})
    EXPECT_FALSE(fs::exists(s.dir / f)) << f;
}

TEST(HeartUt, UpdateRefusesBadObservationsAndEditedDesigns) {
  const Study s = fake_study();
  const std::string upd = "update " + s.dir.string() + " --observed " + s.observed.string();
  auto expect = [](const test::RunResult& r, const char* text) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(text), std::string::npos) << r.err;
  };
  expect(test::run_tool("heart-ut", upd + " --observe LV.V_mean"), "unknown observation");
  expect(test::run_tool("heart-ut", upd + " --period 1.2"), "disagrees with the period");
  // The volumes without an RV column, asked for RV observations.
  const fs::path lv_only = s.dir.parent_path() / "lv.csv";
  {
    io::Table t = io::read_csv(s.observed), u;
    u.add("t_s", t.numbers("t_s"));
    u.add("V_LV_mL", t.numbers("V_LV_mL"));
    io::write_csv(lv_only, u);
  }
  expect(test::run_tool("heart-ut", "update " + s.dir.string() + " --observed " + lv_only.string() +
                                        " --observe RV.V_min"),
         "no column V_RV_mL");
  // A design.csv that no longer lists the sigma points of design.yaml.
  std::string csv = test::read_text(s.dir / "design.csv");
  csv.replace(csv.find(",7,"), 3, ",7.5,");
  std::ofstream(s.dir / "design.csv") << csv;
  expect(test::run_tool("heart-ut", upd), "the folder was edited");
  EXPECT_FALSE(fs::exists(s.dir / "params_new.yaml"));
}

TEST(HeartUt, SigmaRefusesUnknownParametersAndRangesOutOfBounds) {
  const fs::path dir = test::temp_dir();
  auto r = test::run_tool("heart-ut",
                          "sigma --calibrate active.sigma,lv.R_p -o " + (dir / "a").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown parameter 'active.sigma'"), std::string::npos) << r.err;
  std::ofstream(dir / "space.yaml") << "parameters:\n  passive.K: {range: [6 MPa, 2000 MPa]}\n";
  r = test::run_tool(
      "heart-ut", "sigma --space " + (dir / "space.yaml").string() + " -o " + (dir / "b").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("leaves the accepted bounds"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "a"));
  EXPECT_FALSE(fs::exists(dir / "b"));
}

TEST(HeartSweep, CollectListsFailedRunsAndAnalyseRanks) {
  const fs::path dir = test::temp_dir() / "sweep";
  auto r = test::run_tool("heart-sweep",
                          "plan --design oat --levels 3 --parameters "
                          "active.sigma0,passive.K -o " +
                              dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (int j = 0; j < 7; ++j) {
    const fs::path run = dir / fmt::format("runs/{:03d}", j);
    if (j == 5) {
      std::ofstream(run / "status") << "1\n";
      std::ofstream(run / "log") << "heart-simulate: error: Newton failed, at t = 0.3 s\n";
      continue;
    }
    // V_min falls with sigma0 (runs 1-3), not with K (runs 4-6).
    write_curve(run / "curves.csv", 120, true, j >= 1 && j <= 3 ? 20 + 5 * j : 30);
    std::ofstream(run / "status") << "0\n";
  }
  r = test::run_tool("heart-sweep", "collect " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::Table obs = io::read_csv(dir / "observations.csv");
  ASSERT_EQ(obs.rows(), 7u);
  EXPECT_EQ(obs.text("status")[5],
            "failed (exit 1): heart-simulate: error: Newton failed; at t = 0.3 s");
  EXPECT_EQ(obs.text("LV_V_min_mL")[5], "");
  r = test::run_tool("heart-sweep", "analyse --no-figures " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::Table sens = io::read_csv(dir / "analysis/sensitivities.csv");
  const auto& param = sens.text("parameter");
  const auto& name = sens.text("observation");
  const auto slope = sens.numbers("dlnZ_dlnX");
  const auto levels = sens.numbers("levels");
  for (std::size_t k = 0; k < sens.rows(); ++k) {
    if (name[k] != "LV.V_min") continue;
    if (param[k] == "active.sigma0") {
      EXPECT_LT(slope[k], -0.1);
    }
    if (param[k] == "passive.K") {
      EXPECT_NEAR(slope[k], 0, 1e-9);
      EXPECT_EQ(levels[k], 2);  // the failed level left out
    }
  }
}
