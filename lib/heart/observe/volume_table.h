#pragma once
// volumes.csv: frame,t_s,V_LV_mL,V_RV_mL,q_LV_mL_s,q_RV_mL_s (a ventricle's columns only when
// it is present), and reading any such curve back (heart-simulate's curves.csv too).
#include <optional>
#include <string>
#include <vector>

#include "heart/io/csv.h"
#include "heart/observe/curve.h"

namespace heart {

struct VentricleVolumes {
  std::string name;            // "LV" or "RV"
  std::vector<double> volume;  // m^3, one per time
};

// q by heart::outflow: periodic central differences when period is set.
io::Table volume_table(const std::vector<double>& t, std::optional<double> period,
                       const std::vector<VentricleVolumes>& ventricles);

// Frame times: k * period / n (periodic) or k * dt (periodic over n dt unless non_periodic).
struct FrameTiming {
  std::optional<double> period, dt;
  bool non_periodic = false;
};
// Times and period for n frames; InputError when neither period nor dt is given.
std::pair<std::vector<double>, std::optional<double>> frame_times(const FrameTiming& timing,
                                                                  std::size_t n);

// The curve in column V_<ventricle>_mL against t_s. Periodic unless non_periodic; the period
// is `period` if given (a last sample at t0 + period, repeating the first, is dropped), or
// n times the sampling step for evenly spaced samples.
Curve read_volume_curve(const io::Table& table, const std::string& ventricle,
                        std::optional<double> period, bool non_periodic);

}  // namespace heart
