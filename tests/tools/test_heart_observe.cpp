// heart-observe end to end on analytic curves.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "heart/io/csv.h"
#include "support/test_support.h"

using namespace heart;
namespace fs = std::filesystem;

namespace {
constexpr double kPi = 3.14159265358979323846;

// V = 100 - 30 cos(2 pi (t - shift) / T) mL at n samples over [0, T) (plus t = T if closed).
fs::path write_curve(int n, double shift, bool closed = false, const char* column = "V_LV_mL") {
  const fs::path p = test::temp_dir() / "curve.csv";
  io::Table t;
  std::vector<double> ts, vs;
  for (int k = 0; k < n + (closed ? 1 : 0); ++k) {
    ts.push_back(1.0 * k / n);
    vs.push_back(100 - 30 * std::cos(2 * kPi * (ts.back() - shift)));
  }
  t.add("t_s", ts);
  t.add(column, vs);
  io::write_csv(p, t);
  return p;
}

io::Table observe(const std::string& args, int expect_exit = 0) {
  const fs::path out = test::temp_dir() / "obs.csv";
  const auto r = test::run_tool("heart-observe", args + " -o " + out.string());
  EXPECT_EQ(r.exit_code, expect_exit) << r.err;
  if (expect_exit != 0) {
    EXPECT_FALSE(fs::exists(out));
    return io::Table();
  }
  return io::read_csv(out);
}
}  // namespace

TEST(HeartObserve, KnownObservationsOfASinusoid) {
  const io::Table o = observe(write_curve(20, 0).string() + " --smooth-harmonics 2");
  EXPECT_NEAR(o.numbers("LV_V_min_mL")[0], 70, 1e-6);
  EXPECT_NEAR(o.numbers("LV_q_max_mL_s")[0], 60 * kPi, 1e-5);
  EXPECT_NEAR(o.numbers("LV_q_min_mL_s")[0], -60 * kPi, 1e-5);
  EXPECT_NEAR(o.numbers("LV_EDV_mL")[0], 130, 1e-6);
  EXPECT_NEAR(o.numbers("LV_EF_pct")[0], 100 * 60.0 / 130, 1e-6);
  EXPECT_FALSE(o.has("RV_V_min_mL"));
}

TEST(HeartObserve, ResampledFineCurveMatchesFrames) {
  // A closed fine curve (t = 0 .. T) sampled at 20 frames equals the 20-frame curve.
  const io::Table fine =
      observe(write_curve(2000, 0, true).string() + " --period 1 --resample-frames 20");
  const io::Table frames = observe(write_curve(20, 0).string());
  for (const char* c : {"LV_V_min_mL", "LV_q_max_mL_s", "LV_q_min_mL_s"})
    EXPECT_NEAR(fine.numbers(c)[0], frames.numbers(c)[0], 1e-3 * std::abs(frames.numbers(c)[0]))
        << c;
}

TEST(HeartObserve, TimeShiftAndRelativeErrorsAgainstAReference) {
  const fs::path ref = test::temp_dir() / "ref.csv";
  fs::copy_file(write_curve(30, 0.1), ref);
  const io::Table o = observe(write_curve(30, 0).string() + " --reference " + ref.string());
  EXPECT_NEAR(o.numbers("time_shift_s")[0], 0.1, 2e-3);
  EXPECT_NEAR(o.numbers("LV_V_min_rel_err_pct")[0], 0, 1e-6);
}

TEST(HeartObserve, BadInput) {
  observe(write_curve(20, 0, false, "V_XX_mL").string(), 2);  // no V_LV_mL / V_RV_mL
  observe(write_curve(20, 0).string() + " --non-periodic --smooth-harmonics 3", 2);
  observe("/nonexistent.csv", 2);
  const fs::path p = test::temp_dir() / "no_t.csv";
  std::ofstream(p) << "time,V_LV_mL\n0,1\n1,2\n2,3\n";
  const auto r =
      test::run_tool("heart-observe", p.string() + " -o " + (p.parent_path() / "o.csv").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no column 't_s'"), std::string::npos) << r.err;
}
