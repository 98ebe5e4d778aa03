#include "heart/calibrate/unscented.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <cmath>

#include "heart/core/error.h"

namespace heart::calibrate {

UtWeights ut_weights(int n, const UtSettings& s) {
  if (n < 1) fail_input("the Unscented Transform needs at least one parameter");
  if (!(s.alpha > 0) || s.alpha > 1) fail_input("UT alpha = {}: expected 0 < alpha <= 1", s.alpha);
  UtWeights w;
  w.n = n;
  w.alpha = s.alpha;
  w.lambda = s.alpha * s.alpha * (n + s.kappa) - n;
  if (!(n + w.lambda > 0))
    fail_input("UT n + lambda = {} must be positive (alpha {}, kappa {})", n + w.lambda, s.alpha,
               s.kappa);
  w.gamma = std::sqrt(n + w.lambda);
  w.wm0 = w.lambda / (n + w.lambda);
  w.wc0 = w.wm0 + 1 - s.alpha * s.alpha + s.beta;
  w.wi = 1 / (2 * (n + w.lambda));
  return w;
}

Eigen::MatrixXd sigma_points(const Eigen::VectorXd& theta0, const Eigen::MatrixXd& C,
                             const UtWeights& w) {
  const Eigen::Index n = theta0.size();
  if (C.rows() != n || C.cols() != n || n != w.n)
    fail_runtime("sigma_points: {} parameters, a {}x{} covariance and weights for {}", n, C.rows(),
                 C.cols(), w.n);
  Eigen::LLT<Eigen::MatrixXd> llt(C);
  if (llt.info() != Eigen::Success)
    fail_input("the parameter covariance C_X is not positive definite");
  const Eigen::MatrixXd L = llt.matrixL();
  Eigen::MatrixXd s(n, 2 * n + 1);
  s.col(0) = theta0;
  for (Eigen::Index i = 0; i < n; ++i) {
    s.col(1 + i) = theta0 + w.gamma * L.col(i);
    s.col(1 + n + i) = theta0 - w.gamma * L.col(i);
  }
  return s;
}

UtUpdate ut_update(const Eigen::MatrixXd& sigma, const Eigen::MatrixXd& Z,
                   const Eigen::VectorXd& z_obs, const Eigen::MatrixXd& C, const UtWeights& w,
                   const UpdateOptions& options) {
  const Eigen::Index n = sigma.rows(), runs = sigma.cols(), m = Z.rows();
  if (runs != 2 * n + 1 || Z.cols() != runs || n != w.n)
    fail_input(
        "the Unscented Transform needs 2n+1 = {} runs; got {} parameter sets and {} "
        "observation sets",
        2 * n + 1, runs, Z.cols());
  if (z_obs.size() != m) fail_input("{} observations simulated, {} observed", m, z_obs.size());
  UtUpdate u;
  u.z_centre = Z.col(0);
  u.z_mean = Eigen::VectorXd::Zero(m);
  for (Eigen::Index j = 0; j < runs; ++j) u.z_mean += w.wm(int(j)) * Z.col(j);
  const bool paper = options.form == UpdateForm::paper;
  const Eigen::VectorXd z_ref = paper ? u.z_mean : u.z_centre;
  const Eigen::VectorXd x_ref = sigma.col(0);  // the weighted mean of the sigma points
  u.cov_xz = Eigen::MatrixXd::Zero(n, m);
  u.cov_zz = Eigen::MatrixXd::Zero(m, m);
  for (Eigen::Index j = paper ? 0 : 1; j < runs; ++j) {
    const Eigen::VectorXd dz = Z.col(j) - z_ref;
    u.cov_xz += w.wc(int(j)) * (sigma.col(j) - x_ref) * dz.transpose();
    u.cov_zz += w.wc(int(j)) * dz * dz.transpose();
  }
  Eigen::LLT<Eigen::MatrixXd> c(C);
  if (options.previous_theta.size() == n && options.fine_centre.size() == m &&
      options.previous_fine.size() == m) {
    // The secant Jacobian J = Cov(Z,X) C^-1, corrected so that J s = y over the last step s
    // of the fine model; the covariances are then those of the corrected linear model.
    Eigen::MatrixXd J = c.solve(u.cov_xz).transpose();
    const Eigen::VectorXd step = sigma.col(0) - options.previous_theta;
    const Eigen::VectorXd y = options.fine_centre - options.previous_fine;
    const Eigen::VectorXd cs = c.solve(step);
    const double denom = step.dot(cs);
    if (denom > 0 && y.norm() > 0) {
      const Eigen::VectorXd miss = y - J * step;
      u.secant_mismatch = miss.norm() / y.norm();
      J += miss * cs.transpose() / denom;
      u.cov_xz = C * J.transpose();
      u.cov_zz = J * C * J.transpose();
    }
  }
  Eigen::MatrixXd S = u.cov_zz;
  if (options.noise_sd.size() == m) S += options.noise_sd.array().square().matrix().asDiagonal();
  if (options.damping > 0) S += options.damping * Eigen::MatrixXd(u.cov_zz.diagonal().asDiagonal());
  u.cov_zz = S;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S);
  const double lo = eig.eigenvalues().minCoeff(), hi = eig.eigenvalues().maxCoeff();
  if (!(lo > 0))
    fail_input(
        "Cov(Z,Z) + R is not positive definite (eigenvalues {:.3g} .. {:.3g}): the observations "
        "do not vary with the parameters, or the paper's negative centre weight Wc0 = {:.4g} "
        "dominates (try --form centred, or a larger observation noise)",
        lo, hi, w.wc0);
  u.condition = hi / lo;
  if (u.condition > options.max_condition)
    fail_input(
        "Cov(Z,Z) + R is singular to working precision (condition number {:.3g} > {:.3g}): two "
        "observations carry the same information; drop one, or add observation noise",
        u.condition, options.max_condition);
  Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
  u.gain = ldlt.solve(u.cov_xz.transpose()).transpose();
  u.innovation = z_obs - z_ref;
  if (options.fine_centre.size()) {
    if (options.fine_centre.size() != m)
      fail_input("{} fine-model observations for {} observations", options.fine_centre.size(), m);
    u.innovation -= options.fine_centre - u.z_centre;
  }
  u.step = u.gain * u.innovation;
  const Eigen::VectorXd whitened = c.matrixL().solve(u.step);
  u.step_norm = whitened.norm();
  if (options.max_step > 0 && u.step_norm > options.max_step) {
    u.step *= options.max_step / u.step_norm;
    u.step_limited = true;
  }
  u.theta_new = sigma.col(0) + u.step;
  u.posterior = C - u.gain * S * u.gain.transpose();
  // Z linearised about the centre: dZ = Cov(Z,X) C^-1 dtheta (the secant Jacobian).
  const Eigen::MatrixXd J = c.solve(u.cov_xz).transpose();
  u.predicted = (options.fine_centre.size() ? options.fine_centre : u.z_centre) + J * u.step;
  return u;
}

Eigen::MatrixXd correlation(const Eigen::MatrixXd& cov) {
  const Eigen::VectorXd d = cov.diagonal().cwiseMax(0).cwiseSqrt();
  Eigen::MatrixXd r = cov;
  for (Eigen::Index i = 0; i < cov.rows(); ++i)
    for (Eigen::Index j = 0; j < cov.cols(); ++j)
      r(i, j) = d[i] > 0 && d[j] > 0 ? cov(i, j) / (d[i] * d[j]) : (i == j ? 1 : 0);
  return r;
}

}  // namespace heart::calibrate
