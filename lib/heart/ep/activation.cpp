#include "heart/ep/activation.h"

#include <algorithm>
#include <map>

#include "heart/core/error.h"
#include "heart/core/stopwatch.h"
#include "heart/core/units.h"

namespace heart {
namespace {

int tag_of(const std::string& s, const std::string& source, int line) {
  static const std::map<std::string, int> names = {{"1", 1}, {"lv", 1},  {"2", 2}, {"rv", 2},
                                                   {"3", 3}, {"epi", 3}, {"4", 4}, {"base", 4}};
  auto it = names.find(s);
  if (it == names.end())
    fail_input("{}:{}: region '{}' is not 1/lv, 2/rv, 3/epi or 4/base", source, line, s);
  return it->second;
}

std::vector<Eigen::Vector3d> fibres_of(const TetMesh& mesh, bool needed,
                                       const std::string& source) {
  std::vector<Eigen::Vector3d> f;
  auto it = mesh.cell_data.find("fibre");
  if (it == mesh.cell_data.end()) {
    if (needed)
      fail_input(
          "{}: no cell array 'fibre', which an anisotropic medium (r < 1) needs; run heart-fibres "
          "first",
          source);
    return f;
  }
  const DataArray& a = require_array(mesh.cell_data, "fibre", 3, mesh.tets.size(), source);
  for (std::size_t c = 0; c < mesh.tets.size(); ++c) {
    Eigen::Vector3d v(a.values[3 * c], a.values[3 * c + 1], a.values[3 * c + 2]);
    if (!(v.norm() > 0)) fail_input("{}: fibre of cell {} is zero", source, c);
    f.push_back(v.normalized());
  }
  return f;
}

}  // namespace

Onsets read_onsets(const std::filesystem::path& path) {
  const io::Table t = io::read_csv(path);
  Onsets o;
  const auto times = t.numbers("t_ms");
  if (t.has("region")) {
    const auto& r = t.text("region");
    for (std::size_t i = 0; i < r.size(); ++i)
      o.regions.emplace_back(tag_of(r[i], path.string(), static_cast<int>(i) + 2),
                             times[i] * units::ms);
  } else if (t.has("x_mm")) {
    const auto x = t.numbers("x_mm"), y = t.numbers("y_mm"), z = t.numbers("z_mm");
    for (std::size_t i = 0; i < x.size(); ++i)
      o.points.emplace_back(Eigen::Vector3d(x[i], y[i], z[i]) * units::mm, times[i] * units::ms);
  } else {
    fail_input("{}: expected columns x_mm,y_mm,z_mm,t_ms or region,t_ms", path.string());
  }
  if (o.points.empty() && o.regions.empty()) fail_input("{}: no onsets", path.string());
  return o;
}

Activation activate(const TetMesh& mesh, const SurfaceMesh* surfaces, const Onsets& onsets,
                    const EikonalMedium& medium, const Restitution& r, const std::string& source) {
  const EikonalSolver solver(mesh, fibres_of(mesh, medium.anisotropy < 1, source), medium);
  EikonalSeeds prescribed;
  for (const auto& [p, t] : onsets.points) prescribed.append(solver.point_onset(p, t));
  if (!onsets.regions.empty()) {
    if (!surfaces) fail_input("region onsets need --surfaces");
    for (const auto& [region, t] : onsets.regions) {
      const auto nodes =
          unique_nodes(tagged_mesh_triangles(*surfaces, region, mesh.points.cols(), "surfaces"));
      if (nodes.empty())
        fail_input("surfaces: no triangles with tag {} for the onset region", region);
      for (int v : nodes) prescribed.add_node(v, t);
    }
  }
  Activation a;
  const Stopwatch start;
  a.depolarisation = solver.solve(prescribed);
  a.solve_seconds = start.seconds();
  a.local_solves = solver.updates();
  a.apd = restitution_apd(r.apd_max, r.tau, r.period, &a.restitution_beats);
  a.repolarisation = a.depolarisation;
  for (double& t : a.repolarisation) t += a.apd;
  return a;
}

io::Table activation_summary(const Activation& a, const SurfaceMesh* surfaces) {
  using units::ms;
  const auto [lo, hi] = std::minmax_element(a.depolarisation.begin(), a.depolarisation.end());
  double mean = 0;
  for (double t : a.depolarisation) mean += t;
  mean /= static_cast<double>(a.depolarisation.size());
  std::vector<std::pair<std::string, double>> rows = {
      {"first_activation_ms", *lo / ms},
      {"last_activation_ms", *hi / ms},
      {"total_activation_ms", (*hi - *lo) / ms},
      {"mean_activation_ms", mean / ms},
      {"APD_ms", a.apd / ms},
      {"restitution_beats", double(a.restitution_beats)}};
  if (surfaces && surfaces->cell_data.count("tag") && surfaces->point_data.count("mesh_point_id")) {
    const auto n = static_cast<Eigen::Index>(a.depolarisation.size());
    for (const auto& [value, name] :
         {std::pair{1, "LV_endo"}, std::pair{2, "RV_endo"}, std::pair{3, "epi"}}) {
      const auto nodes = unique_nodes(tagged_mesh_triangles(*surfaces, value, n, "surfaces"));
      if (nodes.empty()) continue;
      double m = 0;
      for (int v : nodes) m += a.depolarisation[v];
      rows.emplace_back(std::string("mean_activation_") + name + "_ms", m / nodes.size() / ms);
    }
  }
  return io::quantity_table(rows);
}

}  // namespace heart
