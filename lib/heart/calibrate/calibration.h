#pragma once
// One Unscented Transform iteration on a study folder of sigma-point runs: the runs'
// observations, the update of eq. 7, the files it leaves, and the next iteration's design.
//
// Files an update writes into the study folder:
//   observations.csv          run, shift_s and every observation of each run
//   update.csv                parameter, unit, x0, x_new, prior and posterior sd (in theta)
//   update_observations.csv   observation, unit, observed, centre run (on the fine mesh when
//                             multi-fidelity), UT mean, linearised prediction at X_new, the
//                             centre run's error in %
//   posterior_correlation.csv the calibrated parameters' posterior correlation
//   update.yaml               what the next iteration starts from (theta_new, its spread)
// and the complete calibrated parameter set (params_new.yaml by default).
#include <Eigen/Dense>

#include <filesystem>
#include <string>
#include <vector>

#include "heart/calibrate/design.h"
#include "heart/calibrate/observation_vector.h"
#include "heart/calibrate/unscented.h"

namespace heart::calibrate {

struct RunObservations {
  Eigen::MatrixXd Z;            // m x runs
  std::vector<double> shift_s;  // per run
};

// Every run's observations; InputError listing the failed or missing runs.
RunObservations observe_runs(const std::filesystem::path& folder, const Study& study,
                             const ObservedCurves& data, const std::vector<ObservationKey>& keys,
                             bool shift);

// Relative errors (%) of z against z_obs.
Eigen::VectorXd relative_errors_pct(const Eigen::VectorXd& z, const Eigen::VectorXd& z_obs);

enum class SpreadPolicy { follow, fixed };

struct IterationOptions {
  UpdateOptions update;
  std::filesystem::path fine_centre;  // multi-fidelity: the centre's run folder on the fine mesh
  // and the previous iteration's study folder (its fine/ run and base), for the Broyden
  // correction of the coarse Jacobian
  std::filesystem::path previous;
  bool shift = true;
  double tolerance_pct = 0;  // the centre run within this of every observation: converged
  SpreadPolicy spread = SpreadPolicy::follow;
  double spread_factor = 0.5;  // fixed: the next sd is this times the last
};

struct IterationResult {
  UtUpdate update;
  RunObservations runs;
  Eigen::VectorXd z_obs, z_centre, centre_error_pct;  // the fine centre's when there is one
  bool converged = false;  // the centre already matched: X_new is the centre
  Eigen::VectorXd sd_next;
  io::Parameters params_new;
  std::vector<std::string> clipped;
  explicit IterationResult(const io::ParameterSchema& s) : params_new(s) {}
};

// The sigma points are rebuilt from design.yaml and base.yaml and must match design.csv.
IterationResult ut_iteration(const std::filesystem::path& folder, const Study& study,
                             const ObservedCurves& data, const std::vector<ObservationKey>& keys,
                             const IterationOptions& options);

void write_iteration(const std::filesystem::path& folder, const Study& study,
                     const std::vector<ObservationKey>& keys, const IterationResult& r,
                     const std::filesystem::path& params_out, cli::OutputFiles& out);

// One run against the data: its observations after the time shift, the observed ones and
// the relative errors. `run` is a run folder (InputError with its status when it has no
// curves) or a curves file.
struct RunErrors {
  std::vector<ObservationKey> keys;
  SimulatedObservations sim;
  Eigen::VectorXd z_obs, error_pct;
  io::Table table() const;  // observation,observed,simulated,error_pct and time_shift_s
};
RunErrors run_errors(const std::filesystem::path& run, const ObservedCurves& data,
                     const std::vector<ObservationKey>& keys, bool shift);

// keys, then EDV, ESV and EF of each ventricle the data have, where keys lack them (the
// verification's table, as the paper's Table 3 and the ejection fraction).
std::vector<ObservationKey> with_volume_summaries(std::vector<ObservationKey> keys,
                                                  const ObservedCurves& data);

// The next iteration's design from a folder that write_iteration has filled.
Study next_study(const std::filesystem::path& previous, const io::ParameterSchema& schema);

}  // namespace heart::calibrate
