// heart-simulate end to end: the static beam's load path, a beat on the coarse ellipsoid,
// and refusals.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <vector>

#include "heart/io/csv.h"
#include "heart/io/vtk_files.h"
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

// The coarse Land ellipsoid activated from its endocardium: d/a.vtu and d/s.vtp.
void activated_ellipsoid(const fs::path& d) {
  const std::string ds = d.string();
  auto r = test::run_tool("heart-phantom", fmt::format("-q --land-ellipsoid --resolution 1 -o "
                                                       "{0}/e.vtu --surfaces {0}/s.vtp",
                                                       ds));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ofstream(d / "on.csv") << "region,t_ms\nlv,0\n";
  r = test::run_tool("heart-activate", fmt::format("-q {0}/e.vtu --onsets {0}/on.csv --surfaces "
                                                   "{0}/s.vtp --period 0.93 -o {0}/a.vtu",
                                                   ds));
  ASSERT_EQ(r.exit_code, 0) << r.err;
}
}  // namespace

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
  // --initial reads the displacement back: continued at the same load, no iteration is due.
  std::ofstream(d / "again.yaml") << std::string(kBeam).replace(std::string(kBeam).find("steps: 4"),
                                                                8, "steps: 1");
  r = test::run_tool("heart-simulate",
                     fmt::format("-q --static {0}/again.yaml {1} -o {0}/again.csv "
                                 "--initial {0}/def.vtu",
                                 d.string(), mesh));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(io::read_csv(d / "again.csv").numbers("iterations").back(), 0);
  EXPECT_NEAR(io::read_csv(d / "again.csv").numbers("tip_z_mm").back(), z.back(), 1e-9);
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

TEST(HeartSimulate, BeatWritesCurvesAndRefusesBadInput) {
  const fs::path d = test::temp_dir();
  const std::string ds = d.string();
  ASSERT_NO_FATAL_FAILURE(activated_ellipsoid(d));
  test::RunResult r;
  // The defaults round-trip through --print-defaults.
  r = test::run_tool("heart-simulate", fmt::format("--print-defaults {0}/defaults.yaml", ds));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = test::run_tool("heart-simulate",
                     fmt::format("-q --mesh {0}/a.vtu --surfaces {0}/s.vtp --params "
                                 "{0}/defaults.yaml --beats 0 -o {0}/zero.csv",
                                 ds));
  EXPECT_EQ(r.exit_code, 2);  // parsed every key; refused --beats 0
  EXPECT_NE(r.err.find("--beats"), std::string::npos) << r.err;
  std::ofstream(d / "small.yaml") << R"(beat: {frames: 10}
active: {stress_scale: 0.05}
lv: {P_ar0: 6 kPa, P_ve: 1 kPa, R_p: 3000 MPa.m^-3.s, Z_c: 100 MPa.m^-3.s}
valves: {K_iso_C: 0.001 mL/s/kPa, K_iso_R: 0.001 mL/s/kPa, K_at: 20 mL/s/kPa, K_ar: 20 mL/s/kPa}
)";
  const std::string mesh = fmt::format("--mesh {0}/a.vtu --surfaces {0}/s.vtp", ds);
  r = test::run_tool("heart-simulate", fmt::format("-q {1} --params {0}/small.yaml -o "
                                                   "{0}/curves.csv --summary {0}/sum.csv "
                                                   "--series {0}/series.pvd --every 10",
                                                   ds, mesh));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::Table t = io::read_csv(d / "curves.csv");
  // t = 0 and 40 steps, or more where a step whose Newton iteration failed was halved (at
  // this coarse dt, one), to the end of the beat.
  const auto times = t.numbers("t_s");
  const auto steps = static_cast<std::size_t>(test::read_quantities(d / "sum.csv")["steps"]);
  EXPECT_GE(times.size(), 41u);
  EXPECT_EQ(times.size(), steps + 1);
  EXPECT_NEAR(times.back(), 0.93, 1e-9);
  for (const char* c : {"V_LV_mL", "P_LV_kPa", "Par_LV_kPa", "Pat_LV_kPa", "q_LV_mL_s"})
    EXPECT_EQ(t.numbers(c).size(), times.size()) << c;
  EXPECT_EQ(t.text("phase_LV").front(), "iso_contraction");
  EXPECT_TRUE(fs::exists(d / "series.pvd"));
  EXPECT_TRUE(fs::exists(d / "series_00040.vtu"));
  const io::Table sum = io::read_csv(d / "sum.csv");
  EXPECT_FALSE(sum.text("quantity").empty());
  // Refusals: exit 2 and nothing written.
  auto refuse = [&](const std::string& args, const std::string& expected) {
    const auto res = test::run_tool("heart-simulate", args + fmt::format(" -o {0}/bad.csv", ds));
    EXPECT_EQ(res.exit_code, 2) << args << "\n" << res.err;
    EXPECT_NE(res.err.find(expected), std::string::npos) << res.err;
    EXPECT_FALSE(fs::exists(d / "bad.csv"));
  };
  refuse(fmt::format("--mesh {0}/e.vtu --surfaces {0}/s.vtp", ds), "activation_ms");
  std::ofstream(d / "range.yaml") << "active:\n  sigma0: 500 MPa\n";
  refuse(fmt::format("{1} --params {0}/range.yaml", ds, mesh), "active.sigma0");
  std::ofstream(d / "unit.yaml") << "lv:\n  R_p: 3 kPa\n";
  refuse(fmt::format("{1} --params {0}/unit.yaml", ds, mesh), "lv.R_p");
  std::ofstream(d / "kick.yaml") << "atrium: {t_up: 0.95, t_down: 0.99}\n";
  refuse(fmt::format("{1} --params {0}/kick.yaml", ds, mesh), "atrium");
  refuse(fmt::format("{1} --params {0}/nothere.yaml", ds, mesh), "nothere.yaml");
  refuse(fmt::format("--mesh {0}/a.vtu", ds), "--surfaces");
  // A mesh with an inverted cell: refused before anything runs.
  TetMesh bad = io::read_tet_mesh(d / "a.vtu");
  std::swap(bad.tets[7][0], bad.tets[7][1]);
  io::write_tet_mesh(d / "inverted.vtu", bad);
  refuse(fmt::format("--mesh {0}/inverted.vtu --surfaces {0}/s.vtp", ds),
         "inverted and 0 flat tetrahedra of 1140 (the first: cell 7)");
}

TEST(HeartSimulate, UnloadedReferenceStartsTheBeatAtTheImage) {
  // heart-unload on the coarse ellipsoid at the default end-diastolic pressure: the beat from
  // its reference starts at the mesh's cavity volume (the mesh's own start inflates it), the
  // same with heart-simulate --unload; refusals exit 2 (bad input) or 1 (no unloading).
  const fs::path d = test::temp_dir();
  const std::string ds = d.string();
  ASSERT_NO_FATAL_FAILURE(activated_ellipsoid(d));
  // The parameters of the beat test above on this mesh, filled to 2 kPa.
  std::ofstream(d / "p.yaml") << R"(beat: {frames: 10}
active: {stress_scale: 0.05}
lv: {P_ar0: 6 kPa, P_ve: 1 kPa, R_p: 3000 MPa.m^-3.s, Z_c: 100 MPa.m^-3.s, P_at0: 2 kPa}
valves: {K_iso_C: 0.001 mL/s/kPa, K_iso_R: 0.001 mL/s/kPa, K_at: 20 mL/s/kPa, K_ar: 20 mL/s/kPa}
)";
  const std::string mesh = fmt::format("--mesh {0}/a.vtu --surfaces {0}/s.vtp", ds);
  auto r = test::run_tool("heart-unload", fmt::format("-q {1} --params {0}/p.yaml -o {0}/u.vtu "
                                                      "--summary {0}/us.csv",
                                                      ds, mesh));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto rows = [&](const std::string& name) { return test::read_quantities(d / name); };
  auto u = rows("us.csv");
  EXPECT_LE(u["unload_distance_mm"], 1e-3);
  EXPECT_LT(u["unload_reference_V_LV_mL"], u["unload_image_V_LV_mL"]);
  const double V_image = u["unload_image_V_LV_mL"];
  for (const std::string& start :
       {fmt::format("--reference {0}/u.vtu", ds),
        fmt::format("--unload --unload-start {0}/u.vtu", ds), std::string()}) {
    r = test::run_tool("heart-simulate", fmt::format("-q {1} --params {0}/p.yaml {2} -o "
                                                     "{0}/c.csv --summary {0}/b.csv",
                                                     ds, mesh, start));
    ASSERT_EQ(r.exit_code, 0) << start << ": " << r.err;
    auto b = rows("b.csv");
    if (start.empty()) {
      EXPECT_GT(b["EDV_LV_mL"], V_image * 1.02) << "the mesh itself is inflated";
    } else {
      EXPECT_NEAR(b["EDV_LV_mL"], V_image, 1e-3 * V_image) << start;
      EXPECT_LE(b["preload_distance_to_image_mm"], 1e-3) << start;
    }
    if (start.find("--unload") != std::string::npos) {
      EXPECT_EQ(b["unload_iterations"], 0);  // the start is this unloading's answer
    }
  }
  auto refuse = [&](const char* tool, const std::string& args, int code,
                    const std::string& expected) {
    const auto res = test::run_tool(tool, args + fmt::format(" -o {0}/bad.vtu", ds));
    EXPECT_EQ(res.exit_code, code) << args << "\n" << res.err;
    EXPECT_NE(res.err.find(expected), std::string::npos) << res.err;
    EXPECT_FALSE(fs::exists(d / "bad.vtu"));
  };
  // A reference of another mesh, pressures out of range, a bad tolerance, and a preload no
  // shape of this material holds.
  test::run_tool("heart-phantom", fmt::format("-q --land-ellipsoid --resolution 2 -o {0}/e2.vtu "
                                              "--surfaces {0}/s2.vtp",
                                              ds));
  refuse("heart-simulate", fmt::format("{1} --reference {0}/e2.vtu", ds, mesh), 2,
         "the mesh's points and cells");
  std::ofstream(d / "high.yaml") << "lv: {P_at0: 12 kPa}\n";
  refuse("heart-unload", fmt::format("{1} --params {0}/high.yaml", ds, mesh), 2, "lv.P_at0");
  refuse("heart-unload", fmt::format("{1} --tolerance 0", ds, mesh), 2, "--tolerance");
  std::ofstream(d / "soft.yaml") << "passive: {c1: 0.01 kPa, c2: 0}\nlv: {P_at0: 9 kPa}\n";
  refuse("heart-unload", fmt::format("{1} --params {0}/soft.yaml --max-iterations 3", ds, mesh), 1,
         "unloading");
}

TEST(HeartSimulate, AnElementInvertedDuringTheBeatStopsItWithTheTimeAndTheCell) {
  // A brutal contraction (the paper's stress scale, sigma0 = 100 MPa reached in a
  // millisecond, no viscosity) turns elements inside out within the beat (at the first step,
  // or later where Newton's path gets further): exit 1, a message with the time, the step,
  // the inverted cell and the residual history, no output.
  const fs::path d = test::temp_dir();
  const std::string ds = d.string();
  ASSERT_NO_FATAL_FAILURE(activated_ellipsoid(d));
  test::RunResult r;
  std::ofstream(d / "brutal.yaml") << R"(beat: {frames: 10, steps_per_frame: 4}
active: {stress_scale: 1, sigma0: 100 MPa, k0: 0 MPa, E_s: 1000 MPa, mu: 0 MPa.s, k_ATP: 1000 1/s}
passive: {viscosity: 0 kPa.s}
lv: {P_ar0: 6 kPa, P_ve: 1 kPa, R_p: 3000 MPa.m^-3.s, Z_c: 100 MPa.m^-3.s}
valves: {K_iso_C: 0.001 mL/s/kPa, K_iso_R: 0.001 mL/s/kPa, K_at: 20 mL/s/kPa, K_ar: 20 mL/s/kPa}
)";
  r = test::run_tool("heart-simulate",
                     fmt::format("-q --mesh {0}/a.vtu --surfaces {0}/s.vtp --params "
                                 "{0}/brutal.yaml -o {0}/curves.csv --summary {0}/sum.csv",
                                 ds));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  // The full step's failure first (a step that fails is halved three times before the beat
  // stops), then the last halving's.
  EXPECT_TRUE(std::regex_search(
      r.err, std::regex(R"(the beat stopped at t = \d\.\d{4} s \(step \d+, 23\.250 ms\): .*)"
                        R"(; halved to 2\.906 ms, from t = \d\.\d{4} s: )")))
      << r.err;
  for (const char* part : {"inverted an element (first cell", "residual (mL) per iteration:"})
    EXPECT_NE(r.err.find(part), std::string::npos) << part << "\n" << r.err;
  EXPECT_FALSE(fs::exists(d / "curves.csv"));
  EXPECT_FALSE(fs::exists(d / "sum.csv"));
}

namespace {

// The sample patient's pipeline on a phantom image (heart-phantom's arguments) at about 20k
// tetrahedra, one default beat, into folder d: mesh, fibres, activation, beat, observations.
void run_sample_beat(const fs::path& d, const std::string& phantom_args) {
  const std::string ds = d.string();
  auto run = [](const char* tool, const std::string& args) {
    const auto r = test::run_tool(tool, args);
    ASSERT_EQ(r.exit_code, 0) << tool << ": " << r.err;
  };
  run("heart-phantom", fmt::format("-q -o {0}/labels.mha {1}", ds, phantom_args));
  run("heart-mesh", fmt::format("-q {0}/labels.mha --target-cells 20000 -o {0}/mesh.vtu "
                                "--surfaces {0}/s.vtp --rings {0}/rings.vtp",
                                ds));
  run("heart-fibres", fmt::format("-q {0}/mesh.vtu --surfaces {0}/s.vtp -o {0}/f.vtu", ds));
  std::ofstream(d / "on.csv") << "region,t_ms\nlv,0\nrv,0\n";
  run("heart-activate", fmt::format("-q {0}/f.vtu --onsets {0}/on.csv --surfaces {0}/s.vtp "
                                    "--anisotropy 0.3 --period 0.93 -o {0}/a.vtu",
                                    ds));
  run("heart-simulate", fmt::format("-q --mesh {0}/a.vtu --surfaces {0}/s.vtp -o {0}/c.csv "
                                    "--summary {0}/b.csv",
                                    ds));
  run("heart-observe",
      fmt::format("-q {0}/c.csv --period 0.93 --resample-frames 30 -o {0}/o.csv", ds));
}

std::map<std::string, double> summary_of(const fs::path& d) {
  return test::read_quantities(d / "b.csv");
}

// DESIGN.md's physiology of a default beat (folder d of run_sample_beat), with the floors of
// the RV pressure and the LV power and the stroke volumes' mismatch as arguments.
void expect_physiological(const fs::path& d, double rv_kpa_min, double power_min,
                          double sv_mismatch) {
  std::map<std::string, double> q = summary_of(d);
  EXPECT_GT(q["EF_LV"], 0.50);
  EXPECT_LT(q["EF_LV"], 0.65);
  EXPECT_GT(q["peak_P_LV_kPa"], 14);
  EXPECT_LT(q["peak_P_LV_kPa"], 18);
  EXPECT_GT(q["peak_P_RV_kPa"], rv_kpa_min);
  EXPECT_LT(q["peak_P_RV_kPa"], 5);
  const double sv_lv = q["EDV_LV_mL"] - q["ESV_LV_mL"], sv_rv = q["EDV_RV_mL"] - q["ESV_RV_mL"];
  EXPECT_LT(std::abs(sv_lv - sv_rv), sv_mismatch * sv_lv);
  EXPECT_GT(q["power_LV_W"], power_min);
  EXPECT_LT(q["power_LV_W"], 2);
  EXPECT_LT(std::abs(q["volume_return_LV"]), 0.03);
  EXPECT_LT(std::abs(q["volume_return_RV"]), 0.03);
  for (const char* v : {"LV", "RV"}) {
    EXPECT_GT(q[fmt::format("ejection_time_{}_s", v)], 0.25) << v;
    EXPECT_LT(q[fmt::format("ejection_time_{}_s", v)], 0.35) << v;
  }
  const io::Table o = io::read_csv(d / "o.csv");
  EXPECT_GT(o.numbers("LV_q_max_mL_s")[0], 300);
  EXPECT_LT(o.numbers("LV_q_max_mL_s")[0], 700);
}

}  // namespace

TEST(HeartSimulate, PhantomBeatIsPhysiological) {
  // The sample patient's pipeline on the phantom at about 20k tetrahedra, one default beat:
  // DESIGN.md's physiology, all four phases in order in both ventricles, an ejection of
  // 250-350 ms at a peak flow of 300-700 mL/s at 30 frames. Measured (BDF2, LV Z_c 5): LV EF
  // 55.8%, peak 17.02 kPa, ejection 259 ms, 683 mL/s; RV EF 48.7%, 4.45 kPa, ejection 260 ms.
  const fs::path d = test::temp_dir();
  run_sample_beat(d, "");
  if (HasFatalFailure()) return;
  expect_physiological(d, 3, 1, 0.1);
  const io::Table c = io::read_csv(d / "c.csv");
  for (const char* col : {"phase_LV", "phase_RV"}) {
    std::vector<std::string> seq;
    for (const auto& p : c.text(col))
      if (seq.empty() || seq.back() != p) seq.push_back(p);
    // The inflow valve closes when the contraction starts: at the end of the beat, or with the
    // next beat's first step (the LV of the default beat).
    std::vector<std::string> expected = {"iso_contraction", "ejection", "iso_relaxation", "filling",
                                         "iso_contraction"};
    if (seq.size() == 4) expected.pop_back();
    EXPECT_EQ(seq, expected) << col;
  }
}

TEST(HeartSimulate, SegmentationLikeAnatomyBeats) {
  // The whole chain on what a real label map looks like (issue 22): open base with touching
  // mitral and aortic openings, a 2.5 mm RV free wall at 1.5 mm voxels. Measured (default
  // parameters, tuned on the phantom; BDF2, the mesh's nodes off its chords): LV EF 54.1%,
  // 16.23 kPa, ejection 257 ms, 612 mL/s; RV EF 46.5%, 3.99 kPa, ejection 271 ms; stroke
  // volumes 69.0 and 72.3 mL; LV power 1.07 W: DESIGN.md's bounds, none widened (the
  // backward Euler beat at the old defaults needed three widened).
  const fs::path d = test::temp_dir();
  run_sample_beat(d, "--segmentation --voxel 1.5");
  if (HasFatalFailure()) return;
  expect_physiological(d, 3.0, 1.0, 0.10);
}

TEST(HeartSimulate, ArosticaStep0BOnTheToolkitsMeshSnapsOnTime) {
  // The Arostica 2025 monoventricle on the Gmsh mesh that
  // samples/verification/arostica_ellipsoid.geo makes at 5 mm (the benchmark toolkit's recipe,
  // the mesh the cohort ran on): step 0B's filling to 0.16 s, then the snap into a twist at
  // 0.24-0.25 s that the structured meshes' faceted springs delayed (docs/arostica.md).
  // CardioMechanics' published run: p0_ux 0.819 mm at 0.16 s; p0 (4.34, 0.50, -13.60) mm at
  // 0.25 s. Ours (verified on this mesh, 1 ms steps): 0.8246; (7.130, 0.100, -12.933).
  const fs::path d = test::temp_dir();
  const std::string ds = d.string(), src = HEART_SOURCE_DIR;
  const std::string gmsh = fmt::format(
      "gmsh -3 -setnumber h 5 -format msh41 {}/samples/verification/arostica_ellipsoid.geo -o "
      "{}/lv.msh > {}/gmsh.log 2>&1",
      src, ds, ds);
  ASSERT_EQ(std::system(gmsh.c_str()), 0)
      << "gmsh (scripts/install-deps.sh installs it): " << test::read_text(d / "gmsh.log");
  auto r = test::run_tool("heart-phantom", fmt::format("-q --arostica-ellipsoid --gmsh {0}/lv.msh "
                                                       "-o {0}/lv.vtu --surfaces {0}/s.vtp",
                                                       ds));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string yaml = test::read_text(src + "/samples/verification/arostica_step_0B.yaml");
  yaml.replace(yaml.find("duration: 1 s"), 13, "duration: 0.25 s");
  std::ofstream(d / "0B.yaml") << yaml;
  r = test::run_tool("heart-simulate", fmt::format("-q --dynamic {0}/0B.yaml --mesh {0}/lv.vtu "
                                                   "--surfaces {0}/s.vtp -o {0}/0B.csv",
                                                   ds));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::Table t = io::read_csv(d / "0B.csv");
  const auto time = t.numbers("time"), ux = t.numbers("p0_ux"), uy = t.numbers("p0_uy"),
             uz = t.numbers("p0_uz");
  ASSERT_EQ(time.size(), 26u);
  EXPECT_NEAR(time[16], 0.16, 1e-9);
  EXPECT_NEAR(ux[16], 0.819, 0.02 * 0.819);  // CardioMechanics, within 2%
  EXPECT_NEAR(ux[16], 0.8246, 1e-3);
  EXPECT_LT(uz[25], -11);  // twisted the cohort's way, on time
  EXPECT_NEAR(ux[25], 7.130, 0.05);
  EXPECT_NEAR(uy[25], 0.100, 0.01);
  EXPECT_NEAR(uz[25], -12.933, 0.05);
}
