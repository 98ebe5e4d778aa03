#pragma once
// The observations the calibration matches (paper, section 2.4): V_min, q_max, q_min of a
// ventricle's volume curve, with q = -dV/dt, plus EDV, ESV and EF.
#include <optional>
#include <string>
#include <vector>

#include "heart/observe/curve.h"

namespace heart {

struct FlowOptions {
  std::optional<int> resample_frames;  // sample a fine curve at n image frames first
  std::optional<int> harmonics;        // differentiate a least-squares Fourier fit
};

struct FlowCurve {
  Curve volume;           // as sampled (and smoothed, with harmonics)
  std::vector<double> q;  // -dV/dt at the same times
};

FlowCurve flow_curve(const Curve& volume, const FlowOptions& options);

struct Observations {
  double v_min = 0, q_max = 0, q_min = 0;  // m^3, m^3/s
  double edv = 0, esv = 0, ef = 0;         // EDV = max V, ESV = min V, EF = (EDV - ESV) / EDV
};

Observations observe(const FlowCurve& f);

struct NamedValue {
  std::string name, unit;  // column name is name + "_" + unit: V_min_mL, q_max_mL_s, EF_pct
  double value;            // in that unit
};
// V_min, q_max, q_min, EDV, ESV, EF in file units, in column order.
std::vector<NamedValue> named_values(const Observations& o);

}  // namespace heart
