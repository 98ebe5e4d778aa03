#include "heart/mech/material.h"

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "heart/core/error.h"

namespace heart::mech {
namespace {
constexpr int kI[6] = {0, 1, 2, 0, 1, 0}, kJ[6] = {0, 1, 2, 1, 2, 2};
}

Sym6 to_voigt(const Eigen::Matrix3d& A) {
  Sym6 a;
  for (int m = 0; m < 6; ++m) a[m] = 0.5 * (A(kI[m], kJ[m]) + A(kJ[m], kI[m]));
  return a;
}

Eigen::Matrix3d from_voigt(const Sym6& a) {
  Eigen::Matrix3d A;
  for (int m = 0; m < 6; ++m) A(kI[m], kJ[m]) = A(kJ[m], kI[m]) = a[m];
  return A;
}

Eigen::Matrix<double, 6, 3> strain_rows(const Eigen::Matrix3d& F, const Eigen::Vector3d& g) {
  Eigen::Matrix<double, 6, 3> B;
  for (int m = 0; m < 6; ++m) {
    const int I = kI[m], J = kJ[m];
    B.row(m) = I == J
                   ? Eigen::RowVector3d(g(I) * F.col(I).transpose())
                   : Eigen::RowVector3d(g(J) * F.col(I).transpose() + g(I) * F.col(J).transpose());
  }
  return B;
}

const Sym6& voigt_weights() {
  static const Sym6 w = (Sym6() << 1, 1, 1, 2, 2, 2).finished();
  return w;
}

MooneyRivlin::MooneyRivlin(double c1, double c2) : c1_(c1), c2_(c2) {
  if (!(c1 >= 0 && c2 >= 0 && c1 + c2 > 0))
    fail_input("Mooney-Rivlin needs c1, c2 >= 0, not both zero (c1 = {}, c2 = {})", c1, c2);
}

double MooneyRivlin::evaluate(const Eigen::Matrix3d& Cb, const Eigen::Matrix3d&,
                              Eigen::Matrix3d* Sbar, Tangent6* CCbar) const {
  const double I1 = Cb.trace(), I2 = 0.5 * (I1 * I1 - (Cb * Cb).trace());
  if (Sbar) *Sbar = 2 * ((c1_ + c2_ * I1) * Eigen::Matrix3d::Identity() - c2_ * Cb);
  if (CCbar) {
    // 4 c2 (I (x) I - II), II the symmetric identity: 1 on the normal, 1/2 on the shear slots.
    CCbar->setZero();
    CCbar->topLeftCorner<3, 3>().setConstant(4 * c2_);
    for (int m = 0; m < 6; ++m) (*CCbar)(m, m) -= 4 * c2_ * (m < 3 ? 1.0 : 0.5);
  }
  return c1_ * (I1 - 3) + c2_ * (I2 - 3);
}

Guccione::Guccione(double C, double bf, double bt, double bfs) : C_(C) {
  if (!(C > 0 && bf >= 0 && bt >= 0 && bfs >= 0))
    fail_input("Guccione needs C > 0 and bf, bt, bfs >= 0 (C = {}, bf = {}, bt = {}, bfs = {})", C,
               bf, bt, bfs);
  const double b[3][3] = {{bf, bfs, bfs}, {bfs, bt, bt}, {bfs, bt, bt}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) b_[i][j] = b[i][j];
}

double Guccione::evaluate(const Eigen::Matrix3d& Cb, const Eigen::Matrix3d& R,
                          Eigen::Matrix3d* Sbar, Tangent6* CCbar) const {
  // Q = sum_IJ b_IJ E*_IJ^2 over all nine local components (b symmetric).
  const Eigen::Matrix3d E = 0.5 * R * (Cb - Eigen::Matrix3d::Identity()) * R.transpose();
  Eigen::Matrix3d bE;
  double Q = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      bE(i, j) = b_[i][j] * E(i, j);
      Q += bE(i, j) * E(i, j);
    }
  if (!(Q < 200)) return std::numeric_limits<double>::infinity();
  const double eQ = std::exp(Q);
  // S* = C e^Q b o E*; CC* = C e^Q (b_IJ II_IJKL + 2 (b o E*) (x) (b o E*)), rotated to the
  // global frame: b_IJ II = sum_IJ b_IJ M_IJ (x) M_IJ with M_IJ = sym(r_I r_J').
  const Eigen::Matrix3d Sg = R.transpose() * bE * R;
  if (Sbar) *Sbar = C_ * eQ * Sg;
  if (CCbar) {
    const Sym6 a = to_voigt(Sg);
    *CCbar = 2 * a * a.transpose();
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j) {
        const Eigen::Matrix3d M = R.row(i).transpose() * R.row(j);
        const Sym6 m = to_voigt(M);
        *CCbar += (i == j ? 1.0 : 2.0) * b_[i][j] * m * m.transpose();
      }
    *CCbar *= C_ * eQ;
  }
  return 0.5 * C_ * (eQ - 1);
}

double isochoric_response(const IsochoricLaw& law, const Eigen::Matrix3d& C,
                          const Eigen::Matrix3d& frame, Sym6* S, Tangent6* CC) {
  const double J = std::sqrt(C.determinant());
  const double J23 = std::pow(J, -2.0 / 3.0);
  Eigen::Matrix3d Sb;
  Tangent6 CCb;
  const double W = law.evaluate(J23 * C, frame, &Sb, CC ? &CCb : nullptr);
  if (!std::isfinite(W)) return W;
  const Eigen::Matrix3d Ci = C.inverse();
  const Sym6 ci = to_voigt(Ci), c = to_voigt(C), wc = voigt_weights().cwiseProduct(c);
  // S_iso = J^-2/3 Dev(S_bar), Dev(A) = A - (A:C)/3 C^-1.
  const double trS = J23 * (Sb.cwiseProduct(C)).sum();  // J^-2/3 S_bar : C
  const Sym6 Siso = J23 * to_voigt(Sb) - trS / 3 * ci;
  *S = Siso;
  if (CC) {
    // P : CC_bar : P' with P = II - C^-1 (x) C / 3 and CC_bar scaled by J^-4/3.
    const Tangent6 Cb = J23 * J23 * CCb;
    const Sym6 a = Cb * wc;  // CC_bar : C
    const double s = wc.dot(a);
    Tangent6 T = Cb - (ci * a.transpose() + a * ci.transpose()) / 3 + s / 9 * ci * ci.transpose();
    // + 2/3 Tr P~, P~ = C^-1 (.) C^-1 - C^-1 (x) C^-1 / 3.
    Tangent6 odot;
    for (int m = 0; m < 6; ++m)
      for (int n = 0; n < 6; ++n)
        odot(m, n) =
            0.5 * (Ci(kI[m], kI[n]) * Ci(kJ[m], kJ[n]) + Ci(kI[m], kJ[n]) * Ci(kJ[m], kI[n]));
    T += 2.0 / 3 * trS * (odot - ci * ci.transpose() / 3);
    // - 2/3 (C^-1 (x) S_iso + S_iso (x) C^-1).
    T -= 2.0 / 3 * (ci * Siso.transpose() + Siso * ci.transpose());
    *CC = T;
  }
  const double Wu = law.add_unsplit(C, frame, S, CC);
  return W + Wu;
}

HolzapfelOgden::HolzapfelOgden(const HolzapfelOgdenParameters& p) : p_(p) {
  if (!(p.a > 0 && p.b > 0 && p.af >= 0 && p.bf > 0 && p.as >= 0 && p.bs > 0 && p.afs >= 0 &&
        p.bfs > 0 && p.k >= 0))
    fail_input(
        "Holzapfel-Ogden needs a > 0, af, as, afs >= 0, b, bf, bs, bfs > 0 and k >= 0 (a = {}, "
        "b = {}, af = {}, bf = {}, as = {}, bs = {}, afs = {}, bfs = {}, k = {})",
        p.a, p.b, p.af, p.bf, p.as, p.bs, p.afs, p.bfs, p.k);
}

double HolzapfelOgden::evaluate(const Eigen::Matrix3d& Cb, const Eigen::Matrix3d&,
                                Eigen::Matrix3d* Sbar, Tangent6* CCbar) const {
  const double q = p_.b * (Cb.trace() - 3);
  if (!(q < 200)) return std::numeric_limits<double>::infinity();
  const double e = std::exp(q);
  // dW/dC_bar = a/2 e I.
  if (Sbar) *Sbar = p_.a * e * Eigen::Matrix3d::Identity();
  if (CCbar) {
    CCbar->setZero();
    CCbar->topLeftCorner<3, 3>().setConstant(2 * p_.a * p_.b * e);
  }
  return p_.a / (2 * p_.b) * (e - 1);
}

namespace {

// psi(I) = a/(2b) H(I) (exp(b (I - 1)^2) - 1) and its first two derivatives in I.
struct Switched {
  double psi = 0, d1 = 0, d2 = 0;
};
Switched switched_exponential(double a, double b, double k, double I) {
  const double d = I - 1, q = b * d * d;
  if (!(q < 200)) return {std::numeric_limits<double>::infinity(), 0, 0};
  const double e = std::exp(q), E = e - 1, E1 = 2 * b * d * e, E2 = (2 * b + 4 * b * b * d * d) * e;
  double H = d > 0 ? 1 : 0, H1 = 0, H2 = 0;
  if (k > 0) {
    H = 1 / (1 + std::exp(-k * d));
    H1 = k * H * (1 - H);
    H2 = k * H1 * (1 - 2 * H);
  }
  const double c = a / (2 * b);
  return {c * H * E, c * (H1 * E + H * E1), c * (H2 * E + 2 * H1 * E1 + H * E2)};
}

}  // namespace

double HolzapfelOgden::add_unsplit(const Eigen::Matrix3d& C, const Eigen::Matrix3d& R, Sym6* S,
                                   Tangent6* CC) const {
  const Eigen::Vector3d f = R.row(0).transpose(), s = R.row(1).transpose();
  double W = 0;
  // dI4/dC = f (x) f; S += 2 psi' A, CC += 4 psi'' A (x) A.
  const std::pair<Eigen::Vector3d, std::array<double, 2>> families[2] = {{f, {p_.af, p_.bf}},
                                                                         {s, {p_.as, p_.bs}}};
  for (const auto& [v, ab] : families) {
    if (ab[0] == 0) continue;
    const Switched w = switched_exponential(ab[0], ab[1], p_.k, v.dot(C * v));
    if (!std::isfinite(w.psi)) return w.psi;
    W += w.psi;
    const Sym6 A = to_voigt(v * v.transpose());
    if (S) *S += 2 * w.d1 * A;
    if (CC) *CC += 4 * w.d2 * A * A.transpose();
  }
  if (p_.afs > 0) {
    // dI8/dC = sym(f (x) s).
    const double I8 = f.dot(C * s), q = p_.bfs * I8 * I8;
    if (!(q < 200)) return std::numeric_limits<double>::infinity();
    const double e = std::exp(q);
    W += p_.afs / (2 * p_.bfs) * (e - 1);
    const Sym6 A = to_voigt(f * s.transpose());
    if (S) *S += 2 * p_.afs * I8 * e * A;
    if (CC) *CC += 4 * p_.afs * (1 + 2 * q) * e * A * A.transpose();
  }
  return W;
}

}  // namespace heart::mech
