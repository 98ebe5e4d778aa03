#include "heart/observe/volume_table.h"

#include <algorithm>
#include <cmath>

#include "heart/core/error.h"
#include "heart/core/units.h"

namespace heart {

io::Table volume_table(const std::vector<double>& t, std::optional<double> period,
                       const std::vector<VentricleVolumes>& ventricles) {
  io::Table table;
  std::vector<double> frame(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) frame[i] = static_cast<double>(i);
  table.add("frame", frame);
  table.add("t_s", t);
  std::vector<std::vector<double>> flows;
  for (const auto& v : ventricles) {
    std::vector<double> mL(v.volume.size());
    for (std::size_t i = 0; i < mL.size(); ++i) mL[i] = v.volume[i] / units::mL;
    table.add("V_" + v.name + "_mL", mL);
    std::vector<double> q = outflow(Curve{t, v.volume, period});
    for (double& x : q) x /= units::mL;
    flows.push_back(std::move(q));
  }
  for (std::size_t k = 0; k < ventricles.size(); ++k)
    table.add("q_" + ventricles[k].name + "_mL_s", flows[k]);
  return table;
}

std::pair<std::vector<double>, std::optional<double>> frame_times(const FrameTiming& timing,
                                                                  std::size_t n) {
  if (timing.period && timing.dt) fail_input("give --period or --dt, not both");
  if (!timing.period && !timing.dt)
    fail_input(
        "the frame times are unknown: give --period SECONDS (frames evenly spaced over "
        "one beat) or --dt SECONDS");
  const double step = timing.period ? *timing.period / static_cast<double>(n) : *timing.dt;
  if (!(step > 0)) fail_input("--period and --dt must be positive");
  std::vector<double> t(n);
  for (std::size_t k = 0; k < n; ++k) t[k] = static_cast<double>(k) * step;
  std::optional<double> period;
  if (!timing.non_periodic) period = step * static_cast<double>(n);
  return {t, period};
}

Curve read_volume_curve(const io::Table& table, const std::string& ventricle,
                        std::optional<double> period, bool non_periodic) {
  Curve c;
  c.t = table.numbers("t_s");
  c.v = table.numbers("V_" + ventricle + "_mL");
  for (double& v : c.v) v *= units::mL;
  const std::string src = table.source();
  if (c.t.size() < 3) fail_input("{}: {} rows, a volume curve needs at least 3", src, c.t.size());
  if (!non_periodic) {
    const std::size_t n = c.t.size();
    if (period) {
      const double step = (c.t.back() - c.t.front()) / static_cast<double>(n - 1);
      if (std::abs(c.t.back() - c.t.front() - *period) < 1e-3 * step) {
        c.t.pop_back();  // the closing sample of the beat repeats the first
        c.v.pop_back();
      }
      c.period = *period;
    } else {
      std::vector<double> steps;
      for (std::size_t i = 1; i < n; ++i) steps.push_back(c.t[i] - c.t[i - 1]);
      const auto [lo, hi] = std::minmax_element(steps.begin(), steps.end());
      if (*hi - *lo > 1e-3 * *hi)
        fail_input(
            "{}: samples are not evenly spaced in t_s ({} to {} s apart); give --period "
            "or --non-periodic",
            src, *lo, *hi);
      c.period = (c.t.back() - c.t.front()) * static_cast<double>(n) / static_cast<double>(n - 1);
    }
  }
  check_curve(c, src.c_str());
  return c;
}

}  // namespace heart
