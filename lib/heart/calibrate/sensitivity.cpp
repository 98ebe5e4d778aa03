#include "heart/calibrate/sensitivity.h"

#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>

#include "heart/core/error.h"

namespace heart::calibrate {

std::vector<OatSensitivity> oat_sensitivities(const Study& s, const Eigen::MatrixXd& Z) {
  if (s.kind != "oat")
    fail_input("one-at-a-time sensitivities need an oat design (got {})", s.kind);
  const Eigen::VectorXd z0 = Z.col(0);
  if (!z0.array().isFinite().any())
    fail_input("the base run (run 0) failed: no sensitivities about it");
  const Eigen::VectorXd t0 = s.runs[0].theta;
  std::vector<OatSensitivity> out;
  for (std::size_t i = 0; i < s.space.size(); ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    const VariedParameter& v = s.space[i];
    // d ln x / d theta at the base: 1 for log coordinates, 1 / x0 for linear ones.
    const double x0 = v.to_x(t0[ii]);
    const double dlnx_dtheta = v.transform == Transform::log ? 1 : (x0 != 0 ? 1 / x0 : 0);
    for (Eigen::Index j = 0; j < Z.rows(); ++j) {
      if (!std::isfinite(z0[j])) continue;  // a quantity the runs do not carry
      std::vector<double> dt, dlz;
      double lo = z0[j], hi = z0[j];
      for (std::size_t r = 0; r < s.runs.size(); ++r) {
        if (s.runs[r].varied != static_cast<int>(i) || !std::isfinite(Z(j, Eigen::Index(r))))
          continue;
        const double z = Z(j, Eigen::Index(r));
        lo = std::min(lo, z);
        hi = std::max(hi, z);
        if (z * z0[j] <= 0) continue;  // a sign change has no log
        dt.push_back(s.runs[r].theta[ii] - t0[ii]);
        dlz.push_back(std::log(z / z0[j]));
      }
      OatSensitivity o;
      o.parameter = static_cast<int>(i);
      o.observation = static_cast<int>(j);
      o.levels_used = static_cast<int>(dt.size());
      // The slope through the base point (a level at the base adds nothing).
      double num = 0, den = 0;
      for (std::size_t k = 0; k < dt.size(); ++k) num += dt[k] * dlz[k], den += dt[k] * dt[k];
      o.dlnz_dlnx = den > 0 && dlnx_dtheta != 0 ? num / den / dlnx_dtheta : 0;
      o.range_pct = z0[j] != 0 ? 100 * (hi - lo) / std::abs(z0[j]) : 0;
      out.push_back(o);
    }
  }
  return out;
}

SvdAnalysis svd_analysis(const Study& s, const Eigen::MatrixXd& Z, double rank_tolerance) {
  if (s.kind != "sigma") fail_input("the SVD analysis needs a sigma design (got {})", s.kind);
  const auto n = static_cast<Eigen::Index>(s.space.size());
  if (Z.cols() != 2 * n + 1 || !Z.allFinite())
    fail_input("the SVD analysis needs all 2n+1 = {} runs", 2 * n + 1);
  const UtWeights w = ut_weights(static_cast<int>(n), s.ut);
  const Eigen::MatrixXd sigma = s.sigma_matrix();
  SvdAnalysis a;
  a.S = Eigen::MatrixXd::Zero(n, Z.rows());
  for (Eigen::Index j = 1; j < Z.cols(); ++j)
    a.S += w.wc(int(j)) * ((sigma.col(j) - sigma.col(0)).cwiseQuotient(s.sd)) *
           (Z.col(j) - Z.col(0)).cwiseQuotient(Z.col(0).cwiseAbs()).transpose();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a.S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  a.singular = svd.singularValues();
  a.U = svd.matrixU();
  a.V = svd.matrixV();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a.S.transpose());
  const Eigen::MatrixXd R = qr.matrixR().template triangularView<Eigen::Upper>();
  const auto perm = qr.colsPermutation().indices();
  a.total_effect.resize(n);
  a.independent_effect = Eigen::VectorXd::Zero(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    a.order.push_back(perm[k]);
    a.total_effect[k] = a.S.row(perm[k]).norm();
    if (k < R.rows()) a.independent_effect[k] = std::abs(R(k, k));
  }
  // Past the rank of S (at most the number of observations) the pivots carry nothing
  // independent: rank those parameters by their total effect instead.
  const double top = a.independent_effect.size() ? a.independent_effect[0] : 0;
  Eigen::Index rank = 0;
  while (rank < n && a.independent_effect[rank] > 1e-9 * top) ++rank;
  std::vector<Eigen::Index> rest(a.order.begin() + rank, a.order.end());
  std::stable_sort(rest.begin(), rest.end(), [&](Eigen::Index x, Eigen::Index y) {
    return a.S.row(x).norm() > a.S.row(y).norm();
  });
  for (std::size_t k = 0; k < rest.size(); ++k) {
    a.order[std::size_t(rank) + k] = static_cast<int>(rest[k]);
    a.total_effect[rank + Eigen::Index(k)] = a.S.row(rest[k]).norm();
    a.independent_effect[rank + Eigen::Index(k)] = 0;
  }
  for (Eigen::Index k = 0; k < n; ++k)
    if (top > 0 && a.independent_effect[k] > rank_tolerance * top) a.suggested = int(k) + 1;
  return a;
}

}  // namespace heart::calibrate
