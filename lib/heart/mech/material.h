#pragma once
// Hyperelastic materials for the tetrahedral solid, in the total Lagrangian setting.
//
// Stresses are second Piola-Kirchhoff S = 2 dW/dC; tangents CC = 4 d2W/dC2 = dS/dE. Symmetric
// tensors are 6-vectors in the order (11, 22, 33, 12, 23, 13) with tensor components; a
// tangent is the 6 x 6 matrix CC(v(IJ), v(KL)) = CC_IJKL, so dS = CC * dE_eng with the
// engineering strain (dE11, dE22, dE33, 2 dE12, 2 dE23, 2 dE13).
//
// The passive laws are written in the isochoric C_bar = J^(-2/3) C (the energy splits into
// W_bar(C_bar) + U(J)); the volumetric part U belongs to the solid's incompressibility
// treatment (nodal or element Jacobians), not to the material.
#include <Eigen/Core>

#include <cmath>

namespace heart::mech {

using Sym6 = Eigen::Matrix<double, 6, 1>;
using Tangent6 = Eigen::Matrix<double, 6, 6>;

Sym6 to_voigt(const Eigen::Matrix3d& A);
Eigen::Matrix3d from_voigt(const Sym6& a);
// Weights that turn a tensor-component 6-vector into an engineering one: A:B = a' diag(w) b.
const Sym6& voigt_weights();

// The Green-Lagrange strain's variation from a node's displacement: dE_eng = B_a dx_a, with
// F the deformation gradient and g the node's reference shape function gradient.
Eigen::Matrix<double, 6, 3> strain_rows(const Eigen::Matrix3d& F, const Eigen::Vector3d& g);

// A law in the isochoric invariants: W_bar(C_bar) with S_bar = 2 dW_bar/dC_bar and
// CC_bar = 4 d2W_bar/dC_bar2. `frame` has the fibre, sheet and normal directions as rows
// (reference configuration). Returns +inf (and leaves the outputs) where the energy overflows,
// so that a Newton line search can back off.
class IsochoricLaw {
 public:
  virtual ~IsochoricLaw() = default;
  virtual double evaluate(const Eigen::Matrix3d& Cbar, const Eigen::Matrix3d& frame,
                          Eigen::Matrix3d* Sbar, Tangent6* CCbar) const = 0;
  virtual bool needs_frame() const { return false; }
  // Terms of the law written in C itself rather than C_bar (the fibre and sheet terms of the
  // Arostica et al. 2025 Holzapfel-Ogden law, as every code of that benchmark writes them):
  // returns their energy and adds S = 2 dW/dC and CC = 4 d2W/dC2 (tensor components, as the
  // isochoric response's). Returns +inf where the energy overflows.
  virtual double add_unsplit(const Eigen::Matrix3d& /*C*/, const Eigen::Matrix3d& /*frame*/,
                             Sym6* /*S*/, Tangent6* /*CC*/) const {
    return 0;
  }
};

// Paper eq. 1: W = c1 (I1_bar - 3) + c2 (I2_bar - 3).
class MooneyRivlin final : public IsochoricLaw {
 public:
  MooneyRivlin(double c1, double c2);
  double evaluate(const Eigen::Matrix3d& Cbar, const Eigen::Matrix3d& frame, Eigen::Matrix3d* Sbar,
                  Tangent6* CCbar) const override;

 private:
  double c1_, c2_;
};

// Guccione et al. 1991 (Land et al. 2015): W = C/2 (exp(Q) - 1), Q = bf E11^2 +
// bt (E22^2 + E33^2 + 2 E23^2) + 2 bfs (E12^2 + E13^2), E = (C_bar - I)/2 in the fibre-sheet-
// normal frame.
class Guccione final : public IsochoricLaw {
 public:
  Guccione(double C, double bf, double bt, double bfs);
  double evaluate(const Eigen::Matrix3d& Cbar, const Eigen::Matrix3d& frame, Eigen::Matrix3d* Sbar,
                  Tangent6* CCbar) const override;
  bool needs_frame() const override { return true; }

 private:
  double C_, b_[3][3];
};

// Holzapfel and Ogden 2009 as the cardiac elastodynamics benchmark of Arostica et al. 2025
// writes it (its Table 2; finsberg/cardiac_benchmark and svMultiPhysics' HO_ma state the same):
//   W = a/(2b) (exp(b (I1_bar - 3)) - 1)
//     + sum_{i=f,s} a_i/(2 b_i) H(I4i) (exp(b_i (I4i - 1)^2) - 1)
//     + a_fs/(2 b_fs) (exp(b_fs I8fs^2) - 1),
// I4f = f.C f, I4s = s.C s, I8fs = f.C s in C (not C_bar), H(I) = 1 / (1 + exp(-k (I - 1))) the
// smoothed switch that lets compressed fibres carry (almost) nothing; k = 0 takes the sharp
// switch H = [I > 1]. The frame's rows are f, s and n; only f and s enter.
struct HolzapfelOgdenParameters {
  double a = 0, b = 0, af = 0, bf = 0, as = 0, bs = 0, afs = 0, bfs = 0;  // Pa, 1
  double k = 100;                                                         // 1
};
class HolzapfelOgden final : public IsochoricLaw {
 public:
  explicit HolzapfelOgden(const HolzapfelOgdenParameters& p);
  double evaluate(const Eigen::Matrix3d& Cbar, const Eigen::Matrix3d& frame, Eigen::Matrix3d* Sbar,
                  Tangent6* CCbar) const override;
  double add_unsplit(const Eigen::Matrix3d& C, const Eigen::Matrix3d& frame, Sym6* S,
                     Tangent6* CC) const override;
  bool needs_frame() const override { return true; }

 private:
  HolzapfelOgdenParameters p_;
};

// The isochoric part of W(C) = W_bar(J^(-2/3) C): S_iso and CC_iso from the law's S_bar and
// CC_bar by the projection of Holzapfel (2000, eq. 6.168-6.170), plus the law's unsplit terms.
// Returns the energy.
double isochoric_response(const IsochoricLaw& law, const Eigen::Matrix3d& C,
                          const Eigen::Matrix3d& frame, Sym6* S, Tangent6* CC);

// Volumetric energy per reference volume: the paper's U(J) = K/2 (J - 1)^2 (quadratic), or
// U(J) = K/4 (J^2 - 1 - 2 ln J) (log, Arostica et al. 2025's penalty; U'' = K at J = 1 too).
enum class VolumetricForm { quadratic, log };
// J^2 - 1 - 2 ln J for J = 1 + d, as d^2 + 2 (d - ln(1 + d)) with the bracket's series near
// d = 0: the direct form loses 1e-8 of its value at |d| ~ 1e-4 to cancellation, which is more
// than Newton's line search allows the energy near convergence (the search then stalls).
inline double log_penalty(double d) {
  if (std::abs(d) >= 0.1) return d * d + 2 * (d - std::log1p(d));
  double term = d * d, sum = 0;  // d - ln(1 + d) = sum_k>=2 (-1)^k d^k / k
  for (int k = 2; k < 40 && std::abs(term) > 1e-18 * d * d; ++k, term *= -d) sum += term / k;
  return d * d + 2 * sum;
}
struct Volumetric {
  double K;
  VolumetricForm form = VolumetricForm::quadratic;
  double U(double J) const {
    if (form == VolumetricForm::log) return 0.25 * K * log_penalty(J - 1);
    return 0.5 * K * (J - 1) * (J - 1);
  }
  double dU(double J) const {
    if (form == VolumetricForm::log) return 0.5 * K * (J - 1 / J);
    return K * (J - 1);
  }
  double d2U(double J) const {
    if (form == VolumetricForm::log) return 0.5 * K * (1 + 1 / (J * J));
    return K;
  }
};

}  // namespace heart::mech
