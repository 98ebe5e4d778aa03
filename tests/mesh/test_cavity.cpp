#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "heart/mesh/cavity.h"
#include "heart/mesh/quadratic_mesh.h"
#include "heart/mesh/surface_repair.h"
#include "heart/mesh/tet_mesh_ops.h"
#include "heart/phantom/benchmarks.h"
#include "heart/phantom/ellipsoid.h"
#include "support/test_support.h"

using namespace heart;

namespace {
constexpr double kPi = 3.14159265358979323846;

// Ellipsoid band between the planes z = z_lo and z = z_hi (two openings), rings exactly in
// the planes. Returns the cavity and the points.
std::pair<Cavity, Points> band(double a, double c, double z_lo, double z_hi, int nt, int nz) {
  Points x(3, nt * (nz + 1));
  for (int i = 0; i <= nz; ++i) {
    const double z = z_lo + (z_hi - z_lo) * i / nz;
    const double r = a * std::sqrt(1 - z * z / (c * c));
    for (int k = 0; k < nt; ++k)
      x.col(i * nt + k) =
          Eigen::Vector3d(r * std::cos(2 * kPi * k / nt), r * std::sin(2 * kPi * k / nt), z);
  }
  Cavity cav;
  auto id = [&](int i, int k) { return i * nt + (k % nt); };
  for (int i = 0; i < nz; ++i)
    for (int k = 0; k < nt; ++k) {
      cav.triangles.push_back({id(i, k), id(i, k + 1), id(i + 1, k + 1)});
      cav.triangles.push_back({id(i, k), id(i + 1, k + 1), id(i + 1, k)});
    }
  std::vector<int> bottom, top;
  for (int k = 0; k < nt; ++k) bottom.push_back(id(0, k)), top.push_back(id(nz, nt - k));
  cav.rings = {bottom, top};  // in the direction of the triangles' boundary edges
  return {cav, x};
}

double band_volume(double a, double c, double z0, double z1) {
  auto F = [&](double z) { return z - z * z * z / (3 * c * c); };
  return kPi * a * a * (F(z1) - F(z0));
}
}  // namespace

TEST(CavityVolume, ClosedEllipsoidConvergesSecondOrder) {
  const double a = 0.03, b = 0.025, c = 0.05, exact = 4.0 / 3.0 * kPi * a * b * c;
  double previous = 0;
  for (int n : {16, 32, 64, 128, 256}) {
    const SurfaceMesh s = test::closed_ellipsoid(a, b, c, 2 * n, n);
    const double err = std::abs(cavity_volume({s.triangles, {}, {}, {}}, s.points) - exact) / exact;
    if (previous > 0) {
      EXPECT_NEAR(previous / err, 4.0, 0.3) << n;  // O(h^2)
    }
    previous = err;
    if (n == 256) {
      EXPECT_LT(err, 1e-3);
    }
  }
}

TEST(CavityVolume, TruncatedEllipsoidWithOneOpening) {
  const phantom::TruncatedEllipsoid e{0.027, 0.06, 0.015};
  const double exact = phantom::enclosed_volume(e);
  double previous = 0;
  for (int n : {16, 32, 64, 128, 256}) {
    const SurfaceMesh s = phantom::ellipsoid_surface(e, 2 * n, n);
    const Cavity cav = repair_surface(s.points, s.triangles, 0, "ellipsoid").cavity;
    ASSERT_EQ(cav.rings.size(), 1u);
    ASSERT_EQ(cav.rings[0].size(), static_cast<std::size_t>(2 * n));
    const double v = cavity_volume(cav, s.points);
    const double err = std::abs(v - exact) / exact;
    if (previous > 0) {
      EXPECT_NEAR(previous / err, 4.0, 0.4) << n;
    }
    previous = err;
    if (n == 256) {
      EXPECT_LT(err, 1e-3);
    }
  }
}

TEST(CavityVolume, BandWithTwoOpenings) {
  const double a = 0.03, c = 0.05, z0 = -0.035, z1 = 0.02, exact = band_volume(a, c, z0, z1);
  double previous = 0;
  for (int n : {32, 64, 128, 256}) {
    const auto [cav, x] = band(a, c, z0, z1, n, n / 2);
    const double err = std::abs(cavity_volume(cav, x) - exact) / exact;
    if (previous > 0) {
      EXPECT_NEAR(previous / err, 4.0, 0.4) << n;
    }
    previous = err;
    if (n == 256) {
      EXPECT_LT(err, 1e-3);
    }
  }
}

TEST(CavityVolume, TranslationInvariant) {
  const auto [cav, x] = band(0.03, 0.05, -0.035, 0.02, 40, 20);
  const Points moved = x.colwise() + Eigen::Vector3d(1.5, -2.0, 0.7);
  EXPECT_NEAR(cavity_volume(cav, moved), cavity_volume(cav, x), 1e-12);
}

TEST(CavityVolume, GradientMatchesFiniteDifferences) {
  auto [cav, x] = band(0.03, 0.05, -0.035, 0.02, 24, 10);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-1e-3, 1e-3);
  for (Eigen::Index i = 0; i < x.cols(); ++i)
    for (int d = 0; d < 3; ++d) x(d, i) += jitter(rng);  // random perturbed surface, rings too
  const Eigen::VectorXd g = cavity_volume_gradient(cav, x);
  Eigen::VectorXd fd(g.size());
  const double h = 1e-6;
  for (Eigen::Index k = 0; k < g.size(); ++k) {
    Points p = x, m = x;
    p(k % 3, k / 3) += h;
    m(k % 3, k / 3) -= h;
    fd[k] = (cavity_volume(cav, p) - cavity_volume(cav, m)) / (2 * h);
  }
  EXPECT_LT((g - fd).norm() / g.norm(), 1e-6);
  // The ring nodes get the barycentre's share: without it, the error would be O(1).
}

TEST(CavityVolume, HessianMatchesFiniteDifferencesOfGradient) {
  auto [cav, x] = band(0.03, 0.05, -0.035, 0.02, 12, 5);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-1e-3, 1e-3);
  for (Eigen::Index i = 0; i < x.cols(); ++i)
    for (int d = 0; d < 3; ++d) x(d, i) += jitter(rng);
  const Eigen::MatrixXd H = Eigen::MatrixXd(cavity_volume_hessian(cav, x));
  Eigen::MatrixXd fd(H.rows(), H.cols());
  const double h = 1e-6;
  for (Eigen::Index k = 0; k < H.cols(); ++k) {
    Points p = x, m = x;
    p(k % 3, k / 3) += h;
    m(k % 3, k / 3) -= h;
    fd.col(k) = (cavity_volume_gradient(cav, p) - cavity_volume_gradient(cav, m)) / (2 * h);
  }
  EXPECT_LT((H - fd).norm() / H.norm(), 1e-6);
  EXPECT_LT((H - H.transpose()).norm(), 1e-12 * H.norm());
}

TEST(CavityVolume, QuadraticSurfaceIsExactUnderAQuadraticMap) {
  // A box's boundary, open at its top face z = Lz, on quadratic triangles; the map
  // phi = (x + a x^2, y + b x y, z) is quadratic, so the 6-node surface and the fan closing
  // the (planar, curved) opening are exact, and so is the volume, int det(grad phi).
  const double Lx = 2e-3, Ly = 1e-3, Lz = 1e-3, a = 150, b = -120;
  const TetMesh box = phantom::slab({Lx, Ly, Lz}, 0.5e-3, {1, 0, 0});
  const QuadraticMesh q = quadratic_mesh(box);
  std::vector<Triangle> faces;
  for (const auto& f : boundary_faces(box)) {
    bool top = true;
    for (int v : f.tri) top = top && box.points(2, v) > Lz - 1e-12;
    if (!top) faces.push_back(f.tri);
  }
  const Cavity linear = repair_surface(box.points, faces, 0, "box").cavity;
  ASSERT_EQ(linear.rings.size(), 1u);
  const Cavity quadratic = quadratic_cavity(linear, q);
  Points x = q.points;
  for (Eigen::Index n = 0; n < x.cols(); ++n) {
    const double X = q.points(0, n), Y = q.points(1, n);
    x(0, n) = X + a * X * X;
    x(1, n) = Y + b * X * Y;
  }
  const double exact = Ly * Lz * (Lx + (2 * a + b) * Lx * Lx / 2 + 2 * a * b * Lx * Lx * Lx / 3);
  EXPECT_NEAR(cavity_volume(quadratic, x), exact, 1e-12 * exact);
  EXPECT_NEAR(cavity_volume(quadratic, q.points), Lx * Ly * Lz, 1e-12 * exact);
  // The linear surface through the vertices alone misses the curvature.
  EXPECT_GT(std::abs(cavity_volume(linear, x.leftCols(q.vertices)) - exact), 1e-4 * exact);
}

TEST(CavityVolume, QuadraticGradientAndHessianMatchFiniteDifferences) {
  const TetMesh box = phantom::slab({2e-3, 1e-3, 1e-3}, 0.5e-3, {1, 0, 0});
  const QuadraticMesh q = quadratic_mesh(box);
  std::vector<Triangle> faces;
  for (const auto& f : boundary_faces(box))
    if (box.points(2, f.tri[0]) + box.points(2, f.tri[1]) + box.points(2, f.tri[2]) < 3e-3 - 1e-12)
      faces.push_back(f.tri);
  const Cavity cav = quadratic_cavity(repair_surface(box.points, faces, 0, "box").cavity, q);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-5e-5, 5e-5);
  Points x = q.points;
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] += u(rng);
  const Eigen::VectorXd g = cavity_volume_gradient(cav, x);
  const Eigen::MatrixXd H(cavity_volume_hessian(cav, x));
  EXPECT_LT((H - H.transpose()).norm(), 1e-12 * H.norm());
  const double h = 1e-8;
  double gerr = 0, herr = 0;
  for (Eigen::Index d = 0; d < x.size(); ++d) {
    Points xp = x, xm = x;
    xp.data()[d] += h;
    xm.data()[d] -= h;
    gerr = std::max(gerr,
                    std::abs((cavity_volume(cav, xp) - cavity_volume(cav, xm)) / (2 * h) - g[d]));
    const Eigen::VectorXd col =
        (cavity_volume_gradient(cav, xp) - cavity_volume_gradient(cav, xm)) / (2 * h);
    herr = std::max(herr, (col - H.col(d)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(gerr, 1e-6 * g.cwiseAbs().maxCoeff());
  EXPECT_LT(herr, 1e-6 * H.cwiseAbs().maxCoeff());
}
