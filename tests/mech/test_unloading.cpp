// The unloaded reference (heart/mech/unloading.h): a load map with a known inverse, and the
// Land et al. 2015 ellipsoid inflated to 10 kPa, unloaded and inflated again.
#include <gtest/gtest.h>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/mech/static_problem.h"
#include "heart/mech/unloading.h"
#include "heart/phantom/benchmarks.h"

using namespace heart;
using namespace heart::mech;

namespace {

// One tetrahedron, loaded by a nonlinear map with a known inverse: x = X + c (X - X0)|X - X0|.
struct Tet {
  Points X = (Points(3, 4) << 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1).finished();
  std::vector<Tetrahedron> tets = {{0, 1, 2, 3}};
};

Points radial_load(const Points& X, double c) {
  Points x = X;
  for (Eigen::Index n = 0; n < X.cols(); ++n) x.col(n) += c * X.col(n) * X.col(n).norm();
  return x;
}

}  // namespace

TEST(Unloading, InvertsAKnownMapWithAndWithoutAcceleration) {
  const Tet t;
  const Points target = radial_load(t.X, 0.1);
  for (int memory : {0, 10}) {
    UnloadOptions o;
    o.memory = memory;
    o.tolerance = 1e-12;
    o.max_iterations = 60;
    UnloadReport rep;
    int calls = 0;
    const Points X = unload(
        target, target, t.tets,
        [&](const Points& Y, const Points*) {
          ++calls;
          return radial_load(Y, 0.1);
        },
        o, rep);
    EXPECT_LT((X - t.X).cwiseAbs().maxCoeff(), 1e-11) << "memory " << memory;
    EXPECT_EQ(calls, rep.iterations + 1);
    if (memory > 0) {
      EXPECT_LE(rep.iterations, 8);
    }
  }
}

TEST(Unloading, RefusesADivergentMapAndABadStart) {
  const Tet t;
  // A rigid translation by 4 times the centroid's: the plain iteration's error triples, with
  // alternating sign, every time.
  auto repel = [](const Points& Y, const Points*) {
    const Eigen::Vector3d c = Y.rowwise().mean();
    return Points(Y.colwise() + 3 * c);
  };
  UnloadOptions o;
  o.memory = 0;
  UnloadReport rep;
  try {
    unload(t.X, t.X, t.tets, repel, o, rep);
    ADD_FAILURE() << "converged";
  } catch (const RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find("diverges"), std::string::npos) << e.what();
  }
  Points flat = t.X;
  flat.row(2).setZero();
  EXPECT_THROW(unload(t.X, flat, t.tets, repel, o, rep), InputError);
}

TEST(Unloading, LandEllipsoidInflatedUnloadedAndInflatedAgain) {
  // Problem 2 at resolution 1: inflate to 10 kPa (the apex moves 9 mm), unload the inflated
  // mesh, inflate the reference again: within 0.01 mm of the first inflation, and the
  // reference is the original ellipsoid.
  auto land = phantom::land_ellipsoid(1);
  const StaticProblem p =
      read_static_problem(HEART_SOURCE_DIR "/samples/verification/land2015_p2.yaml");
  const Points original = land.mesh.points;
  const Points inflated = run_static_problem(p, land.mesh, land.surfaces, "land").x;
  land.mesh.points = inflated;
  UnloadOptions o;
  o.tolerance = 1e-3 * units::mm;
  UnloadReport rep;
  const Points X = unload_static_problem(p, land.mesh, land.surfaces, "land", o, rep);
  EXPECT_LE(rep.residuals.back(), o.tolerance);
  EXPECT_LT((X - original).colwise().norm().maxCoeff(), 0.01 * units::mm);
  land.mesh.points = X;
  const Points again = run_static_problem(p, land.mesh, land.surfaces, "land").x;
  EXPECT_LT((again - inflated).colwise().norm().maxCoeff(), 0.01 * units::mm);
}
