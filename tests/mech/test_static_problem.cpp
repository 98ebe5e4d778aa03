// Static problems as data: the YAML schema's refusals, and the coarse Land et al. 2015
// problem 2 as a regression test of the whole static path (mesh, tags, cavity, Newton).
#include <gtest/gtest.h>

#include <algorithm>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/mech/static_problem.h"
#include "heart/phantom/benchmarks.h"

using namespace heart;
using namespace heart::mech;

namespace {
const char* kP2 = R"(material: {law: guccione, C: 10 kPa, bf: 1, bt: 1, bfs: 1}
volume: {treatment: nodal, K: 10 MPa}
fixed: [4]
cavity: 1
stages:
  - {steps: 40, cavity_pressure: 10 kPa}
probes:
  endo_apex: [0, 0, -17]
  epi_apex: [0, 0, -20]
)";

void expect_refused(const std::string& yaml, const std::string& words) {
  try {
    parse_static_problem(yaml, "p.yaml");
    ADD_FAILURE() << "accepted: " << yaml;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(StaticProblem, ParsesUnitsAndStages) {
  const StaticProblem p = parse_static_problem(kP2, "p2.yaml");
  EXPECT_DOUBLE_EQ(p.C, 10e3);
  EXPECT_DOUBLE_EQ(p.bulk_modulus, 10e6);
  ASSERT_EQ(p.stages.size(), 1u);
  EXPECT_DOUBLE_EQ(p.stages[0].cavity_pressure, 10e3);
  ASSERT_EQ(p.probes.size(), 2u);
  EXPECT_NEAR(p.probes[1].second.z(), -0.020, 1e-15);
  EXPECT_EQ(p.newton.reuse_iterations, NewtonOptions{}.reuse_iterations);
  const StaticProblem q =
      parse_static_problem(std::string(kP2) + "newton: {reuse_iterations: 30}\n", "p2.yaml");
  EXPECT_EQ(q.newton.reuse_iterations, 30);
  EXPECT_EQ(p.pressure, PressureIterate::mixed);
  EXPECT_DOUBLE_EQ(p.newton.forcing_max, NewtonOptions{}.forcing_max);
  EXPECT_TRUE(p.newton.saddle_point);
  EXPECT_TRUE(p.newton.single_precision_factor);
  EXPECT_FALSE(
      parse_static_problem(std::string(kP2) + "newton: {factor_precision: double}\n", "p2.yaml")
          .newton.single_precision_factor);
  std::string yaml = std::string(kP2) + "newton: {forcing: 0, factorisation: condensed}\n";
  yaml.replace(yaml.find("K: 10 MPa"), 9, "K: 10 MPa, pressure: displacement");
  const StaticProblem d = parse_static_problem(yaml, "p2.yaml");
  EXPECT_EQ(d.pressure, PressureIterate::displacement);
  EXPECT_EQ(d.newton.forcing_max, 0);
  EXPECT_FALSE(d.newton.saddle_point);
}

TEST(StaticProblem, RefusalsNameTheKeyAndLine) {
  std::string bad = kP2;
  expect_refused(std::string(kP2) + "extra: 1\n", "unknown key 'extra'");
  expect_refused(std::string(kP2).replace(bad.find("10 kPa"), 6, "10 mL"), "material.C");
  expect_refused(std::string(kP2).replace(bad.find("nodal"), 5, "hexes"), "expected one of");
  expect_refused(std::string(kP2).replace(bad.find("cavity: 1\n"), 10, ""), "needs 'cavity'");
  expect_refused("material: [", "malformed YAML");
  expect_refused(std::string(kP2) + "element: quadratic\n", "takes 'volume: {treatment: element}'");
  expect_refused(std::string(kP2) + "element: cubic\n", "expected one of");
  expect_refused(std::string(kP2) + "newton: {reuse_iterations: -1}\n", "newton.reuse_iterations");
  expect_refused(std::string(kP2) + "fibres: points\n", "takes 'element: quadratic'");
  expect_refused(std::string(kP2) + "fibres: nodes\n", "expected one of");
  expect_refused(std::string(kP2) + "newton: {forcing: 1}\n", "newton.forcing");
  expect_refused(std::string(kP2) + "newton: {factorisation: lu}\n", "expected one of");
  expect_refused(std::string(kP2) + "newton: {factor_precision: half}\n", "expected one of");
}

TEST(StaticProblem, LandProblem2CoarseRegression) {
  // The benchmark input itself at resolution 1 (1,140 tetrahedra): the apexes at 10 kPa. These
  // are regression values of this code on a coarse mesh, not verified ones: finer meshes and
  // the independent references are in the README.
  const auto land = phantom::land_ellipsoid(1);
  const StaticResult r = run_static_problem(
      read_static_problem(HEART_SOURCE_DIR "/samples/verification/land2015_p2.yaml"), land.mesh,
      land.surfaces, "land");
  EXPECT_NEAR(r.path.numbers("endo_apex_z_mm").back(), -25.634, 0.002);
  EXPECT_NEAR(r.path.numbers("epi_apex_z_mm").back(), -28.012, 0.002);
  EXPECT_NEAR(r.path.numbers("cavity_pressure_kPa").back(), 10, 1e-9);
  // The indefinite tangents' shift search: no factorisation of a tangent CG has shown to be
  // indefinite, and each Newton iteration's search starts from the shift it settled on in the
  // last load step, or from CG's bound (27 factorisations with the single-precision LDL', 25
  // in double, 7 of them shifted; 40 before, the same apexes).
  EXPECT_LE(r.solver.factorisations, 27);
  EXPECT_GT(r.solver.shifted_factorisations, 0);
}

TEST(StaticProblem, MixedPressureForcingAndFactorisationKeepTheSolution) {
  // The mixed pressure in the tangent and the loose CG tolerances far from the solution change
  // the Newton path, not where it ends (resolution 1, the benchmark input); nor does the
  // factorisation (saddle-point LDL' in single or double precision, or condensed Cholesky).
  const auto land = phantom::land_ellipsoid(1);
  StaticProblem p = read_static_problem(HEART_SOURCE_DIR "/samples/verification/land2015_p2.yaml");
  std::vector<double> endo;
  for (PressureIterate pressure : {PressureIterate::mixed, PressureIterate::displacement})
    for (double forcing : {0.1, 0.0})
      for (int factor : {0, 1, 2}) {
        p.pressure = pressure;
        p.newton.forcing_max = forcing;
        p.newton.saddle_point = factor < 2;
        p.newton.single_precision_factor = factor == 0;
        const StaticResult r = run_static_problem(p, land.mesh, land.surfaces, "land");
        endo.push_back(r.path.numbers("endo_apex_z_mm").back());
      }
  for (double z : endo) EXPECT_NEAR(z, endo.back(), 1e-7);
}

TEST(StaticProblem, LandProblem2QuadraticCoarseRegression) {
  // The quadratic-cell input at resolution 1: regression values of this mesh. The finer
  // meshes' convergence to Taylor-Hood is in the README.
  const auto land = phantom::land_ellipsoid(1);
  const StaticResult r = run_static_problem(
      read_static_problem(HEART_SOURCE_DIR "/samples/verification/land2015_p2_quadratic.yaml"),
      land.mesh, land.surfaces, "land");
  const auto endo = r.path.numbers("endo_apex_z_mm"), p = r.path.numbers("cavity_pressure_kPa");
  EXPECT_NEAR(endo.back(), -27.002, 0.002);
  EXPECT_NEAR(r.path.numbers("epi_apex_z_mm").back(), -28.518, 0.002);
  EXPECT_NEAR(p.back(), 10, 1e-9);
  EXPECT_EQ(r.x.cols(), land.mesh.points.cols());  // the vertices only
  const auto at =
      std::find_if(p.begin(), p.end(), [](double v) { return std::abs(v - 2.8) < 1e-9; });
  ASSERT_NE(at, p.end());
  EXPECT_NEAR(endo[at - p.begin()], -21.672, 0.002);
}

TEST(StaticProblem, LandProblem3QuadraticWithPointFibresCoarseRegression) {
  // The quadratic input of problem 3 at resolution 1, the fibre at the quadrature points:
  // regression values of this mesh (the convergence is in the README). A mesh without the
  // array fibre_points is refused by name.
  auto land = phantom::land_ellipsoid(1);
  const StaticProblem p =
      read_static_problem(HEART_SOURCE_DIR "/samples/verification/land2015_p3_quadratic.yaml");
  ASSERT_EQ(p.fibres, FibreSampling::points);
  const StaticResult r = run_static_problem(p, land.mesh, land.surfaces, "land");
  EXPECT_NEAR(r.path.numbers("endo_apex_z_mm").back(), -11.596, 0.002);
  EXPECT_NEAR(r.path.numbers("epi_apex_z_mm").back(), -15.013, 0.002);
  EXPECT_NEAR(r.path.numbers("cavity_volume_mL").back(), 2.0666, 0.0005);  // ejected from 7.412
  land.mesh.cell_data.erase("fibre_points");
  try {
    run_static_problem(p, land.mesh, land.surfaces, "land.vtu");
    ADD_FAILURE() << "a mesh without fibre_points was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fibre_points"), std::string::npos) << e.what();
  }
}

TEST(StaticProblem, LandProblem1CoarseRegression) {
  // The benchmark input on the beam at 0.5 mm (480 tetrahedra), follower pressure on its
  // bottom face (LU): the tip's z is 2.868 mm on this mesh (regression); finer meshes approach
  // the codes' 4.0-4.2 mm.
  const auto beam = phantom::land_beam(0.5e-3);
  const StaticResult r = run_static_problem(
      read_static_problem(HEART_SOURCE_DIR "/samples/verification/land2015_p1.yaml"), beam.mesh,
      beam.surfaces, "beam");
  EXPECT_NEAR(r.path.numbers("tip_z_mm").back(), 2.868, 0.002);
  EXPECT_GT(r.solver.lu_factorisations, 0);  // the follower face load is not symmetric
}

TEST(StaticProblem, BaseHeldInZOnlyWithWeakSpringsSlidesOutAndStaysCentred) {
  // The ellipsoid's base held in z only (free to slide in its plane), with weak springs per
  // unit area on it against the rigid motions left: the base ring widens, so the apex goes
  // further than with the base fixed, and the rigid motions stay out: the apex stays as near
  // the axis as with the base fixed (0.09 mm off it there, from this coarse mesh's asymmetry).
  const auto land = phantom::land_ellipsoid(1);
  std::string yaml = kP2;
  yaml.replace(yaml.find("fixed: [4]\n"), 11,
               "fixed_components: [{tag: 4, components: [z]}]\n"
               "springs: [{tag: 4, stiffness: 0.001 kPa/mm}]\n");
  yaml.replace(yaml.find("steps: 40"), 9, "steps: 20");
  const StaticProblem p = parse_static_problem(yaml, "p.yaml");
  ASSERT_EQ(p.fixed_components.size(), 1u);
  EXPECT_TRUE(p.fixed_components[0].second[2] && !p.fixed_components[0].second[0]);
  ASSERT_EQ(p.springs.size(), 1u);
  EXPECT_DOUBLE_EQ(p.springs[0].stiffness, 1e3);  // Pa/m
  const StaticResult r = run_static_problem(p, land.mesh, land.surfaces, "land");
  EXPECT_LT(r.path.numbers("endo_apex_z_mm").back(), -25.634 - 0.5);  // the fixed base: -25.634
  EXPECT_LT(std::abs(r.path.numbers("endo_apex_x_mm").back()), 0.15);
  EXPECT_LT(std::abs(r.path.numbers("endo_apex_y_mm").back()), 0.15);
  // Refusals.
  std::string bad = yaml;
  expect_refused(bad.replace(bad.find("[z]"), 3, "[w]"), "is not x, y or z");
  bad = yaml;
  expect_refused(bad.replace(bad.find("0.001 kPa/mm"), 12, "1 kPa"), "springs[0].stiffness");
  bad = kP2;
  expect_refused(bad.replace(bad.find("fixed: [4]\n"), 11, ""), "nothing holds the body");
}
