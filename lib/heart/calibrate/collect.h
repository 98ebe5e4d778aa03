#pragma once
// A study's runs gathered into one table: run, status, shift_s and every observation of both
// ventricles at the image frames (the base's beat.period and beat.frames). A run that failed
// or has not run is a row with its status and empty observations, never left out.
#include <Eigen/Dense>

#include <filesystem>
#include <string>
#include <vector>

#include "heart/calibrate/design.h"
#include "heart/calibrate/observation_vector.h"
#include "heart/io/csv.h"

namespace heart::calibrate {

struct Collected {
  std::vector<ObservationKey> keys;
  Eigen::MatrixXd Z;                // keys x runs, NaN where a run has no curves
  std::vector<std::string> status;  // per run
  io::Table table;                  // observations.csv
  int failed = 0;
  // The rows of Z for these observations, in their order (InputError for one not collected).
  Eigen::MatrixXd rows(const std::vector<ObservationKey>& wanted) const;
};

Collected collect_runs(const std::filesystem::path& folder, const Study& study);

// Reads observations.csv back (NaN for empty cells).
Collected read_collected(const std::filesystem::path& path);

}  // namespace heart::calibrate
