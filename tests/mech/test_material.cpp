// Materials against finite differences of their energy: S = 2 dW/dC and CC = 2 dS/dC.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <memory>

#include "heart/mech/material.h"

using namespace heart::mech;

namespace {

// A deformation far from identity, with J != 1 so that the isochoric projection is exercised.
Eigen::Matrix3d test_C() {
  Eigen::Matrix3d F;
  F << 1.15, 0.12, -0.05, 0.03, 0.92, 0.08, -0.07, 0.10, 1.08;
  return F.transpose() * F;
}

Eigen::Matrix3d test_frame() {
  return Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix();
}

// Perturbs the symmetric C in Voigt slot m by h (both off-diagonal entries for a shear slot).
Eigen::Matrix3d perturb(const Eigen::Matrix3d& C, int m, double h) {
  Sym6 c = to_voigt(C);
  c[m] += h;
  return from_voigt(c);
}

void check_law(const IsochoricLaw& law) {
  const Eigen::Matrix3d C = test_C(), R = test_frame();
  Sym6 S;
  Tangent6 CC;
  isochoric_response(law, C, R, &S, &CC);
  const double h = 1e-6;
  for (int m = 0; m < 6; ++m) {
    Sym6 Sp, Sm;
    const double Wp = isochoric_response(law, perturb(C, m, h), R, &Sp, nullptr);
    const double Wm = isochoric_response(law, perturb(C, m, -h), R, &Sm, nullptr);
    // dW = S : dC / 2, and a shear slot perturbs two entries of C.
    const double dW = (Wp - Wm) / (2 * h);
    EXPECT_NEAR(dW, 0.5 * S[m] * voigt_weights()[m], 1e-6 * (1 + S.norm())) << "slot " << m;
    // dS = CC : dC / 2.
    const Sym6 dS = (Sp - Sm) / (2 * h);
    for (int k = 0; k < 6; ++k)
      EXPECT_NEAR(dS[k], 0.5 * CC(k, m) * voigt_weights()[m], 1e-5 * (1 + CC.norm()))
          << "slots " << k << ", " << m;
  }
  EXPECT_LT((CC - CC.transpose()).norm(), 1e-10 * CC.norm());
}

}  // namespace

TEST(Material, MooneyRivlinStressAndTangent) {
  check_law(MooneyRivlin(3.0, 1.5));
}

TEST(Material, GuccioneStressAndTangent) {
  check_law(Guccione(2.0, 8, 2, 4));
}

TEST(Material, IsochoricStressVanishesAtRestAndUnderPureDilatation) {
  // W_bar(J^-2/3 C) does not see a dilatation: S_iso = 0 for C = s^2 I.
  for (double s : {1.0, 1.1}) {
    Sym6 S;
    isochoric_response(Guccione(2.0, 8, 2, 4), s * s * Eigen::Matrix3d::Identity(), test_frame(),
                       &S, nullptr);
    EXPECT_LT(S.norm(), 1e-12);
  }
}

TEST(Material, GuccioneIsTransverselyIsotropicAboutTheFibre) {
  // Stretch along the fibre costs bf, across it bt: W(stretch f) / W(stretch n) grows with
  // bf / bt. With bf = bt = bfs the law is isotropic and the frame does not matter.
  const Guccione iso(10, 1, 1, 1);
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 0) = 1.1;
  F(1, 1) = F(2, 2) = 1 / std::sqrt(1.1);
  const Eigen::Matrix3d C = F.transpose() * F;
  Sym6 S1, S2;
  const double W1 = isochoric_response(iso, C, Eigen::Matrix3d::Identity(), &S1, nullptr);
  const double W2 = isochoric_response(iso, C, test_frame(), &S2, nullptr);
  EXPECT_NEAR(W1, W2, 1e-12 * W1);
  EXPECT_LT((S1 - S2).norm(), 1e-10 * S1.norm());
}

namespace {

// The constants of the Arostica et al. 2025 benchmark (its Table 2), Pa.
HolzapfelOgdenParameters benchmark_ho(double k) {
  HolzapfelOgdenParameters p;
  p.a = 59, p.b = 8.023, p.af = 18472, p.bf = 16.026, p.as = 2481, p.bs = 11.12, p.afs = 216,
  p.bfs = 11.436, p.k = k;
  return p;
}

}  // namespace

TEST(Material, HolzapfelOgdenStressAndTangent) {
  // The smoothed switch of the benchmark (k = 100) and the sharp one (test_C stretches the
  // frame's fibre and sheet away from I4 = 1, where the sharp switch is smooth).
  check_law(HolzapfelOgden(benchmark_ho(100)));
  check_law(HolzapfelOgden(benchmark_ho(0)));
}

TEST(Material, HolzapfelOgdenFibreTermsAreInCNotCbar) {
  // A pure dilatation stretches the fibre (I4f = s^2), so unlike an isochoric law the
  // unsplit fibre terms carry stress; with the sharp switch, compression (s < 1) carries none.
  const HolzapfelOgden law(benchmark_ho(0));
  const Eigen::Matrix3d R = test_frame();
  Sym6 S_stretch, S_compress;
  isochoric_response(law, 1.1 * 1.1 * Eigen::Matrix3d::Identity(), R, &S_stretch, nullptr);
  isochoric_response(law, 0.9 * 0.9 * Eigen::Matrix3d::Identity(), R, &S_compress, nullptr);
  const Eigen::Vector3d f = R.row(0).transpose();
  EXPECT_GT(f.dot(from_voigt(S_stretch) * f), 1e3);  // Pa
  EXPECT_LT(S_compress.norm(), 1e-9);
}

TEST(Material, SimoTaylorVolumetricEnergy) {
  // U = K/4 (J^2 - 1 - 2 ln J): U(1) = U'(1) = 0, U''(1) = K, derivatives by differences.
  const Volumetric v{2e6, VolumetricForm::log};
  EXPECT_DOUBLE_EQ(v.U(1), 0);
  EXPECT_DOUBLE_EQ(v.dU(1), 0);
  EXPECT_DOUBLE_EQ(v.d2U(1), 2e6);
  for (double J : {0.8, 0.97, 1.05, 1.3}) {
    const double h = 1e-6;
    EXPECT_NEAR((v.U(J + h) - v.U(J - h)) / (2 * h), v.dU(J), 1e-6 * 2e6);
    EXPECT_NEAR((v.dU(J + h) - v.dU(J - h)) / (2 * h), v.d2U(J), 1e-6 * 2e6);
  }
  // Near J = 1 without cancellation: its series 2 d^2 - 2/3 d^3 + 1/2 d^4 - 2/5 d^5 ..., and the
  // direct form where that is exact enough; the two branches meet at |d| = 0.1.
  for (double d : {1e-6, -2e-5, 3e-4}) {
    const double series =
        d * d * (2 + d * (-2.0 / 3 + d * (1.0 / 2 + d * (-2.0 / 5 + d * (1.0 / 3)))));
    EXPECT_NEAR(log_penalty(d), series, 1e-15 * series) << d;
  }
  for (double d : {0.3, -0.2, 0.0999999, -0.0999999}) {
    const double J = 1 + d, direct = J * J - 1 - 2 * std::log(J);
    EXPECT_NEAR(log_penalty(d), direct, 1e-13 * direct) << d;
  }
}
