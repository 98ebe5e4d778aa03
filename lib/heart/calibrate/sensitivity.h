#pragma once
// Sensitivity analysis of a study's runs (paper, sections 2.3 and 2.4.2):
//  - one-at-a-time designs: the normalised sensitivity d ln Z / d ln X of each observation to
//    each parameter (the least-squares slope over its levels, about the base), and how far
//    the observation moves across the parameter's whole range;
//  - sigma-point designs: the SVD of the normalised Cov(X, Z) and a ranked parameter subset.
//
// Normalisation: Cov(X, Z) in the parameters' prior standard deviations (theta / sd) and the
// observations relative to the centre run (Z / |Z_0|), so that singular values compare across
// units: S_ij is about sd_i d ln Z_j / d theta_i, the relative change of observation j over one
// prior standard deviation of parameter i. (The paper's SVD mixed MPa, MPa.m^-3.s and mL.)
// The ranking is QR with column pivoting of S' (Golub, Klema and Stewart's subset selection):
// each next parameter is the one whose effect on the observations is largest once the effects
// of those already chosen are projected out.
#include <Eigen/Dense>

#include <string>
#include <vector>

#include "heart/calibrate/design.h"

namespace heart::calibrate {

struct OatSensitivity {
  int parameter = 0, observation = 0;
  double dlnz_dlnx = 0;  // at the base
  double range_pct = 0;  // (max Z - min Z) / |Z_centre| over the levels, in %
  int levels_used = 0;
};

// Z: m x runs (NaN for a failed run, which is left out with its level; an observation the
// base run lacks is left out).
std::vector<OatSensitivity> oat_sensitivities(const Study& s, const Eigen::MatrixXd& Z);

struct SvdAnalysis {
  Eigen::MatrixXd S;         // n x m, normalised Cov(X, Z)
  Eigen::VectorXd singular;  // min(n, m)
  Eigen::MatrixXd U, V;      // left (parameters) and right (observations) singular vectors
  std::vector<int> order;    // parameters ranked by pivoted QR
  Eigen::VectorXd total_effect, independent_effect;  // per ranked position
  int suggested = 0;                                 // how many of order to calibrate
};

// Z: m x (2n+1), all runs present.
SvdAnalysis svd_analysis(const Study& s, const Eigen::MatrixXd& Z, double rank_tolerance = 0.05);

}  // namespace heart::calibrate
