// Static problems as data: the YAML schema's refusals, and the coarse Land et al. 2015
// problem 2 as a regression test of the whole static path (mesh, tags, cavity, Newton).
#include <gtest/gtest.h>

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
}

TEST(StaticProblem, RefusalsNameTheKeyAndLine) {
  std::string bad = kP2;
  expect_refused(std::string(kP2) + "extra: 1\n", "unknown key 'extra'");
  expect_refused(std::string(kP2).replace(bad.find("10 kPa"), 6, "10 mL"), "material.C");
  expect_refused(std::string(kP2).replace(bad.find("nodal"), 5, "hexes"), "expected one of");
  expect_refused(std::string(kP2).replace(bad.find("cavity: 1\n"), 10, ""), "needs 'cavity'");
  expect_refused("material: [", "malformed YAML");
}

TEST(StaticProblem, LandProblem2CoarseRegression) {
  // Resolution 1 (1,140 tetrahedra): the endocardial apex at 10 kPa. This is a regression
  // value of this code on a coarse mesh (-25.63 mm), not a verified one: finer meshes and the
  // independent references are in the README.
  const auto land = phantom::land_ellipsoid(1);
  const StaticResult r =
      run_static_problem(parse_static_problem(kP2, "p2.yaml"), land.mesh, land.surfaces, "land");
  const auto z = r.path.numbers("endo_apex_z_mm");
  EXPECT_NEAR(z.back(), -25.63, 0.02);
  EXPECT_NEAR(r.path.numbers("epi_apex_z_mm").back(), -27.99, 0.02);
  EXPECT_NEAR(r.path.numbers("cavity_pressure_kPa").back(), 10, 1e-9);
}

TEST(StaticProblem, LandProblem1CoarseRegression) {
  // The beam at 0.5 mm (480 tetrahedra), follower pressure on its bottom face (LU): the tip's z
  // is 2.905 mm on this mesh (regression); finer meshes approach the codes' 4.0-4.2 mm.
  const auto beam = phantom::land_beam(0.5e-3);
  const char* p1 = R"(material: {law: guccione, C: 2 kPa, bf: 8, bt: 2, bfs: 4}
volume: {treatment: nodal, K: 2 MPa}
fixed: [1]
face: 2
stages:
  - {steps: 10, face_pressure: 0.004 kPa}
probes:
  tip: [10, 0.5, 1]
)";
  const StaticResult r =
      run_static_problem(parse_static_problem(p1, "p1.yaml"), beam.mesh, beam.surfaces, "beam");
  EXPECT_NEAR(r.path.numbers("tip_z_mm").back(), 2.905, 0.002);
  EXPECT_GT(r.lu_factorisations, 0);  // the follower face load is not symmetric
}
