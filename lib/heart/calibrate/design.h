#pragma once
// Designs of runs: the parameter sets a sweep or a calibration simulates, kept in a study
// folder that every later step reads back:
//   design.yaml       the design's kind, the varied parameters (ranges, transforms), and for a
//                     sigma-point design the UT settings and the prior standard deviations
//   base.yaml         the complete parameter set the runs start from (X0)
//   design.csv        run, kind, the parameter a one-at-a-time run varies, and every varied
//                     parameter's value with its unit
//   runs/NNN/params.yaml   one complete heart-simulate parameter file per run
#include <Eigen/Dense>

#include <filesystem>
#include <string>
#include <vector>

#include "heart/calibrate/parameter_space.h"
#include "heart/calibrate/unscented.h"
#include "heart/cli/output_files.h"
#include "heart/io/csv.h"
#include "heart/io/parameters.h"

namespace heart::calibrate {

struct DesignRun {
  std::string kind;  // centre, oat, grid, sigma
  int varied = -1;   // one-at-a-time: the index of the varied parameter
  Eigen::VectorXd theta;
};

struct Study {
  std::string kind;  // oat, grid, sigma
  ParameterSpace space;
  io::Parameters base;
  std::vector<DesignRun> runs;
  // sigma designs:
  UtSettings ut;
  Eigen::VectorXd sd;  // prior standard deviations in theta (C_X = diag(sd^2))
  int iteration = 1;

  explicit Study(const io::ParameterSchema& schema) : base(schema) {}
  Eigen::MatrixXd covariance() const { return sd.array().square().matrix().asDiagonal(); }
  Eigen::MatrixXd sigma_matrix() const;  // n x runs, the runs' theta
};

// Run 0 is the base; then each parameter at `levels` values (its own levels when the space
// gives them) evenly spaced in theta over its range, the others at the base.
Study one_at_a_time_design(const ParameterSpace& space, const io::Parameters& base, int levels);

// Every combination of two parameters' levels (Fig. 9); the space must hold exactly two.
Study grid_design(const ParameterSpace& space, const io::Parameters& base, int levels);

// The 2n+1 sigma points of the scaled UT around the base with C_X = diag(sd^2).
Study sigma_design(const ParameterSpace& space, const io::Parameters& base,
                   const Eigen::VectorXd& sd, const UtSettings& ut, int iteration = 1);

// runs/000, runs/001, ...
std::string run_name(std::size_t index);

// Writes the study folder through `out` (atomic: nothing appears until out.commit()). Logs
// each run parameter that had to be clipped into the accepted bounds.
void write_study(const Study& s, const std::filesystem::path& folder, cli::OutputFiles& out);

// Reads design.yaml, base.yaml and design.csv back; InputError naming the file otherwise.
Study read_study(const std::filesystem::path& folder, const io::ParameterSchema& schema);

}  // namespace heart::calibrate
