// The Unscented Transform update on analytic models: the weights of Wan and van der Merwe,
// exact recovery of linear models in one step for any alpha, convergence of the iterated
// update on a nonlinear model, and the refusals.
#include <gtest/gtest.h>

#include <cmath>

#include "heart/calibrate/unscented.h"
#include "heart/core/error.h"

namespace heart::calibrate {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

template <class F>
MatrixXd evaluate(const MatrixXd& sigma, F model) {
  MatrixXd Z(model(VectorXd(sigma.col(0))).size(), sigma.cols());
  for (Eigen::Index j = 0; j < sigma.cols(); ++j) Z.col(j) = model(VectorXd(sigma.col(j)));
  return Z;
}

TEST(UtWeights, MatchWanAndVanDerMerwe) {
  // The paper's setting: n = 4, alpha = 0.1, beta = 2, kappa = 0.
  const UtWeights w = ut_weights(4, {0.1, 2, 0});
  EXPECT_NEAR(w.lambda, -3.96, 1e-12);
  EXPECT_NEAR(w.gamma, 0.2, 1e-12);
  EXPECT_NEAR(w.wm0, -99, 1e-9);
  EXPECT_NEAR(w.wc0, -96.01, 1e-9);
  EXPECT_NEAR(w.wi, 12.5, 1e-9);
  double sum = w.wm0;
  for (int j = 1; j <= 8; ++j) sum += w.wm(j);
  EXPECT_NEAR(sum, 1, 1e-12);
  // The SVD design over 16 parameters: the same centre weight, Wi = 1 / (2 * 0.16).
  const UtWeights w16 = ut_weights(16, {0.1, 2, 0});
  EXPECT_NEAR(w16.wm0, -99, 1e-9);
  EXPECT_NEAR(w16.wi, 3.125, 1e-9);
  // alpha = 1, kappa = 0: lambda = 0, the unscaled transform's weights.
  const UtWeights w1 = ut_weights(3, {1, 0, 0});
  EXPECT_NEAR(w1.wm0, 0, 1e-12);
  EXPECT_NEAR(w1.wi, 1.0 / 6, 1e-12);
  EXPECT_THROW(ut_weights(4, {0, 2, 0}), InputError);
  EXPECT_THROW(ut_weights(0, {0.1, 2, 0}), InputError);
}

TEST(UtUpdate, RecoversALinearModelInOneStepForAnyAlpha) {
  MatrixXd A(3, 3);
  A << 2.0, -0.5, 0.3, 0.4, 1.5, -0.2, -0.3, 0.8, 1.1;
  const VectorXd b = VectorXd::LinSpaced(3, 1, 3);
  const VectorXd truth = (VectorXd(3) << 0.7, -1.2, 0.4).finished();
  const VectorXd z_obs = A * truth + b;
  auto model = [&](const VectorXd& x) { return VectorXd(A * x + b); };
  const VectorXd theta0 = VectorXd::Zero(3);
  MatrixXd C = VectorXd::Constant(3, 0.25).asDiagonal();
  C(0, 1) = C(1, 0) = 0.05;  // correlated prior: the Cholesky factor, not only the diagonal
  for (double alpha : {0.01, 0.1, 0.5, 1.0})
    for (UpdateForm form : {UpdateForm::paper, UpdateForm::centred}) {
      const UtWeights w = ut_weights(3, {alpha, 2, 0});
      const MatrixXd s = sigma_points(theta0, C, w);
      UpdateOptions o;
      o.form = form;
      const UtUpdate u = ut_update(s, evaluate(s, model), z_obs, C, w, o);
      EXPECT_LT((u.theta_new - truth).norm(), 1e-9) << "alpha " << alpha;
      EXPECT_LT((u.predicted - z_obs).norm(), 1e-9);
      // The posterior of an exact, square linear model collapses.
      EXPECT_LT(u.posterior.norm(), 1e-9);
    }
}

TEST(UtUpdate, MatchesTheObservationsOfAnUnderdeterminedLinearModel) {
  // Four parameters, three observations (the paper's X4 and Z): the step is the one of
  // smallest prior norm that matches Z_obs.
  MatrixXd A(3, 4);
  A << 1, 2, 0, -1, 0, 1, 3, 1, 2, 0, 1, 1;
  const VectorXd z_obs = (VectorXd(3) << 1, -2, 0.5).finished();
  const MatrixXd C = (VectorXd(4) << 1, 0.5, 2, 0.3).finished().asDiagonal();
  const UtWeights w = ut_weights(4, {0.1, 2, 0});
  const MatrixXd s = sigma_points(VectorXd::Zero(4), C, w);
  const UtUpdate u = ut_update(s, evaluate(s, [&](const VectorXd& x) { return VectorXd(A * x); }),
                               z_obs, C, w, {});
  EXPECT_LT((A * u.theta_new - z_obs).norm(), 1e-9);
  const VectorXd minimal = C * A.transpose() * (A * C * A.transpose()).ldlt().solve(z_obs);
  EXPECT_LT((u.theta_new - minimal).norm(), 1e-9);
}

TEST(UtUpdate, IteratedCentredFormConvergesOnANonlinearModel) {
  // Z = exp(M theta): the observations of a power law in the parameters (theta = ln x).
  MatrixXd M(2, 2);
  M << 1.0, 0.4, -0.3, 0.8;
  auto model = [&](const VectorXd& t) { return VectorXd((M * t).array().exp()); };
  const VectorXd truth = (VectorXd(2) << 0.6, -0.5).finished();
  const VectorXd z_obs = model(truth);
  auto error = [&](const VectorXd& t) {
    return ((model(t) - z_obs).array() / z_obs.array()).abs().maxCoeff();
  };
  VectorXd sd = VectorXd::Constant(2, 0.5);
  for (UpdateForm form : {UpdateForm::centred, UpdateForm::paper}) {
    VectorXd theta = VectorXd::Zero(2);
    std::vector<double> errors = {error(theta)};
    VectorXd s_d = sd;
    for (int it = 0; it < 5; ++it) {
      const MatrixXd C = s_d.array().square().matrix().asDiagonal();
      const UtWeights w = ut_weights(2, {0.1, 2, 0});
      const MatrixXd s = sigma_points(theta, C, w);
      UpdateOptions o;
      o.form = form;
      const UtUpdate u = ut_update(s, evaluate(s, model), z_obs, C, w, o);
      theta = u.theta_new;
      errors.push_back(error(theta));
      s_d *= std::clamp(u.step_norm, 0.1, 1.0);
    }
    if (form == UpdateForm::centred) {
      // Gauss-Newton: quadratic once close (measured 0.786, 0.151, 9.6e-3, 4.7e-5, 1.2e-9).
      EXPECT_LT(errors[1], 0.25 * errors[0]);
      EXPECT_LT(errors[3], 1e-4);
      EXPECT_LT(errors[4], 1e-8);
    } else {
      // The paper's form steps to the prior mean of Z, biased by the curvature times the
      // spread; it converges only as the spread shrinks (measured 0.786, 0.064, 0.108, 0.013,
      // 7.9e-3, 4.9e-5).
      EXPECT_GT(errors[4], 1e-4);
      EXPECT_LT(errors[5], 1e-3 * errors[0]);
    }
  }
}

TEST(UtUpdate, MultiFidelityAimsAtTheFineModel) {
  // The coarse model has the fine one's Jacobian and an offset: with the fine model's centre
  // run, one step makes the fine model match; without it, the coarse one.
  MatrixXd A(2, 2);
  A << 1.0, 0.3, -0.2, 0.9;
  const VectorXd offset = (VectorXd(2) << 0.4, -0.25).finished();
  auto fine = [&](const VectorXd& x) { return VectorXd(A * x); };
  auto coarse = [&](const VectorXd& x) { return VectorXd(A * x + offset); };
  const VectorXd z_obs = (VectorXd(2) << 0.5, 0.7).finished();
  const MatrixXd C = MatrixXd::Identity(2, 2);
  for (UpdateForm form : {UpdateForm::centred, UpdateForm::paper}) {
    const UtWeights w = ut_weights(2, {0.1, 2, 0});
    const MatrixXd s = sigma_points(VectorXd::Zero(2), C, w);
    UpdateOptions o;
    o.form = form;
    o.fine_centre = fine(VectorXd(s.col(0)));
    const UtUpdate u = ut_update(s, evaluate(s, coarse), z_obs, C, w, o);
    EXPECT_LT((fine(u.theta_new) - z_obs).norm(), 1e-9);
    EXPECT_LT((u.predicted - z_obs).norm(), 1e-9);
    o.fine_centre.resize(0);
    const UtUpdate c = ut_update(s, evaluate(s, coarse), z_obs, C, w, o);
    EXPECT_LT((coarse(c.theta_new) - z_obs).norm(), 1e-9);
  }
}

TEST(UtUpdate, BroydenCorrectsACoarseJacobianThatMissesTheFineOne) {
  // The fine model is 1.5 times as sensitive as the coarse one. Without the correction the
  // iterates oscillate about the answer (fine Z at 1.5, then 0.75 of Z_obs); with it, the
  // second step lands.
  MatrixXd A(2, 2);
  A << 1.0, 0.3, -0.2, 0.9;
  auto coarse = [&](const VectorXd& x) { return VectorXd(A * x); };
  auto fine = [&](const VectorXd& x) { return VectorXd(1.5 * A * x); };
  const VectorXd z_obs = (VectorXd(2) << 0.5, 0.7).finished();
  const MatrixXd C = MatrixXd::Identity(2, 2);
  const UtWeights w = ut_weights(2, {0.1, 2, 0});
  auto step = [&](const VectorXd& theta, const VectorXd& prev_theta) {
    const MatrixXd s = sigma_points(theta, C, w);
    UpdateOptions o;
    o.form = UpdateForm::centred;
    o.fine_centre = fine(theta);
    if (prev_theta.size()) {
      o.previous_theta = prev_theta;
      o.previous_fine = fine(prev_theta);
    }
    return ut_update(s, evaluate(s, coarse), z_obs, C, w, o);
  };
  const VectorXd t0 = VectorXd::Zero(2);
  const VectorXd t1 = step(t0, VectorXd()).theta_new;
  EXPECT_LT((fine(t1) - 1.5 * z_obs).norm(), 1e-9);
  const UtUpdate u2 = step(t1, t0);
  EXPECT_NEAR(u2.secant_mismatch, 1.0 / 3, 1e-9);
  EXPECT_LT((fine(u2.theta_new) - z_obs).norm(), 1e-9);
  const VectorXd uncorrected = step(t1, VectorXd()).theta_new;
  EXPECT_LT((fine(uncorrected) - 0.75 * z_obs).norm(), 1e-9);
}

TEST(UtUpdate, DampingAndStepLimitShortenTheStep) {
  MatrixXd A = MatrixXd::Identity(2, 2);
  const VectorXd z_obs = (VectorXd(2) << 3, -4).finished();
  const MatrixXd C = MatrixXd::Identity(2, 2);
  const UtWeights w = ut_weights(2, {0.1, 2, 0});
  const MatrixXd s = sigma_points(VectorXd::Zero(2), C, w);
  const MatrixXd Z = evaluate(s, [&](const VectorXd& x) { return VectorXd(A * x); });
  UpdateOptions limited;
  limited.max_step = 1;
  const UtUpdate a = ut_update(s, Z, z_obs, C, w, limited);
  EXPECT_TRUE(a.step_limited);
  EXPECT_NEAR(a.step.norm(), 1, 1e-12);
  EXPECT_NEAR(a.step_norm, 5, 1e-9);
  UpdateOptions damped;
  damped.damping = 1;  // Czz doubled: half the step
  const UtUpdate d = ut_update(s, Z, z_obs, C, w, damped);
  EXPECT_NEAR(d.step.norm(), 2.5, 1e-9);
}

TEST(UtUpdate, RefusesUninformativeObservationsAndMissingRuns) {
  const MatrixXd C = MatrixXd::Identity(2, 2);
  const UtWeights w = ut_weights(2, {0.1, 2, 0});
  const MatrixXd s = sigma_points(VectorXd::Zero(2), C, w);
  // Observations that do not move with the parameters: Cov(Z,Z) = 0.
  const MatrixXd flat = MatrixXd::Constant(2, 5, 1.0);
  EXPECT_THROW(ut_update(s, flat, VectorXd::Ones(2), C, w, {}), InputError);
  // Two identical observations: singular without noise, usable with it.
  MatrixXd twice(2, 5);
  twice.row(0) = s.row(0);
  twice.row(1) = s.row(0);
  EXPECT_THROW(ut_update(s, twice, VectorXd::Ones(2), C, w, {}), InputError);
  UpdateOptions noisy;
  noisy.noise_sd = VectorXd::Constant(2, 0.01);
  const UtUpdate u = ut_update(s, twice, VectorXd::Ones(2), C, w, noisy);
  EXPECT_GT(u.condition, 10);
  // Fewer runs than 2n+1.
  EXPECT_THROW(ut_update(s.leftCols(4), twice.leftCols(4), VectorXd::Ones(2), C, w, {}),
               InputError);
}

}  // namespace
}  // namespace heart::calibrate
