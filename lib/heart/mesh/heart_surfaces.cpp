#include "heart/mesh/heart_surfaces.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <unordered_map>
#include <cmath>
#include <sstream>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/csv.h"
#include "heart/io/vtk_files.h"
#include "heart/mesh/surface_repair.h"
#include "heart/mesh/tet_mesh_ops.h"

namespace heart {

const char* valve_name(int v) {
  switch (v) {
    case kMitral: return "mitral";
    case kAortic: return "aortic";
    case kTricuspid: return "tricuspid";
    case kPulmonary: return "pulmonary";
    default: return "none";
  }
}

HeartLabels parse_labels(const std::string& text) {
  HeartLabels l;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto eq = item.find('=');
    int value = -1;
    try {
      if (eq != std::string::npos) value = std::stoi(item.substr(eq + 1));
    } catch (const std::exception&) {
    }
    const std::string key = eq == std::string::npos ? item : item.substr(0, eq);
    if (value < 1 || value > 255 || (key != "myo" && key != "lv" && key != "rv"))
      fail_input("--labels: '{}' is not myo=N, lv=N or rv=N with N in 1..255", item);
    (key == "myo" ? l.myocardium : key == "lv" ? l.lv : l.rv) = value;
  }
  if (l.myocardium == l.lv || l.myocardium == l.rv || l.lv == l.rv)
    fail_input("--labels: myo, lv and rv need three different values");
  return l;
}

std::vector<ValveLandmark> read_landmarks(const std::filesystem::path& path) {
  const io::Table t = io::read_csv(path);
  const auto& names = t.text("valve");
  const auto x = t.numbers("x_mm"), y = t.numbers("y_mm"), z = t.numbers("z_mm");
  std::vector<ValveLandmark> out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    int v = kNoValve;
    for (int k = kMitral; k <= kPulmonary; ++k)
      if (names[i] == valve_name(k)) v = k;
    if (v == kNoValve)
      fail_input("{}: row {}: valve '{}' is not mitral, aortic, tricuspid or pulmonary",
                 path.string(), i + 1, names[i]);
    out.push_back({v, Eigen::Vector3d(x[i], y[i], z[i]) * units::mm});
  }
  return out;
}

namespace {

std::vector<ValveRing> rings_of(const Points& x, const std::vector<Triangle>& faces,
                                const char* name, const std::string& source) {
  RepairedSurface r = repair_surface(x, faces, 0.0, fmt::format("{} ({} endocardium)", source, name));
  if (r.cavity.rings.empty())
    fail_input("{}: the {} endocardium has no opening: each ventricle needs its valve openings "
               "(the blood pool must reach the outside there)",
               source, name);
  std::vector<ValveRing> out;
  for (auto& ring : r.cavity.rings) {
    ValveRing v{kNoValve, ring, 0, Eigen::Vector3d::Zero()};
    for (int n : ring) v.centre += x.col(n);
    v.centre /= static_cast<double>(ring.size());
    Eigen::Vector3d area = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < ring.size(); ++k)
      area += (x.col(ring[k]) - v.centre).cross(x.col(ring[(k + 1) % ring.size()]) - v.centre) / 2;
    v.area = area.norm();
    out.push_back(std::move(v));
  }
  if (out.size() > 2) {
    std::string areas;
    for (const auto& v : out) areas += fmt::format(" {:.1f}", v.area / (units::mm * units::mm));
    fail_input("{}: the {} endocardium has {} openings (areas{} mm^2), expected the two valves; "
               "a thin wall may be perforated: seal it in the label map",
               source, name, out.size(), areas);
  }
  std::sort(out.begin(), out.end(), [](const ValveRing& a, const ValveRing& b) { return a.area > b.area; });
  return out;
}

void assign_valves(std::vector<ValveRing>& rings, int inflow, int outflow,
                   const std::vector<ValveLandmark>& landmarks) {
  std::vector<const ValveLandmark*> mine;
  for (const auto& l : landmarks)
    if (l.valve == inflow || l.valve == outflow) mine.push_back(&l);
  for (std::size_t i = 0; i < rings.size(); ++i) {
    rings[i].valve = i == 0 ? inflow : outflow;  // by size
    if (mine.empty()) continue;
    const ValveLandmark* best = mine.front();
    for (const auto* l : mine)
      if ((l->position - rings[i].centre).norm() < (best->position - rings[i].centre).norm()) best = l;
    rings[i].valve = best->valve;
  }
  if (rings.size() == 2 && rings[0].valve == rings[1].valve)
    fail_input("the landmarks give both openings of a ventricle the {} valve", valve_name(rings[0].valve));
}

}  // namespace

HeartSurfaces tag_heart_surfaces(const LabelledMesh& m, const HeartLabels& labels, bool has_lv,
                                 bool has_rv, const std::vector<ValveLandmark>& landmarks,
                                 const std::string& source) {
  const Points& x = m.mesh.points;
  HeartSurfaces out;
  // The whole boundary must be a closed manifold.
  {
    const auto all = repair_surface(x, m.boundary, 0.0, source + " (myocardial boundary)");
    if (all.report.openings != 0)
      fail_input("{}: the myocardial boundary is not closed after meshing", source);
  }
  std::vector<Triangle> outside;
  for (std::size_t f = 0; f < m.boundary.size(); ++f) {
    const int l = m.label_across[f];
    if (l == labels.lv) out.by_tag[1].push_back(m.boundary[f]);
    else if (l == labels.rv) out.by_tag[2].push_back(m.boundary[f]);
    else if (l == 0) outside.push_back(m.boundary[f]);
    else out.by_tag[4].push_back(m.boundary[f]);
  }
  for (const auto& [present, tag, name] : {std::tuple{has_lv, 1, "LV"}, std::tuple{has_rv, 2, "RV"}})
    if (present && out.by_tag[tag].empty())
      fail_input("{}: the {} blood pool never touches the myocardium", source, name);
  if (has_lv) {
    auto r = rings_of(x, out.by_tag[1], "LV", source);
    assign_valves(r, kMitral, kAortic, landmarks);
    out.rings.insert(out.rings.end(), r.begin(), r.end());
  }
  if (has_rv) {
    auto r = rings_of(x, out.by_tag[2], "RV", source);
    assign_valves(r, kTricuspid, kPulmonary, landmarks);
    out.rings.insert(out.rings.end(), r.begin(), r.end());
  }
  if (out.rings.empty()) fail_input("{}: no LV or RV pool label in the image", source);

  // Long axis and base.
  Eigen::Vector3d base_centre = Eigen::Vector3d::Zero();
  for (const auto& r : out.rings) base_centre += r.centre;
  base_centre /= static_cast<double>(out.rings.size());
  double far = -1;
  for (const auto& t : outside)
    for (int v : t)
      if (const double d = (x.col(v) - base_centre).norm(); d > far) far = d, out.apex = x.col(v);
  out.long_axis = (base_centre - out.apex).normalized();
  double lowest = 1e300;
  for (const auto& r : out.rings)
    for (int n : r.nodes) lowest = std::min(lowest, out.long_axis.dot(x.col(n)));
  for (const auto& t : outside) {
    const Eigen::Vector3d a = x.col(t[0]), b = x.col(t[1]), c = x.col(t[2]);
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    const bool base = n.dot(out.long_axis) > std::cos(M_PI / 4) &&
                      out.long_axis.dot((a + b + c) / 3) >= lowest - 1e-3;
    out.by_tag[base ? 4 : 3].push_back(t);
  }

  std::vector<Triangle> tris;
  std::vector<int> tags;
  for (int tag = 1; tag <= 4; ++tag)
    for (const auto& t : out.by_tag[tag]) tris.push_back(t), tags.push_back(tag);
  out.surfaces = extract_surface(x, tris, tags);
  // Point valve: a vertex on two rings keeps the smaller id.
  const auto& ids = out.surfaces.point_data.at("mesh_point_id").values;
  std::unordered_map<int, int> local;
  for (std::size_t i = 0; i < ids.size(); ++i) local[static_cast<int>(ids[i])] = static_cast<int>(i);
  DataArray valve{1, true, std::vector<double>(ids.size(), 0.0)};
  for (const auto& r : out.rings)
    for (int n : r.nodes) {
      double& v = valve.values[local.at(n)];
      v = v == 0 ? r.valve : std::min<double>(v, r.valve);
    }
  out.surfaces.point_data["valve"] = std::move(valve);
  return out;
}

void write_rings(const std::filesystem::path& path, const Points& x,
                 const std::vector<ValveRing>& rings) {
  io::PolylineSet set;
  std::vector<Eigen::Vector3d> pts;
  DataArray ids{1, true, {}}, valve{1, true, {}};
  for (const auto& r : rings) {
    std::vector<int> line;
    for (int n : r.nodes) {
      line.push_back(static_cast<int>(pts.size()));
      pts.push_back(x.col(n));
      ids.values.push_back(n);
    }
    line.push_back(line.front());  // closed
    set.lines.push_back(std::move(line));
    valve.values.push_back(r.valve);
  }
  set.points.resize(3, static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) set.points.col(i) = pts[i];
  set.point_data["mesh_point_id"] = std::move(ids);
  set.cell_data["valve"] = std::move(valve);
  io::write_polylines(path, set);
}

}  // namespace heart
