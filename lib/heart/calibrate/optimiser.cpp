#include "heart/calibrate/optimiser.h"

#include <spdlog/spdlog.h>

#include <nlopt.hpp>

#include <cmath>

#include "heart/calibrate/calibration.h"
#include "heart/core/error.h"

namespace heart::calibrate {

FitResult fit_observations(const ParameterSpace& space, const io::Parameters& base,
                           const ObservedCurves& data, const std::vector<ObservationKey>& keys,
                           const FitOptions& options, const Simulate& simulate) {
  const auto n = static_cast<unsigned>(space.size());
  const Eigen::VectorXd theta0 = space.theta(base), sd = space.prior_sd();
  const Eigen::VectorXd z_obs = observed_values(data, keys);
  nlopt::algorithm algorithm;
  if (options.method == "bobyqa")
    algorithm = nlopt::LN_BOBYQA;
  else if (options.method == "neldermead")
    algorithm = nlopt::LN_NELDERMEAD;
  else
    fail_input("--method '{}' (expected bobyqa or neldermead)", options.method);
  if (options.max_evaluations < 1) fail_input("--max-evals must be at least 1");
  nlopt::opt opt(algorithm, n);
  // u = (theta - theta0) / sd, bounded by each parameter's range.
  std::vector<double> lo(n), hi(n), u(n, 0.0);
  for (unsigned i = 0; i < n; ++i) {
    lo[i] = (space[i].to_theta(space[i].lo) - theta0[i]) / sd[i];
    hi[i] = (space[i].to_theta(space[i].hi) - theta0[i]) / sd[i];
    if (!(lo[i] <= 0 && 0 <= hi[i]))
      fail_input("X0's {} lies outside its range {} .. {} {}", space[i].key,
                 space[i].to_unit(space[i].lo), space[i].to_unit(space[i].hi), space[i].unit);
  }
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_initial_step(options.initial_step);
  opt.set_maxeval(options.max_evaluations);
  opt.set_xtol_abs(1e-4);
  FitResult result;
  std::exception_ptr failure;  // NLopt swallows a callback's exceptions: carry it out
  bool met = false;
  std::function<double(const std::vector<double>&)> objective = [&](const std::vector<double>& x) {
    try {
      FitEvaluation e;
      e.theta = theta0;
      for (unsigned i = 0; i < n; ++i) e.theta[i] += sd[i] * x[i];
      const io::Parameters p = space.apply(base, e.theta);
      const io::Table curves = simulate(result.history.size(), p);
      e.z = simulated_values(curves, data, keys, options.shift).z;
      e.error_pct = relative_errors_pct(e.z, z_obs);
      e.objective = (e.error_pct / 100).squaredNorm();
      e.max_error_pct = e.error_pct.cwiseAbs().maxCoeff();
      result.history.push_back(e);
      const std::size_t k = result.history.size() - 1;
      if (e.objective < result.history[result.best].objective) result.best = k;
      spdlog::info("evaluation {}: max error {:.3f}% (best {:.3f}%)", k, e.max_error_pct,
                   result.history[result.best].max_error_pct);
      if (e.max_error_pct <= options.tolerance_pct) {
        met = true;
        opt.force_stop();
      }
      return e.objective;
    } catch (...) {
      failure = std::current_exception();
      opt.force_stop();
      return HUGE_VAL;
    }
  };
  opt.set_min_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* f) {
        return (*static_cast<std::function<double(const std::vector<double>&)>*>(f))(x);
      },
      &objective);
  double value = 0;
  try {
    const nlopt::result r = opt.optimize(u, value);
    result.stop_reason = r == nlopt::MAXEVAL_REACHED ? "evaluation budget" : "NLopt converged";
  } catch (const nlopt::forced_stop&) {
    result.stop_reason = "tolerance met";
  } catch (const nlopt::roundoff_limited&) {
    result.stop_reason = "NLopt: roundoff limited";
  }
  if (failure) std::rethrow_exception(failure);
  if (met) result.stop_reason = "tolerance met";
  if (result.history.empty()) fail_runtime("the optimiser made no evaluation");
  return result;
}

}  // namespace heart::calibrate
