// Dynamic problems as data and the Arostica et al. 2025 elastodynamics benchmark: its
// prescribed waveforms against accurate integrations, the problem files' refusals, and a coarse
// step 0A and a stretch of step 1 as regression tests of the whole dynamic path.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/mech/bestel_waveform.h"
#include "heart/mech/dynamic_problem.h"
#include "heart/phantom/benchmarks.h"

using namespace heart;
using namespace heart::mech;

namespace {

BestelActivation benchmark_activation() {
  BestelActivation a;
  a.s = {0.16, 0.484, 0.005, 5, -30};
  a.sigma0 = 150e3;
  return a;
}

BestelPressure benchmark_pressure() {
  BestelPressure p;
  p.s = {0.17, 0.484, 0.005, 5, -30};
  p.alpha_pre = 5, p.alpha_mid = 1, p.sigma_pre = 7e3, p.sigma_mid = 16e3;
  return p;
}

std::string sample(const std::string& name) {
  std::ifstream in(std::string(HEART_SOURCE_DIR) + "/samples/verification/" + name);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A sample problem with its duration, step and output interval replaced.
std::string shortened(std::string yaml, const std::string& duration, const std::string& step) {
  yaml.replace(yaml.find("duration: 1 s"), 13, "duration: " + duration);
  yaml.replace(yaml.find("step: 1 ms"), 10, "step: " + step);
  return yaml;
}

void expect_refused(const std::string& yaml, const std::string& words) {
  try {
    parse_static_problem(yaml, "p.yaml");
    ADD_FAILURE() << "accepted: " << yaml;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

const phantom::TaggedMesh& coarse_ventricle() {
  static const phantom::TaggedMesh m = phantom::arostica_ellipsoid(1);
  return m;
}

double column(const io::Table& t, const std::string& name, std::size_t row) {
  return t.numbers(name).at(row);
}

}  // namespace

TEST(BestelWaveform, ActiveTensionHasTheClosedFormOnItsPlateau) {
  // Between the switches a = a_max: tau(t) = sigma0 + (tau(t0) - sigma0) exp(-a_max (t - t0));
  // before activation a < 0 and tau stays 0.
  const Waveform tau(benchmark_activation(), 1.0);
  EXPECT_EQ(tau.at(0.1), 0.0);
  const double t0 = 0.25, t1 = 0.45;
  const double expected = 150e3 + (tau.at(t0) - 150e3) * std::exp(-5 * (t1 - t0));
  EXPECT_NEAR(tau.at(t1), expected, 1e-6 * 150e3);
  // After t_dias, a = a_min: the decay rate 30/s.
  EXPECT_NEAR(tau.at(0.7), tau.at(0.6) * std::exp(-30 * 0.1), 1e-6 * tau.at(0.6));
}

TEST(BestelWaveform, TableAgreesWithAFinerIntegration) {
  // The pressure's ODE integrated independently by RK4 at a quarter of the table's step: the
  // tabulated waveform agrees to 1e-4 Pa (1e-8 of its peak) over the whole beat.
  const BestelPressure p = benchmark_pressure();
  const Waveform table(p, 1.0);
  auto rhs = [&](double t, double y) {
    const double g = 0.5 * (1 - std::tanh((t - p.s.t_dias) / p.s.gamma));
    const double b = p.s.rate(t) + p.alpha_pre * g + p.alpha_mid;
    return -std::abs(b) * y + p.sigma_mid * std::max(b, 0.0) + p.sigma_pre * g;
  };
  const double h = Waveform::kTableStep / 4;
  double y = 0, worst = 0;
  for (long i = 0; i < std::lround(1.0 / h); ++i) {
    const double t = i * h;
    const double k1 = rhs(t, y), k2 = rhs(t + h / 2, y + h / 2 * k1);
    const double k3 = rhs(t + h / 2, y + h / 2 * k2), k4 = rhs(t + h, y + h * k3);
    y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    if ((i + 1) % 400 == 0) worst = std::max(worst, std::abs(y - table.at(t + h)));
  }
  EXPECT_LT(worst, 1e-4);  // Pa
  // The benchmark's pressure peaks at about 15 kPa in mid-systole.
  EXPECT_GT(table.peak(), 14e3);
  EXPECT_LT(table.peak(), 17e3);
}

TEST(DynamicProblem, ParsesTheBenchmarkSamples) {
  const StaticProblem p = parse_static_problem(sample("arostica_step_1.yaml"), "step_1.yaml");
  ASSERT_TRUE(p.dynamics);
  EXPECT_EQ(p.law, "holzapfel_ogden");
  EXPECT_DOUBLE_EQ(p.holzapfel_ogden.af, 18472);
  EXPECT_DOUBLE_EQ(p.holzapfel_ogden.k, 100);
  EXPECT_EQ(p.volumetric, VolumetricForm::log);
  ASSERT_EQ(p.springs.size(), 2u);
  EXPECT_DOUBLE_EQ(p.springs[0].stiffness, 1e8);  // Pa/m
  EXPECT_DOUBLE_EQ(p.springs[0].damping, 5e3);    // Pa s/m
  EXPECT_TRUE(p.springs[0].normal);
  EXPECT_FALSE(p.springs[1].normal);
  EXPECT_DOUBLE_EQ(p.dynamics->step, 1e-3);
  EXPECT_DOUBLE_EQ(p.dynamics->density, 1000);
  EXPECT_DOUBLE_EQ(p.dynamics->viscosity, 100);
  EXPECT_EQ(p.dynamics->order, 2);
  ASSERT_TRUE(p.dynamics->active_tension && p.dynamics->face_pressure);
  EXPECT_DOUBLE_EQ(p.dynamics->active_tension->sigma0, 150e3);
  EXPECT_DOUBLE_EQ(p.dynamics->face_pressure->alpha_pre, 5);
  EXPECT_TRUE(p.face_symmetric_tangent);
  EXPECT_FALSE(parse_static_problem(sample("arostica_step_0A.yaml"), "0A").dynamics->face_pressure);
  EXPECT_FALSE(
      parse_static_problem(sample("arostica_step_0B.yaml"), "0B").dynamics->active_tension);
}

TEST(DynamicProblem, RefusesWhatItCannotRun) {
  const std::string s1 = sample("arostica_step_1.yaml");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string y = s1;
    y.replace(y.find(from), from.size(), to);
    return y;
  };
  expect_refused(s1 + "stages:\n  - {steps: 1}\n", "not both");
  expect_refused(with("output_interval: 10 ms", "output_interval: 2.5 ms"), "whole number");
  expect_refused(with("face: 1\n", ""), "needs 'face'");
  expect_refused(with("step: 1 ms", "step: 1 kPa"), "dynamics.step");
  expect_refused(with("t_sys: 0.16 s", "t_sys: 0.6 s"), "t_dias must come after t_sys");
  expect_refused(with("energy: st91", "energy: neo"), "volume.energy");
  expect_refused(with("direction: normal", "direction: up"), "springs[0].direction");
  expect_refused(with("b: 8.023,", "b: 0,"), "material.b");
  expect_refused(s1 + "element: quadratic\n", "");
  // Spring damping means nothing to a static problem.
  expect_refused(R"(material: {law: mooney_rivlin, c1: 1 kPa, c2: 0}
volume: {treatment: nodal, K: 1 MPa}
springs: [{tag: 3, stiffness: 1 kPa/mm, damping: 1 Pa*s/m}]
stages: [{steps: 1}]
)",
                 "dynamics");
}

TEST(DynamicProblem, NeedsTheSheetAndProbesInsideTheMesh) {
  const phantom::TaggedMesh& m = coarse_ventricle();
  TetMesh no_sheet = m.mesh;
  no_sheet.cell_data.erase("sheet");
  const StaticProblem p =
      parse_static_problem(shortened(sample("arostica_step_0A.yaml"), "10 ms", "5 ms"), "0A");
  EXPECT_THROW(run_dynamic_problem(p, no_sheet, m.surfaces, "lv.vtu"), InputError);
  StaticProblem far = p;
  far.probes[0].second = Eigen::Vector3d(0.2, 0, 0);
  EXPECT_THROW(run_dynamic_problem(far, m.mesh, m.surfaces, "lv.vtu"), InputError);
}

TEST(DynamicProblem, CoarseStep0AShortensTheVentricle) {
  // Step 0A on the coarsest mesh (3,312 cells, about the benchmark's own mesh size) to the
  // plateau of contraction, at 2 ms: at rest until the active stress rises at t_sys = 0.16 s,
  // then the base moves towards the apex (ux < 0 at p0) by about what the cohort's codes give
  // (CardioMechanics, 89,679 dofs: -27.9 mm at 0.3 s; this mesh -26.04 mm, time-converged to
  // 0.01% at 2, 1 and 0.5 ms: docs/arostica.md), and stays what it was when it was verified.
  const phantom::TaggedMesh& m = coarse_ventricle();
  const StaticProblem p =
      parse_static_problem(shortened(sample("arostica_step_0A.yaml"), "0.3 s", "2 ms"), "0A");
  const DynamicResult r = run_dynamic_problem(p, m.mesh, m.surfaces, "lv.vtu");
  ASSERT_EQ(r.series.rows(), 31u);
  for (std::size_t k = 0; k <= 15; ++k)
    EXPECT_LT(std::abs(column(r.series, "p0_ux", k)), 1e-9) << "row " << k;
  const double ux = column(r.series, "p0_ux", 30), uz = column(r.series, "p0_uz", 30);
  EXPECT_NEAR(ux, -26.045, 0.03);
  EXPECT_NEAR(uz, 2.650, 0.01);  // the twist, as every code of the cohort has it
  RecordProperty("p0_ux_mm", std::to_string(ux));
  std::printf("step 0A, coarse, t = 0.3 s: p0 = (%.6f, %.6f, %.6f) mm\n", ux,
              column(r.series, "p0_uy", 30), uz);
}

TEST(DynamicProblem, CoarseStep1FillsThenContracts) {
  // The first 0.25 s of step 1 at the benchmark's 1 ms: the cavity pressure inflates the
  // ventricle (the base moves away from the apex, p0's ux > 0: CardioMechanics 0.81 mm at
  // 0.15 s, this mesh 0.797 mm; plain P1 on it 0.753 mm as FEniCS gives on the same mesh,
  // docs/arostica.md), then the contraction reverses it.
  const phantom::TaggedMesh& m = coarse_ventricle();
  const StaticProblem p =
      parse_static_problem(shortened(sample("arostica_step_1.yaml"), "0.25 s", "1 ms"), "1");
  const DynamicResult r = run_dynamic_problem(p, m.mesh, m.surfaces, "lv.vtu");
  ASSERT_EQ(r.series.rows(), 26u);
  const double filled = column(r.series, "p0_ux", 15), contracted = column(r.series, "p0_ux", 25);
  EXPECT_NEAR(filled, 0.7969, 0.002);
  EXPECT_NEAR(contracted, -24.243, 0.03);
  std::printf("step 1, coarse: p0_ux %.6f mm at 0.15 s, %.6f mm at 0.25 s\n", filled, contracted);
  // Newton converges in a few iterations per step despite the symmetrised face tangent.
  EXPECT_LT(r.solver.iterations, 6 * r.steps);
}

TEST(DynamicProblem, PlainP1MatchesAnIndependentCodeOnTheSameMesh) {
  // The filling of step 1 to t = 0.16 s with plain P1 cells and backward Euler at 1 ms, which
  // legacy FEniCS (its own assembly, consistent mass, the Robin terms as surface integrals)
  // solves on the same 3,312-cell mesh and fibres to p0 = (0.7536, 0.0066, -0.0126) mm and
  // p1_ux = 0.4478 mm (docs/arostica.md): the same discrete problem, so the same numbers
  // but for the lumped mass.
  const phantom::TaggedMesh& m = coarse_ventricle();
  std::string y = shortened(sample("arostica_step_1.yaml"), "0.16 s", "1 ms");
  y.replace(y.find("treatment: nodal"), 16, "treatment: element");
  y.replace(y.find("scheme: bdf2"), 12, "scheme: backward_euler");
  const DynamicResult r =
      run_dynamic_problem(parse_static_problem(y, "1"), m.mesh, m.surfaces, "lv.vtu");
  ASSERT_EQ(r.series.rows(), 17u);
  EXPECT_NEAR(column(r.series, "p0_ux", 16), 0.7536, 0.0015);
  EXPECT_NEAR(column(r.series, "p0_uy", 16), 0.0066, 0.001);
  EXPECT_NEAR(column(r.series, "p0_uz", 16), -0.0126, 0.001);
  EXPECT_NEAR(column(r.series, "p1_ux", 16), 0.4478, 0.001);
}
