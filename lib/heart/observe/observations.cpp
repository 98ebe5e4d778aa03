#include "heart/observe/observations.h"

#include <algorithm>

#include "heart/core/units.h"

namespace heart {

FlowCurve flow_curve(const Curve& volume, const FlowOptions& options) {
  FlowCurve out;
  out.volume = options.resample_frames ? resample_frames(volume, *options.resample_frames) : volume;
  if (options.harmonics) {
    const FourierSeries f = fit_fourier(out.volume, *options.harmonics);
    for (std::size_t i = 0; i < out.volume.t.size(); ++i) {
      out.volume.v[i] = f.value(out.volume.t[i]);
      out.q.push_back(-f.derivative(out.volume.t[i]));
    }
  } else {
    out.q = outflow(out.volume);
  }
  return out;
}

Observations observe(const FlowCurve& f) {
  Observations o;
  const auto [vmin, vmax] = std::minmax_element(f.volume.v.begin(), f.volume.v.end());
  const auto [qmin, qmax] = std::minmax_element(f.q.begin(), f.q.end());
  o.v_min = *vmin;
  o.q_max = *qmax;
  o.q_min = *qmin;
  o.edv = *vmax;
  o.esv = *vmin;
  o.ef = o.edv > 0 ? (o.edv - o.esv) / o.edv : 0;
  return o;
}

std::vector<NamedValue> named_values(const Observations& o) {
  using units::mL;
  return {{"V_min", "mL", o.v_min / mL},   {"q_max", "mL_s", o.q_max / mL},
          {"q_min", "mL_s", o.q_min / mL}, {"EDV", "mL", o.edv / mL},
          {"ESV", "mL", o.esv / mL},       {"EF", "pct", 100 * o.ef}};
}

}  // namespace heart
