#include "heart/report/sweep_figures.h"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "heart/calibrate/run_results.h"
#include "heart/report/gnuplot.h"

namespace heart::report {

using calibrate::Study;

std::vector<std::filesystem::path> oat_figures(const std::filesystem::path& folder,
                                               const Study& study,
                                               const std::filesystem::path& out_dir,
                                               cli::OutputFiles& out) {
  std::vector<std::filesystem::path> written;
  const char* panels[][3] = {{"V_{}_mL", "volume (mL)", ""},
                             {"q_{}_mL_s", "outflow q = -dV/dt (mL/s)", ""},
                             {"P_{}_kPa", "pressure (kPa)", ""}};
  for (std::size_t i = 0; i < study.space.size(); ++i) {
    const auto& v = study.space[i];
    std::vector<std::pair<double, io::Table>> levels;
    for (std::size_t r = 0; r < study.runs.size(); ++r) {
      if (study.runs[r].varied != static_cast<int>(i)) continue;
      const auto o = calibrate::run_outcome(folder / calibrate::run_name(r));
      if (!o.curves) continue;
      levels.emplace_back(v.to_unit(v.to_x(study.runs[r].theta[Eigen::Index(i)])), *o.curves);
    }
    if (levels.empty()) continue;
    std::ostringstream script;
    const auto path = out_dir / ("oat_" + v.key + ".png");
    script << png_output(out.add(path), 1200, 1000);
    for (std::size_t l = 0; l < levels.size(); ++l) {
      const io::Table& t = levels[l].second;
      std::vector<std::vector<double>> rows;
      const auto time = t.numbers("t_s");
      std::vector<std::vector<double>> cols;
      for (const char* side : {"LV", "RV"})
        for (const auto& p : panels)
          cols.push_back(t.has(fmt::format(fmt::runtime(p[0]), side))
                             ? t.numbers(fmt::format(fmt::runtime(p[0]), side))
                             : std::vector<double>(time.size(), NAN));
      for (std::size_t k = 0; k < time.size(); ++k) {
        std::vector<double> row = {time[k]};
        for (const auto& c : cols) row.push_back(c[k]);
        rows.push_back(row);
      }
      script << data_block(fmt::format("L{}", l), rows);
    }
    script << "set multiplot layout 3,2 title '" << v.key << " (" << v.unit
           << "), one at a time, the others at the base'\nset grid\nset key outside right\n";
    for (int p = 0; p < 3; ++p)
      for (int side = 0; side < 2; ++side) {
        script << "set xlabel 't (s)'\nset ylabel '" << (side ? "RV " : "LV ") << panels[p][1]
               << "'\nplot ";
        for (std::size_t l = 0; l < levels.size(); ++l)
          script << (l ? ", " : "") << "$L" << l << " using 1:" << 2 + side * 3 + p
                 << " with lines lw 2 title '" << io::format_number(levels[l].first, 4) << "'";
        script << "\n";
      }
    script << "unset multiplot\n";
    run_gnuplot(script.str(), path.string());
    written.push_back(path);
  }
  return written;
}

std::filesystem::path grid_figure(const Study& study, const calibrate::Collected& c,
                                  const std::filesystem::path& out_dir, cli::OutputFiles& out) {
  const auto path = out_dir / "grid_LV_V_min.png";
  Eigen::Index row = -1;
  for (std::size_t k = 0; k < c.keys.size(); ++k)
    if (c.keys[k].name() == "LV.V_min") row = Eigen::Index(k);
  std::vector<std::vector<double>> rows;
  double last_x = NAN;
  for (std::size_t r = 0; r < study.runs.size(); ++r) {
    const double x = study.space[0].to_unit(study.space[0].to_x(study.runs[r].theta[0]));
    const double y = study.space[1].to_unit(study.space[1].to_x(study.runs[r].theta[1]));
    if (!std::isnan(last_x) && x != last_x) rows.push_back({});  // gnuplot's scan separator
    last_x = x;
    rows.push_back({x, y, c.Z(row, Eigen::Index(r))});
  }
  std::ostringstream script;
  script << png_output(out.add(path), 900, 750) << data_block("G", rows)
         << "set title 'LV V_min (mL)'\nset xlabel '" << study.space[0].key << " ("
         << study.space[0].unit << ")'\nset ylabel '" << study.space[1].key << " ("
         << study.space[1].unit << ")'\nset view map\nset pm3d map interpolate 4,4\n"
         << "set palette rgbformulae 33,13,10\nsplot $G using 1:2:3 with pm3d notitle, "
            "$G using 1:2:3 with points pt 7 ps 0.6 lc rgb 'black' nocontour notitle\n";
  run_gnuplot(script.str(), path.string());
  return path;
}

}  // namespace heart::report
