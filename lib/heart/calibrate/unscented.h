#pragma once
// The scaled Unscented Transform calibration of the paper's section 2.4 (eqs. 6-8), with the
// weights of Wan and van der Merwe (2000):
//   lambda = alpha^2 (n + kappa) - n,  gamma = sqrt(n + lambda),
//   Wm_0 = lambda / (n + lambda),  Wc_0 = Wm_0 + 1 - alpha^2 + beta,  W_i = 1 / (2 (n + lambda)).
// Sigma point 0 is the centre theta0; 1..n are theta0 + gamma sqrt(C)_i; n+1..2n are
// theta0 - gamma sqrt(C)_i (sqrt(C) the lower Cholesky factor).
//
// Two forms of the update:
//  - paper: eqs. 6-8 as printed, about the weighted mean Zbar. For a nonlinear model Zbar is
//    the mean of Z under the prior spread (Z(theta0) + tr(H C)/2 to second order), so the step
//    makes that mean, not the model at X_new, match Z_obs; and Wc_0 < 0 (-96 at alpha = 0.1)
//    can make Cov(Z, Z) indefinite.
//  - centred: the same sums about the centre run Z_0 (its own term vanishes). Cov(Z, Z) is then
//    positive semi-definite and Cov(X, Z) Cov(Z, Z)^-1 is the Gauss-Newton step with a secant
//    Jacobian, minimal in the prior's metric: iterated, Z(X_new) converges to Z_obs.
// Both recover a linear model in one step for any alpha.
#include <Eigen/Dense>

namespace heart::calibrate {

struct UtSettings {
  double alpha = 0.1, beta = 2, kappa = 0;
};

struct UtWeights {
  int n = 0;
  double alpha = 0, lambda = 0, gamma = 0, wm0 = 0, wc0 = 0, wi = 0;
  double wm(int j) const { return j == 0 ? wm0 : wi; }
  double wc(int j) const { return j == 0 ? wc0 : wi; }
};

// InputError when n + lambda <= 0 or alpha <= 0.
UtWeights ut_weights(int n, const UtSettings& s);

// n x (2n+1), the sigma points in theta; C symmetric positive definite (InputError otherwise).
Eigen::MatrixXd sigma_points(const Eigen::VectorXd& theta0, const Eigen::MatrixXd& C,
                             const UtWeights& w);

enum class UpdateForm { paper, centred };

struct UpdateOptions {
  UpdateForm form = UpdateForm::paper;
  Eigen::VectorXd noise_sd;     // observation noise, R = diag(noise_sd^2); empty: none
  double damping = 0;           // Levenberg-Marquardt: Cov(Z,Z) + R + damping diag(Cov(Z,Z))
  double max_step = 0;          // step limited to this many prior standard deviations (0: none)
  double max_condition = 1e12;  // refuse a worse conditioned Cov(Z,Z) + R
  // Multi-fidelity: Z_0 of the centre on the fine model, when the sigma points ran on a coarse
  // one. The covariances (the Jacobian) stay the coarse model's; the innovation is corrected
  // by the fine-minus-coarse difference at the centre, so that the step aims at the fine
  // model's match. Empty: none.
  Eigen::VectorXd fine_centre;
  // Multi-fidelity, from the second iteration: the previous iteration's centre (theta) and its
  // fine observations. The coarse Jacobian is corrected by Broyden's rank-one update (least
  // change in the prior's metric) so that it maps the last step onto the fine model's change:
  // the coarse model's sensitivities can differ from the fine one's by tens of per cent.
  Eigen::VectorXd previous_theta, previous_fine;
};

struct UtUpdate {
  Eigen::VectorXd z_mean;      // the weighted mean Zbar
  Eigen::VectorXd z_centre;    // the centre run's Z_0
  Eigen::VectorXd innovation;  // Z_obs - Zbar (paper) or Z_obs - Z_0 (centred), less the
                               // fine-minus-coarse difference at the centre if given
  Eigen::VectorXd step, theta_new;
  Eigen::MatrixXd cov_xz, cov_zz, gain;  // cov_zz includes R
  Eigen::MatrixXd posterior;             // C - K Cov(Z,Z) K'
  Eigen::VectorXd predicted;             // Z_0 + Cov(Z,X) C^-1 step: the linearised Z at theta_new
  double condition = 0;                  // of cov_zz
  double step_norm = 0;                  // sqrt(step' C^-1 step), in prior standard deviations
  bool step_limited = false;
  // With a Broyden correction: |y - J_coarse s| / |y|, how far the coarse Jacobian missed the
  // fine model's change over the last step (0 when not corrected).
  double secant_mismatch = 0;
};

// sigma: n x (2n+1) from sigma_points; Z: m x (2n+1), the observations of each run.
// InputError (naming the problem) when Cov(Z,Z) + R is not positive definite or its condition
// number exceeds max_condition.
UtUpdate ut_update(const Eigen::MatrixXd& sigma, const Eigen::MatrixXd& Z,
                   const Eigen::VectorXd& z_obs, const Eigen::MatrixXd& C, const UtWeights& w,
                   const UpdateOptions& options);

// The correlation matrix of a covariance.
Eigen::MatrixXd correlation(const Eigen::MatrixXd& cov);

}  // namespace heart::calibrate
