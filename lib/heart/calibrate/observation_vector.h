#pragma once
// The observation vector Z a sweep or calibration compares: named quantities of the observed
// volume curve (V_min, q_max, q_min, EDV, ESV, EF, and P_max where pressures are given) per
// ventricle, and the same quantities of a simulated beat taken exactly as the data's.
//
// A simulated curve (heart-simulate's curves.csv, finely stepped) is first shifted in time by
// the periodic shift that best aligns its volumes with the observed ones (least squares over
// one period; the LV's when both are observed), then sampled at the observed frame times and
// differentiated as the data are (periodic central differences, or the same Fourier fit).
#include <Eigen/Dense>

#include <optional>
#include <string>
#include <vector>

#include "heart/io/csv.h"
#include "heart/observe/curve.h"

namespace heart::calibrate {

struct ObservationKey {
  std::string ventricle;  // LV or RV
  std::string quantity;   // V_min, q_max, q_min, EDV, ESV, EF, P_max
  std::string name() const { return ventricle + "." + quantity; }
  std::string unit() const;  // mL, mL/s, %, kPa
  // As heart-observe names its columns: LV_V_min_mL, LV_q_max_mL_s, LV_EF_pct, LV_P_max_kPa.
  std::string column() const;
};

// "LV.V_min,LV.q_max,LV.q_min" (the paper's Z, the default); InputError for an unknown name.
std::vector<ObservationKey> parse_observation_keys(const std::string& list);

struct ObservedCurves {
  std::string source;
  double period = 0;
  std::vector<double> t;         // frame times, s
  io::Table table;               // as read
  std::optional<int> harmonics;  // differentiate by a Fourier fit of this many harmonics
};

// The observed table (volumes.csv: t_s, V_LV_mL, ...): one beat at evenly spaced frames. The
// period is `period` if given, else the frames' spacing times their number. InputError when
// a column the keys need is missing, or the frames disagree with the period.
ObservedCurves read_observed(const std::filesystem::path& path, std::optional<double> period,
                             std::optional<int> harmonics);

// No data, only its frames: n frames over one period from t = 0 (a sweep's runs are sampled
// as images would be, without a time shift).
ObservedCurves frame_grid(double period, int frames);

// Every observation of both ventricles (V_min, q_max, q_min, EDV, ESV, EF, P_max).
std::vector<ObservationKey> all_observation_keys();

Eigen::VectorXd observed_values(const ObservedCurves& data,
                                const std::vector<ObservationKey>& keys);

struct SimulatedObservations {
  Eigen::VectorXd z;
  double shift_s = 0;  // the simulation delayed by shift_s matches the data best
  io::Table aligned;   // t_s and the simulated columns at the data's frames, shifted
};

// shift: align in time first (else the simulation's own t = 0 is the data's first frame).
SimulatedObservations simulated_values(const io::Table& curves, const ObservedCurves& data,
                                       const std::vector<ObservationKey>& keys, bool shift);

}  // namespace heart::calibrate
