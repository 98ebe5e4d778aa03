#pragma once
// The baseline users would otherwise reach for: a derivative-free optimiser (NLopt's BOBYQA or
// Nelder-Mead) on the same observations as the UT, from the same X0, in the same coordinates
// (theta scaled by the prior standard deviations, kept inside the parameters' ranges), each
// evaluation one simulation. The objective is the sum of the squared relative errors of the
// observations; the search stops when every error is within the tolerance, or after the
// evaluation budget.
#include <Eigen/Dense>

#include <functional>
#include <string>
#include <vector>

#include "heart/calibrate/observation_vector.h"
#include "heart/calibrate/parameter_space.h"
#include "heart/io/parameters.h"

namespace heart::calibrate {

struct FitOptions {
  std::string method = "bobyqa";  // bobyqa or neldermead
  int max_evaluations = 60;
  double tolerance_pct = 0.5;
  double initial_step = 0.2;  // in prior standard deviations (the UT's gamma at alpha 0.1, n 4)
  bool shift = true;
};

struct FitEvaluation {
  Eigen::VectorXd theta, z, error_pct;
  double objective = 0, max_error_pct = 0;
};

struct FitResult {
  std::vector<FitEvaluation> history;
  std::size_t best = 0;
  std::string stop_reason;
};

// simulate(index, params) runs one beat and returns its curves (RuntimeError when it fails).
using Simulate = std::function<io::Table(std::size_t, const io::Parameters&)>;

FitResult fit_observations(const ParameterSpace& space, const io::Parameters& base,
                           const ObservedCurves& data, const std::vector<ObservationKey>& keys,
                           const FitOptions& options, const Simulate& simulate);

}  // namespace heart::calibrate
