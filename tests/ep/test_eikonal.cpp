#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/ep/eikonal.h"
#include "heart/phantom/benchmarks.h"

using namespace heart;
using units::mm;

namespace {

// Exact point-source time for v sqrt(grad T' D grad T) = 1: sqrt(d' D^-1 d) / v.
double exact(const Eigen::Vector3d& d, const Eigen::Vector3d& f, double r, double v) {
  const Eigen::Matrix3d ff = f * f.transpose();
  const Eigen::Matrix3d M = ff + (Eigen::Matrix3d::Identity() - ff) / r;
  return std::sqrt(d.dot(M * d)) / v;
}

struct Case {
  double spacing, r;
  Eigen::Vector3d fibre;
};

// Max relative error of a point source at the slab's centre (20 x 7 x 3 mm).
double point_source_error(const Case& c) {
  const TetMesh m = phantom::slab(Eigen::Vector3d(20, 7, 3) * mm, c.spacing * mm, c.fibre);
  const std::vector<Eigen::Vector3d> fibres(m.tets.size(), c.fibre.normalized());
  const EikonalMedium medium{0.9, c.r};
  const EikonalSolver solver(m, fibres, medium);
  const Eigen::Vector3d src = Eigen::Vector3d(10, 3.5, 1.5) * mm;
  const auto T = solver.solve(solver.point_onset(src, 0));
  double err = 0;
  for (Eigen::Index i = 0; i < m.points.cols(); ++i) {
    const double e = exact(m.points.col(i) - src, c.fibre.normalized(), c.r, 0.9);
    if (e > 0) err = std::max(err, std::abs(T[i] - e) / e);
  }
  return err;
}

const Eigen::Vector3d kOblique = (Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, -2, 1).normalized()) *
                                  Eigen::Vector3d(1, 1, 1).normalized());

}  // namespace

TEST(Eikonal, PlaneWaveIsExactWithThePrescribedInflowFace) {
  // Boundary condition: every node of the inflow face x = 0 takes the exact (linear) time of a
  // plane wave whose characteristics run along +x, so that they all start on that face. With
  // oblique fibres and r = 0.3 the wave front is not normal to x: grad T = M e_x / (v sqrt(e_x'
  // M e_x)) with M = D^-1 makes D grad T parallel to e_x and v^2 grad T' D grad T = 1.
  const TetMesh m = phantom::slab(Eigen::Vector3d(6, 3, 2) * mm, 0.5 * mm, kOblique);
  const Eigen::Vector3d f = kOblique.normalized();
  const std::vector<Eigen::Vector3d> fibres(m.tets.size(), f);
  const double r = 0.3, v = 0.9;
  const Eigen::Matrix3d M =
      f * f.transpose() + (Eigen::Matrix3d::Identity() - f * f.transpose()) / r;
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d grad = M * ex / (v * std::sqrt(ex.dot(M * ex)));
  EikonalSeeds inflow;
  for (Eigen::Index i = 0; i < m.points.cols(); ++i)
    if (m.points(0, i) < 1e-12) inflow.add_node(static_cast<int>(i), grad.dot(m.points.col(i)));
  const EikonalSolver solver(m, fibres, {v, r});
  const auto T = solver.solve(inflow);
  double worst = 0;
  for (Eigen::Index i = 0; i < m.points.cols(); ++i)
    worst = std::max(worst, std::abs(T[i] - grad.dot(m.points.col(i))));
  EXPECT_LT(worst, 1e-9 * grad.dot(Eigen::Vector3d(6, 3, 2) * mm));
}

TEST(Eikonal, PointSourceConvergesUnderRefinement) {
  // Max relative error over the 20 x 7 x 3 mm slab, source at its centre, exact values within
  // 2 mm. The issue asks under 2% at 0.25 mm; with source factoring it is 0.08% (r = 1), 0.35%
  // (r = 0.2 along x) and 0.09% (r = 0.2 oblique), and falls faster than first order.
  for (const Case& c :
       {Case{0.25, 1.0, {1, 0, 0}}, Case{0.25, 0.2, {1, 0, 0}}, Case{0.25, 0.2, kOblique}}) {
    const double fine = point_source_error(c);
    const double coarse = point_source_error({2 * c.spacing, c.r, c.fibre});
    EXPECT_LT(fine, 0.5 * coarse) << "no convergence: " << coarse << " -> " << fine;
    EXPECT_LT(fine, 0.005) << "r " << c.r << " fibre " << c.fibre.transpose();
  }
}

TEST(Eikonal, TwoFrontsGiveTheMinimum) {
  // The exact answer is min(t_a + |x - a| / v, t_b + |x - b| / v). Away from where the fronts
  // meet (more than two cells' travel time apart) the two-front run is as accurate as each
  // front alone. Where they meet, the kink of the minimum is interpolated, so the discrete
  // solution comes out a little early (never later than either single front), by an error that
  // falls under refinement.
  auto run = [](double h) {
    const TetMesh m = phantom::slab(Eigen::Vector3d(10, 4, 2) * mm, h * mm, {1, 0, 0});
    const double v = 0.9, tb = 0.002;
    const EikonalSolver solver(m, {}, {v, 1.0});
    const Eigen::Vector3d a = Eigen::Vector3d(2, 2, 1) * mm, b = Eigen::Vector3d(8, 2, 1) * mm;
    auto pa = solver.point_onset(a, 0), pb = solver.point_onset(b, tb);
    const auto Ta = solver.solve(pa), Tb = solver.solve(pb);
    pa.append(pb);
    const auto T = solver.solve(pa);
    double err = 0, far = 0, single = 0;
    for (Eigen::Index i = 0; i < m.points.cols(); ++i) {
      EXPECT_LE(T[i], std::min(Ta[i], Tb[i]) + 1e-12) << i;
      const double ea = (m.points.col(i) - a).norm() / v;
      const double eb = tb + (m.points.col(i) - b).norm() / v, e = std::min(ea, eb);
      const double rel = std::abs(T[i] - e) / e;
      err = std::max(err, rel);
      if (std::abs(ea - eb) > 2 * h * mm / v) far = std::max(far, rel);
      if (ea > 0) single = std::max(single, std::abs(Ta[i] - ea) / ea);
      if (eb > tb) single = std::max(single, std::abs(Tb[i] - eb) / (eb - tb));
    }
    EXPECT_LE(far, single + 1e-9) << "h " << h;
    return err;
  };
  const double coarse = run(0.5), fine = run(0.25);
  EXPECT_LT(fine, 0.8 * coarse);
  EXPECT_LT(fine, 0.01);
}

TEST(Eikonal, IndependentOfNodeNumbering) {
  TetMesh m = phantom::slab(Eigen::Vector3d(6, 4, 2) * mm, 0.5 * mm, kOblique);
  const std::vector<Eigen::Vector3d> fibres(m.tets.size(), kOblique.normalized());
  const Eigen::Vector3d src = Eigen::Vector3d(1.1, 2.3, 0.7) * mm;
  const EikonalSolver s1(m, fibres, {0.9, 0.25});
  const auto T1 = s1.solve(s1.point_onset(src, 0));
  std::vector<int> perm(m.points.cols());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(5));
  TetMesh p = m;
  for (Eigen::Index i = 0; i < m.points.cols(); ++i) p.points.col(perm[i]) = m.points.col(i);
  for (auto& t : p.tets)
    for (int& v : t) v = perm[v];
  const EikonalSolver s2(p, fibres, {0.9, 0.25});
  const auto T2 = s2.solve(s2.point_onset(src, 0));
  for (Eigen::Index i = 0; i < m.points.cols(); ++i) ASSERT_NEAR(T2[perm[i]], T1[i], 1e-12);
}

TEST(Eikonal, BadMediaAndOnsetsAreInputErrors) {
  const TetMesh m = phantom::slab(Eigen::Vector3d(2, 2, 2) * mm, 0.5 * mm, {1, 0, 0});
  EXPECT_THROW(EikonalSolver(m, {}, {0.0, 1.0}), InputError);
  EXPECT_THROW(EikonalSolver(m, {}, {0.9, 0.0}), InputError);
  EXPECT_THROW(EikonalSolver(m, {}, {0.9, 1.5}), InputError);
  EXPECT_THROW(EikonalSolver(m, {}, {0.9, 0.5}), InputError);  // no fibres
  const EikonalSolver s(m, {}, {0.9, 1.0});
  EXPECT_THROW(s.point_onset(Eigen::Vector3d(5, 5, 5) * mm, 0), InputError);
}

TEST(Restitution, SteadyStateApd) {
  int beats = 0;
  const double apd = restitution_apd(0.3, 0.1, 0.93, &beats);
  EXPECT_NEAR(apd, 0.3 * (1 - std::exp(-(0.93 - apd) / 0.1)), 1e-9);
  EXPECT_GT(beats, 1);
}
