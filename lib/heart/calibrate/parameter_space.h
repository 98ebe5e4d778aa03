#pragma once
// The parameters a sweep or a calibration varies, and the coordinates it varies them in.
//
// Each varied parameter is a dotted key of the beat schema with a range (the paper's Table 1
// range unless the space file gives another). The calibration works in coordinates theta:
// theta = ln x for a parameter whose range is positive (the default: a step can never leave
// the positive axis, and equal steps are equal relative changes, as the normalised
// sensitivities d ln Z / d ln X are), theta = x otherwise (a range that starts at 0, such as
// active.alpha). The prior standard deviation is half the range in those coordinates, so
// C_X = diag(sd^2) is the paper's "covariance from the minimal and maximal values".
#include <Eigen/Dense>

#include <filesystem>
#include <string>
#include <vector>

#include "heart/io/parameters.h"

namespace heart::calibrate {

enum class Transform { linear, log };

struct VariedParameter {
  std::string key, unit;    // schema key and unit (for files)
  double lo = 0, hi = 0;    // SI, the explored range
  double min = 0, max = 0;  // SI, what the model accepts (schema bounds)
  int levels = 0;           // one-at-a-time levels (0: the design's default)
  Transform transform = Transform::log;

  double to_theta(double x) const;
  double to_x(double theta) const;
  double prior_sd() const;          // half the range in theta
  double to_unit(double si) const;  // SI -> the schema unit
};

class ParameterSpace {
 public:
  ParameterSpace() = default;
  explicit ParameterSpace(std::vector<VariedParameter> p) : params_(std::move(p)) {}
  std::size_t size() const { return params_.size(); }
  const VariedParameter& operator[](std::size_t i) const { return params_[i]; }
  const std::vector<VariedParameter>& parameters() const { return params_; }

  Eigen::VectorXd theta(const io::Parameters& p) const;
  Eigen::VectorXd prior_sd() const;
  // A copy of base with the varied parameters at theta; each is clipped into its accepted
  // bounds (clipped names the ones that were, for the log).
  io::Parameters apply(const io::Parameters& base, const Eigen::VectorXd& theta,
                       std::vector<std::string>* clipped = nullptr) const;

 private:
  std::vector<VariedParameter> params_;
};

// The parameters named by keys (comma-separated list of schema keys), each with the schema's
// sweep range; InputError for an unknown key, a key without a range, or a repeated key.
ParameterSpace space_from_keys(const std::string& keys, const io::ParameterSchema& schema);

// Every schema parameter that has a sweep range (the paper's 14 of Table 1 plus the
// isovolumetric leaks).
ParameterSpace space_with_all_ranges(const io::ParameterSchema& schema);

// A space file (YAML): one entry per parameter, in order, each optionally with its own range
// and levels, values with units:
//   parameters:
//     active.sigma0: {range: [4 MPa, 10 MPa], levels: 5}
//     passive.K: {}
//     active.alpha: {range: [0, 0.8], transform: linear}
// InputError naming the file, line and key for anything else.
// study: the file is a study's design.yaml, which also holds kind, ut, iteration and per
// parameter sd (read by read_study).
ParameterSpace read_space(const std::filesystem::path& path, const io::ParameterSchema& schema,
                          bool study = false);

}  // namespace heart::calibrate
