// The solid's energy, forces and tangent against finite differences, for both volume
// treatments, with the active stress and cavity and face pressures.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <memory>
#include <random>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/mech/mechanics.h"
#include "heart/mech/quadratic_solid.h"
#include "heart/mech/solid.h"
#include "heart/mesh/quadratic_mesh.h"
#include "heart/mesh/surface_repair.h"
#include "heart/mesh/tet_mesh_ops.h"
#include "heart/phantom/benchmarks.h"

using namespace heart;
using namespace heart::mech;

namespace {

Points perturbed(const Points& X, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  Points x = X;
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] += u(rng);
  // A mild global stretch too.
  x.row(0) *= 1.05;
  return x;
}

std::vector<Eigen::Matrix3d> frames(const TetMesh& m) {
  std::vector<Eigen::Matrix3d> f(m.tets.size());
  for (std::size_t c = 0; c < f.size(); ++c)
    f[c] = Eigen::AngleAxisd(0.3 + 0.01 * c, Eigen::Vector3d(1, 1, 0).normalized())
               .toRotationMatrix()
               .transpose();
  return f;
}

Eigen::MatrixXd dense(const BlockMatrix& K) {
  return Eigen::MatrixXd(K.matrix());
}

void check(Mechanics& problem, const Points& x, double lambda) {
  BlockMatrix& K = problem.matrix();
  problem.solid().reset_linearisation();  // d2Pi/dx2 at x itself
  Eigen::VectorXd R;
  ASSERT_TRUE(std::isfinite(problem.evaluate(x, lambda, &R, true))) << "an element inverts";
  const Eigen::MatrixXd A = dense(K);
  const double h = 1e-9;  // m
  double force_err = 0, force_scale = 0, tangent_err = 0, tangent_scale = A.norm();
  for (Eigen::Index d = 0; d < x.size(); ++d) {
    const int f = K.free_index(static_cast<int>(d));
    if (f < 0) continue;
    Points xp = x, xm = x;
    xp.data()[d] += h;
    xm.data()[d] -= h;
    Eigen::VectorXd Rp, Rm;
    const double Ep = problem.evaluate(xp, lambda, &Rp, false);
    const double Em = problem.evaluate(xm, lambda, &Rm, false);
    ASSERT_TRUE(std::isfinite(Ep) && std::isfinite(Em)) << "an element inverts";
    if (problem.conservative()) {
      force_err = std::max(force_err, std::abs((Ep - Em) / (2 * h) - R[d]));
      force_scale = std::max(force_scale, std::abs(R[d]));
    }
    const Eigen::VectorXd col = K.restrict((Rp - Rm) / (2 * h));
    tangent_err = std::max(tangent_err, (col - A.col(f)).cwiseAbs().maxCoeff());
  }
  if (problem.conservative()) {
    EXPECT_LT(force_err, 1e-5 * force_scale);
  }
  if (problem.symmetric()) {
    EXPECT_LT((A - A.transpose()).norm(), 1e-10 * tangent_scale);
  }
  EXPECT_LT(tangent_err, 1e-5 * A.cwiseAbs().maxCoeff());
}

// Linearised at x0 and evaluated at x1, the mixed pressure's tangent differs from d2Pi/dx2
// only through the linearised volume's error, O(|x1 - x0|^2); linearised at x1 itself, it is
// d2Pi/dx2. exact: the same solid with PressureIterate::displacement. amplitude: of the random
// start and step, m.
void expect_second_order_linearisation(const SolidBody& mixed, const SolidBody& exact,
                                       const Constraints& constraints, double amplitude) {
  Mechanics pm(mixed, constraints, {}, {}), pe(exact, constraints, {}, {});
  const Points x0 = perturbed(mixed.reference(), amplitude, 3);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  const Points d = Points::NullaryExpr(3, mixed.nodes(), [&]() { return u(rng); });
  auto gap = [&](double t, bool relinearise) {
    const Points x1 = x0 + t * d;
    pm.evaluate(x0, 1, nullptr, true);
    if (relinearise) pm.evaluate(x1, 1, nullptr, true);
    pm.evaluate(x1, 1, nullptr, true);
    pe.evaluate(x1, 1, nullptr, true);
    const Eigen::MatrixXd A = dense(pm.matrix()), B = dense(pe.matrix());
    return (A - B).norm() / B.norm();
  };
  const double g1 = gap(1, false), g2 = gap(0.5, false);
  EXPECT_GT(g1, 1e-8);
  EXPECT_NEAR(g1 / g2, 4, 0.5);
  EXPECT_LT(gap(1, true), 1e-13);
}

struct Fixture {
  phantom::TaggedMesh land = phantom::land_ellipsoid(1);
  Constraints constraints;
  Fixture() {
    constraints.fixed.assign(3 * land.mesh.points.cols(), 0);
    // Hold three nodes of the base so that the tangent is regular.
    for (int d = 0; d < 9; ++d) constraints.fixed[d] = 1;
  }
};

// A dynamic step to test forces and tangents in: lumped mass, a perturbed start and velocity,
// dt 2 ms.
Inertia test_step(const TetMesh& m) {
  Inertia in;
  in.mass = lumped_mass(m, 1000);
  in.x_n = perturbed(m.points, 1e-4, 5);
  in.v_n = Points::Constant(3, m.points.cols(), 1e-3);
  in.dt = 2e-3;
  return in;
}

}  // namespace

TEST(Solid, ForcesAndTangentMatchFiniteDifferences) {
  for (VolumeTreatment v : {VolumeTreatment::nodal, VolumeTreatment::element}) {
    Fixture fx;
    const auto& m = fx.land.mesh;
    const Solid solid(m, std::make_shared<Guccione>(2e3, 8, 2, 4), frames(m), {v, 2e5});
    Mechanics problem(solid, fx.constraints, {}, {});
    check(problem, perturbed(m.points, 2e-4, 3), 1.0);
  }
}

TEST(Solid, MixedPressureTangentIsLinearisedToSecondOrder) {
  for (VolumeTreatment v : {VolumeTreatment::nodal, VolumeTreatment::element}) {
    Fixture fx;
    const auto& m = fx.land.mesh;
    const auto law = std::make_shared<Guccione>(2e3, 8, 2, 4);
    const Solid mixed(m, law, frames(m), {v, 2e5, 0, PressureIterate::mixed});
    const Solid exact(m, law, frames(m), {v, 2e5, 0, PressureIterate::displacement});
    expect_second_order_linearisation(mixed, exact, fx.constraints, 2e-5);
  }
}

TEST(Solid, ActiveStressMooneyRivlinAndSprings) {
  Fixture fx;
  const auto& m = fx.land.mesh;
  Solid solid(m, std::make_shared<MooneyRivlin>(3e3, 1e3), frames(m),
              {VolumeTreatment::nodal, 1e6});
  solid.set_active_tension(std::vector<double>(m.tets.size(), 60e3));
  fx.constraints.springs.nodes = {20, 30, 40};
  fx.constraints.springs.stiffness = {10, 20, 30};
  Mechanics problem(solid, fx.constraints, {}, {});
  check(problem, perturbed(m.points, 2e-4, 5), 1.0);
}

TEST(Solid, CavityAndFacePressureTangents) {
  Fixture fx;
  const auto& m = fx.land.mesh;
  const Solid solid(m, std::make_shared<Guccione>(10e3, 1, 1, 1), frames(m),
                    {VolumeTreatment::nodal, 1e6});
  std::vector<Triangle> endo, epi;
  const auto& tag = fx.land.surfaces.cell_data.at("tag").values;
  const auto& id = fx.land.surfaces.point_data.at("mesh_point_id").values;
  for (std::size_t f = 0; f < fx.land.surfaces.triangles.size(); ++f) {
    Triangle t;
    for (int k = 0; k < 3; ++k) t[k] = static_cast<int>(id[fx.land.surfaces.triangles[f][k]]);
    if (tag[f] == 1) endo.push_back(t);
    if (tag[f] == 3) epi.push_back(t);
  }
  // The endocardium as a cavity (conservative, symmetric), the epicardium as an open face.
  CavityLoad cavity{repair_surface(m.points, endo, 0, "endo").cavity, {0, 5e3}};
  {
    Mechanics problem(solid, fx.constraints, {cavity}, {});
    check(problem, perturbed(m.points, 2e-4, 7), 0.7);
  }
  {
    Mechanics problem(solid, fx.constraints, {}, {FaceLoad{epi, {0, 3e3}, {}}});
    EXPECT_FALSE(problem.symmetric());
    check(problem, perturbed(m.points, 2e-4, 9), 0.7);
  }
}

namespace {

// sigma = s0 tanh(5 e): a stand-in for the BCS step with a nonlinear stress and its slope.
class TanhFibre final : public FibreStress {
 public:
  void stress(int cell, double e, double& sigma, double& dsigma) const override {
    const double s0 = 30e3 * (1 + 0.01 * (cell % 7)), t = std::tanh(5 * e);
    sigma = s0 * t;
    dsigma = 5 * s0 * (1 - t * t);
  }
};

std::vector<Triangle> tagged(const phantom::TaggedMesh& land, int wanted) {
  std::vector<Triangle> out;
  const auto& tag = land.surfaces.cell_data.at("tag").values;
  const auto& id = land.surfaces.point_data.at("mesh_point_id").values;
  for (std::size_t f = 0; f < land.surfaces.triangles.size(); ++f) {
    Triangle t;
    for (int k = 0; k < 3; ++k) t[k] = static_cast<int>(id[land.surfaces.triangles[f][k]]);
    if (tag[f] == wanted) out.push_back(t);
  }
  return out;
}

}  // namespace

TEST(Solid, FibreStressViscosityAndContactTangents) {
  Fixture fx;
  const auto& m = fx.land.mesh;
  Solid solid(m, std::make_shared<MooneyRivlin>(3e3, 1e3), frames(m),
              {VolumeTreatment::nodal, 1e6});
  solid.set_viscosity(200, 5e-3, perturbed(m.points, 1e-4, 11));
  // Contact: every tenth node may move 0.05 mm outward (radially) at most; the perturbation
  // pushes some of them through.
  for (int n = 0; n < m.points.cols(); n += 10) {
    Eigen::Vector3d r = m.points.col(n);
    r.z() = 0;
    if (r.norm() == 0) continue;
    fx.constraints.contact.nodes.push_back(n);
    fx.constraints.contact.normals.push_back(r.normalized());
    fx.constraints.contact.gap.push_back(5e-5);
    fx.constraints.contact.stiffness.push_back(50);
  }
  {
    Mechanics problem(solid, fx.constraints, {}, {});
    EXPECT_TRUE(problem.conservative());
    check(problem, perturbed(m.points, 2e-4, 13), 1.0);
  }
  const TanhFibre law;
  solid.set_fibre_stress(&law);
  Mechanics problem(solid, fx.constraints, {}, {});
  EXPECT_FALSE(problem.conservative());
  EXPECT_TRUE(problem.symmetric());
  check(problem, perturbed(m.points, 2e-4, 13), 1.0);
}

TEST(Solid, LowRankTermsAreSolvedExactly) {
  // (K + sum w u u') dx = b through solve_tangent (Woodbury on the Cholesky factor, and the
  // CG path on the reused factor after the tangent changes) against a dense solve, with the
  // cavity volume gradients as u and weights from soft to very stiff.
  Fixture fx;
  const auto& m = fx.land.mesh;
  for (std::size_t d = 0; d < fx.constraints.fixed.size(); ++d) fx.constraints.fixed[d] = 0;
  for (const auto& t : tagged(fx.land, 4))
    for (int a : t)
      for (int i = 0; i < 3; ++i) fx.constraints.fixed[3 * a + i] = 1;
  const Solid solid(m, std::make_shared<Guccione>(10e3, 1, 1, 1), frames(m),
                    {VolumeTreatment::nodal, 1e6});
  const Cavity endo = repair_surface(m.points, tagged(fx.land, 1), 0, "endo").cavity;
  Mechanics problem(solid, fx.constraints, {CavityLoad{endo, {2e3, 2e3}}}, {});
  StaticSolver solver(problem, {});
  const Points x = perturbed(m.points, 1e-4, 7);
  const BlockMatrix& K = problem.matrix();
  const Eigen::VectorXd G = K.restrict(cavity_volume_gradient(endo, x));
  Eigen::VectorXd u2 = G;
  for (Eigen::Index i = 0; i < u2.size(); ++i) u2[i] *= std::cos(0.1 * i);
  for (double w : {1e8, 1e13}) {
    for (double shift : {0.0, 1e-3}) {
      // The second pass sees a slightly different tangent: the factor is reused through CG.
      Points y = x;
      y.row(2) *= 1 + shift;
      problem.evaluate(y, 1.0, nullptr, true);
      const std::vector<LowRankTerm> terms = {{G, w}, {u2, 0.5 * w}};
      Eigen::MatrixXd A = Eigen::MatrixXd(K.matrix());
      for (const auto& t : terms) A += t.w * t.u * t.u.transpose();
      const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(K.free_dofs(), -1, 1);
      NewtonReport report;
      const Eigen::VectorXd dx = solver.solve_tangent(b, terms, report);
      const Eigen::VectorXd exact = A.ldlt().solve(b);
      EXPECT_LT((dx - exact).norm(), 1e-6 * exact.norm()) << "w " << w << " shift " << shift;
      EXPECT_LT((A * dx - b).norm(), 1e-6 * b.norm());
    }
  }
}

TEST(Solid, StoredEnergyAndViscousDissipationSplitTheEnergy) {
  // The energy balance's terms: with no viscosity and no active tension, the stored energy is
  // the solid's energy; with viscosity, the energy adds the viscous potential, half the
  // step's dissipation eta/dt |E - E_n|^2.
  Fixture fx;
  const auto& m = fx.land.mesh;
  Solid solid(m, std::make_shared<MooneyRivlin>(3e3, 1e3), frames(m),
              {VolumeTreatment::nodal, 1e6, 0.01});
  const Points x = perturbed(m.points, 2e-4, 13);
  const double E = solid.evaluate(x, nullptr, nullptr);
  EXPECT_NEAR(solid.stored_energy(x), E, 1e-12 * E);
  EXPECT_EQ(solid.viscous_dissipation(x), 0.0);
  solid.set_viscosity(200, 5e-3, perturbed(m.points, 1e-4, 11));
  const double D = solid.viscous_dissipation(x);
  EXPECT_GT(D, 0);
  EXPECT_NEAR(solid.evaluate(x, nullptr, nullptr), E + D / 2, 1e-12 * (E + D));
  EXPECT_NEAR(solid.stored_energy(x), E, 1e-12 * E);
}

TEST(Solid, SpringAndDashpotTangentsInADynamicStep) {
  // Robin conditions (springs and dashpots) on every fifth node, with the backward Euler
  // inertia: the forces and tangent against finite differences of the step's potential.
  Fixture fx;
  const auto& m = fx.land.mesh;
  const Solid solid(m, std::make_shared<MooneyRivlin>(3e3, 1e3), frames(m),
                    {VolumeTreatment::nodal, 1e6});
  for (int n = 0; n < m.points.cols(); n += 5) {
    fx.constraints.springs.nodes.push_back(n);
    fx.constraints.springs.stiffness.push_back(20.0 + n);
    fx.constraints.springs.damping.push_back(0.5 + 0.01 * n);
  }
  Mechanics problem(solid, fx.constraints, {}, {});
  const Inertia in = test_step(m);
  problem.set_inertia(&in);
  check(problem, perturbed(m.points, 2e-4, 13), 1.0);
  // The dashpots' share of the residual: c/dt (x - x_n) on their nodes.
  const Points x = perturbed(m.points, 2e-4, 13);
  Eigen::VectorXd with, without;
  problem.evaluate(x, 1.0, &with, false);
  fx.constraints.springs.damping.clear();
  Mechanics plain(solid, fx.constraints, {}, {});
  plain.set_inertia(&in);
  plain.evaluate(x, 1.0, &without, false);
  const int n = 10;  // a node with a dashpot (every fifth)
  const double c = 0.5 + 0.01 * n;
  EXPECT_LT(((with - without).segment<3>(3 * n) - c / in.dt * (x.col(n) - in.x_n.col(n))).norm(),
            1e-9 * c / in.dt * (x.col(n) - in.x_n.col(n)).norm());
}

TEST(Solid, HolzapfelOgdenWithTheSimoTaylorPenalty) {
  // The benchmark's law and penalty in both volume treatments: forces and tangent against
  // finite differences of the energy.
  HolzapfelOgdenParameters ho;
  ho.a = 59, ho.b = 8.023, ho.af = 18472, ho.bf = 16.026, ho.as = 2481, ho.bs = 11.12, ho.afs = 216,
  ho.bfs = 11.436, ho.k = 100;
  for (VolumeTreatment v : {VolumeTreatment::nodal, VolumeTreatment::element}) {
    Fixture fx;
    const auto& m = fx.land.mesh;
    const Solid solid(m, std::make_shared<HolzapfelOgden>(ho), frames(m),
                      {v, 1e6, 0, PressureIterate::displacement, VolumetricForm::log});
    Mechanics problem(solid, fx.constraints, {}, {});
    check(problem, perturbed(m.points, 2e-4, 3), 1.0);
  }
}

TEST(Solid, NormalSpringsAndDashpotsInADynamicStep) {
  // The benchmark's normal Robin condition on the epicardium, k (u.N)(w.N) dA integrated over
  // each triangle: forces and tangent against finite differences in a dynamic step, and a
  // translation u of the whole mesh costs exactly k/2 sum_t A_t (u.N_t)^2 (nothing along the
  // triangles), which a node's mean normal does not give.
  Fixture fx;
  const auto& m = fx.land.mesh;
  const Solid solid(m, std::make_shared<MooneyRivlin>(3e3, 1e3), frames(m),
                    {VolumeTreatment::nodal, 1e6});
  const double k = 1e8, c = 5e3;
  fx.constraints.normal_springs.push_back(normal_springs(m.points, tagged(fx.land, 3), k, c));
  Mechanics problem(solid, fx.constraints, {}, {});
  const Inertia in = test_step(m);
  problem.set_inertia(&in);
  check(problem, perturbed(m.points, 2e-4, 13), 1.0);
  const NormalSprings& ns = fx.constraints.normal_springs[0];
  const Eigen::Vector3d u(1e-4, -2e-4, 3e-4);
  double expected = 0;
  for (std::size_t t = 0; t < ns.triangles.size(); ++t)
    expected += 0.5 * k * ns.area[t] * std::pow(u.dot(ns.normal[t][0]), 2);
  Points x = m.points;
  x.colwise() += u;
  EXPECT_NEAR(problem.boundary_energy(x), expected, 1e-12 * expected);
  // A triangle's nodes moved within its plane: no energy.
  Constraints one = fx.constraints;
  one.normal_springs = {normal_springs(m.points, {ns.triangles[0]}, k, c)};
  const Mechanics single(solid, one, {}, {});
  x = m.points;
  for (int a : ns.triangles[0]) x.col(a) += 1e-4 * ns.normal[0][0].unitOrthogonal();
  EXPECT_NEAR(single.boundary_energy(x), 0, 1e-22);
  x.col(ns.triangles[0][0]) += 1e-4 * ns.normal[0][0];
  EXPECT_NEAR(single.boundary_energy(x), 0.5 * k * ns.area[0] / 12 * 2 * 1e-8, 1e-20);
}

TEST(Solid, NodalNormalSpringsLetASurfaceOfRevolutionTurn) {
  // The benchmark ellipsoid's epicardium turned about its long axis (x): the flat facets'
  // normals hold it (the faceted surface is not one of revolution), the vertices' mean
  // normals much less (docs/arostica.md: 12 against 0.29 N m/rad); and the nodal variant's
  // forces and tangent are exact derivatives too.
  const phantom::TaggedMesh lv = phantom::arostica_ellipsoid(1);
  const auto& m = lv.mesh;
  const Solid solid(m, std::make_shared<MooneyRivlin>(3e3, 1e3), frames(m),
                    {VolumeTreatment::nodal, 1e6});
  const auto epi = outward(m, tagged(lv, 3));
  Constraints facet, nodal;
  facet.fixed.assign(3 * m.points.cols(), 0);
  for (int d = 0; d < 9; ++d) facet.fixed[d] = 1;
  nodal = facet;
  facet.normal_springs = {normal_springs(m.points, epi, 1e8, 0)};
  nodal.normal_springs = {normal_springs(m.points, epi, 1e8, 5e3, SpringNormal::nodal)};
  const Mechanics a(solid, facet, {}, {}), b(solid, nodal, {}, {});
  Points x = m.points;
  const double phi = 1e-3;
  for (int n = 0; n < x.cols(); ++n)
    x.col(n) += phi * Eigen::Vector3d::UnitX().cross(m.points.col(n));
  const double held = a.boundary_energy(x), free = b.boundary_energy(x);
  EXPECT_NEAR(2 * held / (phi * phi), 12.0, 0.1);
  EXPECT_LT(free, 0.03 * held);
  Mechanics c(solid, nodal, {}, {});
  const Inertia in = test_step(m);
  c.set_inertia(&in);
  check(c, perturbed(m.points, 2e-4, 13), 1.0);
}

TEST(Solid, SymmetricFaceTangentIsTheFullOnesSymmetricPart) {
  // An open face under follower pressure: the residual is the same, the tangent the
  // symmetric part of the full one, and the problem counts as symmetric.
  Fixture fx;
  const auto& m = fx.land.mesh;
  const Solid solid(m, std::make_shared<Guccione>(10e3, 1, 1, 1), frames(m),
                    {VolumeTreatment::element, 1e6});
  const std::vector<Triangle> epi = tagged(fx.land, 3);
  FaceLoad full{epi, {0, 3e3}, {}}, sym = full;
  sym.symmetric_tangent = true;
  Mechanics a(solid, fx.constraints, {}, {full}), b(solid, fx.constraints, {}, {sym});
  EXPECT_FALSE(a.symmetric());
  EXPECT_TRUE(b.symmetric());
  const Points x = perturbed(m.points, 2e-5, 9);
  Eigen::VectorXd Ra, Rb;
  solid.reset_linearisation();
  a.evaluate(x, 0.7, &Ra, true);
  solid.reset_linearisation();
  b.evaluate(x, 0.7, &Rb, true);
  EXPECT_LT((Ra - Rb).norm(), 1e-14 * Ra.norm());
  const Eigen::MatrixXd A = dense(a.matrix()), B = dense(b.matrix());
  // The skew part is the face load's alone, small against the solid's tangent.
  const double skew = (A - A.transpose()).norm();
  EXPECT_GT(skew, 1e-6 * A.norm());
  EXPECT_LT(skew, 1e-2 * A.norm());
  EXPECT_LT((B - 0.5 * (A + A.transpose())).norm(), 1e-12 * A.norm());
  EXPECT_LT((B - B.transpose()).norm(), 1e-12 * A.norm());
  std::printf("face load: |K - K'| = %.3g N/m against |K| = %.3g N/m\n", skew, A.norm());
}

// The quadratic tetrahedron (P2 with a mean dilatation per cell).
namespace {

struct QuadraticFixture {
  TetMesh linear = phantom::slab({2e-3, 1e-3, 1e-3}, 0.5e-3, {1, 0, 0});
  QuadraticMesh mesh = quadratic_mesh(linear);
  Constraints constraints;
  QuadraticFixture() {
    constraints.fixed.assign(3 * mesh.points.cols(), 0);
    for (int d = 0; d < 9; ++d) constraints.fixed[d] = 1;
  }
  // The slab's boundary without its top face z = max: a cavity with one opening.
  Cavity open_box() const {
    std::vector<Triangle> faces;
    const double top = linear.points.row(2).maxCoeff();
    for (const auto& f : boundary_faces(linear)) {
      bool on_top = true;
      for (int a : f.tri) on_top = on_top && linear.points(2, a) > top - 1e-12;
      if (!on_top) faces.push_back(f.tri);
    }
    return quadratic_cavity(repair_surface(linear.points, faces, 0, "box").cavity, mesh);
  }
};

std::vector<Eigen::Matrix3d> frames(std::size_t n) {
  std::vector<Eigen::Matrix3d> f(n);
  for (std::size_t c = 0; c < n; ++c)
    f[c] = Eigen::AngleAxisd(0.3 + 0.01 * c, Eigen::Vector3d(1, 1, 0).normalized())
               .toRotationMatrix()
               .transpose();
  return f;
}

}  // namespace

TEST(QuadraticSolid, MixedPressureTangentIsLinearisedToSecondOrder) {
  QuadraticFixture fx;
  const std::size_t nc = fx.mesh.cells.size();
  const auto law = std::make_shared<Guccione>(2e3, 8, 2, 4);
  const QuadraticSolid mixed(fx.mesh, law, frames(nc), 2e5, PressureIterate::mixed);
  const QuadraticSolid exact(fx.mesh, law, frames(nc), 2e5, PressureIterate::displacement);
  expect_second_order_linearisation(mixed, exact, fx.constraints, 1e-5);
}

TEST(QuadraticSolid, ForcesAndTangentMatchFiniteDifferences) {
  QuadraticFixture fx;
  const std::size_t nc = fx.mesh.cells.size();
  QuadraticSolid solid(fx.mesh, std::make_shared<Guccione>(2e3, 8, 2, 4), frames(nc), 2e5);
  solid.set_active_tension(std::vector<double>(nc, 3e3));
  {
    Mechanics problem(solid, fx.constraints, {}, {});
    check(problem, perturbed(fx.mesh.points, 4e-5, 3), 1.0);
  }
  // With a pressure on the quadratic cavity (its volume's Hessian, rings included).
  {
    Mechanics problem(solid, fx.constraints, {CavityLoad{fx.open_box(), {0, 4e3}}}, {});
    EXPECT_TRUE(problem.conservative());
    check(problem, perturbed(fx.mesh.points, 4e-5, 5), 0.8);
  }
  // A follower pressure on the same faces taken as an open face (not symmetric).
  const Cavity box = fx.open_box();
  Mechanics problem(solid, fx.constraints, {}, {FaceLoad{box.triangles, {0, 3e3}, box.edge_nodes}});
  EXPECT_FALSE(problem.symmetric());
  check(problem, perturbed(fx.mesh.points, 4e-5, 7), 0.8);
}

TEST(QuadraticSolid, FibresAtTheQuadraturePoints) {
  QuadraticFixture fx;
  const std::size_t nc = fx.mesh.cells.size();
  const auto law = std::make_shared<Guccione>(2e3, 8, 2, 4);
  const std::vector<Eigen::Matrix3d> per_cell = frames(nc);
  // One frame per point, each point's own: the forces and tangent still match the energy.
  std::vector<Eigen::Matrix3d> per_point = frames(4 * nc);
  {
    QuadraticSolid solid(fx.mesh, law, per_point, 2e5);
    solid.set_active_tension(std::vector<double>(nc, 3e3));
    Mechanics problem(solid, fx.constraints, {}, {});
    check(problem, perturbed(fx.mesh.points, 4e-5, 3), 1.0);
  }
  // The cell's frame repeated at its 4 points is the per-cell element, to round-off.
  for (std::size_t k = 0; k < 4 * nc; ++k) per_point[k] = per_cell[k / 4];
  QuadraticSolid by_cell(fx.mesh, law, per_cell, 2e5), by_point(fx.mesh, law, per_point, 2e5);
  by_cell.set_active_tension(std::vector<double>(nc, 3e3));
  by_point.set_active_tension(std::vector<double>(nc, 3e3));
  const Points x = perturbed(fx.mesh.points, 4e-5, 9);
  Eigen::VectorXd f1 = Eigen::VectorXd::Zero(3 * x.cols()), f2 = f1;
  const double e1 = by_cell.evaluate(x, &f1, nullptr), e2 = by_point.evaluate(x, &f2, nullptr);
  EXPECT_NEAR(e1, e2, 1e-12 * std::abs(e1));
  EXPECT_LT((f1 - f2).norm(), 1e-12 * f1.norm());
  // A point frame differing from its cell's changes the result (the points are used).
  per_point[1] = per_cell[5];
  QuadraticSolid changed(fx.mesh, law, per_point, 2e5);
  changed.set_active_tension(std::vector<double>(nc, 3e3));
  Eigen::VectorXd f3 = Eigen::VectorXd::Zero(3 * x.cols());
  changed.evaluate(x, &f3, nullptr);
  EXPECT_GT((f3 - f1).norm(), 1e-6 * f1.norm());
  // Neither one per cell nor one per point.
  EXPECT_THROW(QuadraticSolid bad(fx.mesh, law, frames(2 * nc), 2e5), InputError);
}

TEST(QuadraticSolid, HomogeneousDeformationMatchesTheLinearElement) {
  // A homogeneous F is exact on both elements, and the mean dilatation is then J itself: the
  // energies agree with plain P1's.
  QuadraticFixture fx;
  Eigen::Matrix3d F;
  F << 1.1, 0.05, 0.02, -0.03, 0.95, 0.04, 0.01, 0.02, 1.02;
  const auto law = std::make_shared<MooneyRivlin>(3e3, 1e3);
  const QuadraticSolid quadratic(fx.mesh, law, {}, 1e5);
  const Solid linear(fx.linear, law, {}, {VolumeTreatment::element, 1e5});
  const double Eq = quadratic.evaluate(F * fx.mesh.points, nullptr, nullptr);
  const double El = linear.evaluate(F * fx.linear.points, nullptr, nullptr);
  EXPECT_NEAR(Eq, El, 1e-12 * std::abs(El));
  // The reference state is stress free: no force anywhere.
  Eigen::VectorXd f = Eigen::VectorXd::Zero(3 * fx.mesh.points.cols());
  quadratic.evaluate(fx.mesh.points, &f, nullptr);
  EXPECT_LT(f.norm(), 1e-15);
}

TEST(QuadraticSolid, ReportsTheInvertedCell) {
  QuadraticFixture fx;
  const QuadraticSolid solid(fx.mesh, std::make_shared<MooneyRivlin>(3e3, 1e3), {}, 1e5);
  Points x = fx.mesh.points;
  const int edge = fx.mesh.cells[5][4];  // push an edge node of cell 5 far through its cell
  x.col(edge) += 3 * (fx.mesh.points.col(fx.mesh.cells[5][2]) - x.col(edge));
  EXPECT_FALSE(std::isfinite(solid.evaluate(x, nullptr, nullptr)));
  EXPECT_GE(solid.inverted_cell(), 0);
}
