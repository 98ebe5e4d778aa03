#include "heart/calibrate/collect.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "heart/calibrate/run_results.h"
#include "heart/core/error.h"

namespace heart::calibrate {

Collected collect_runs(const std::filesystem::path& folder, const Study& study) {
  Collected c;
  c.keys = all_observation_keys();
  const int frames = static_cast<int>(std::lround(study.base.si("beat.frames")));
  const ObservedCurves grid = frame_grid(study.base.si("beat.period"), frames > 0 ? frames : 30);
  const auto m = static_cast<Eigen::Index>(c.keys.size());
  c.Z = Eigen::MatrixXd::Constant(m, Eigen::Index(study.runs.size()),
                                  std::numeric_limits<double>::quiet_NaN());
  for (std::size_t j = 0; j < study.runs.size(); ++j) {
    const RunOutcome o = run_outcome(folder / run_name(j));
    c.status.push_back(o.status);
    if (!o.curves) {
      ++c.failed;
      continue;
    }
    // The quantities the run's curves carry (a table without pressures has no P_max).
    std::vector<ObservationKey> present;
    std::vector<Eigen::Index> rows;
    for (std::size_t k = 0; k < c.keys.size(); ++k) {
      const auto& key = c.keys[k];
      if (!o.curves->has("V_" + key.ventricle + "_mL")) continue;
      if (key.quantity == "P_max" && !o.curves->has("P_" + key.ventricle + "_kPa")) continue;
      present.push_back(key);
      rows.push_back(Eigen::Index(k));
    }
    if (present.empty()) continue;
    const Eigen::VectorXd z = simulated_values(*o.curves, grid, present, false).z;
    for (std::size_t k = 0; k < rows.size(); ++k)
      c.Z(rows[k], Eigen::Index(j)) = z[Eigen::Index(k)];
  }
  std::vector<std::string> rows(study.runs.size());
  c.table.set_columns([&] {
    std::vector<std::string> cols = {"run", "status"};
    for (const auto& k : c.keys) cols.push_back(k.column());
    return cols;
  }());
  for (std::size_t j = 0; j < study.runs.size(); ++j) {
    std::vector<std::string> cells = {std::to_string(j), c.status[j]};
    for (Eigen::Index i = 0; i < m; ++i) {
      const double z = c.Z(i, Eigen::Index(j));
      cells.push_back(std::isfinite(z) ? io::format_number(z) : "");
    }
    c.table.add_row(cells);
  }
  return c;
}

Eigen::MatrixXd Collected::rows(const std::vector<ObservationKey>& wanted) const {
  Eigen::MatrixXd out(Eigen::Index(wanted.size()), Z.cols());
  for (std::size_t k = 0; k < wanted.size(); ++k) {
    const auto it = std::find_if(keys.begin(), keys.end(), [&](const ObservationKey& a) {
      return a.name() == wanted[k].name();
    });
    if (it == keys.end()) fail_input("observation {} was not collected", wanted[k].name());
    out.row(Eigen::Index(k)) = Z.row(it - keys.begin());
  }
  return out;
}

Collected read_collected(const std::filesystem::path& path) {
  Collected c;
  c.table = io::read_csv(path);
  c.keys = all_observation_keys();
  c.status = c.table.text("status");
  const auto runs = static_cast<Eigen::Index>(c.status.size());
  c.Z.resize(static_cast<Eigen::Index>(c.keys.size()), runs);
  for (std::size_t i = 0; i < c.keys.size(); ++i) {
    const auto values = c.table.numbers_or_nan(c.keys[i].column());
    for (Eigen::Index j = 0; j < runs; ++j) c.Z(Eigen::Index(i), j) = values[std::size_t(j)];
  }
  for (const auto& s : c.status) c.failed += s != "ok";
  return c;
}

}  // namespace heart::calibrate
