#include "heart/mesh/heart_surfaces.h"

#include <spdlog/spdlog.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <unordered_map>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/csv.h"
#include "heart/io/vtk_files.h"
#include "heart/mesh/surface_repair.h"
#include "heart/mesh/tet_mesh_ops.h"

namespace heart {

const char* valve_name(int v) {
  switch (v) {
    case kMitral:
      return "mitral";
    case kAortic:
      return "aortic";
    case kTricuspid:
      return "tricuspid";
    case kPulmonary:
      return "pulmonary";
    default:
      return "none";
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

ValveRing make_ring(const Points& x, std::vector<int> nodes) {
  ValveRing v{kNoValve, std::move(nodes), 0, Eigen::Vector3d::Zero()};
  for (int n : v.nodes) v.centre += x.col(n);
  v.centre /= static_cast<double>(v.nodes.size());
  Eigen::Vector3d area = Eigen::Vector3d::Zero();
  const auto& r = v.nodes;
  for (std::size_t k = 0; k < r.size(); ++k)
    area += (x.col(r[k]) - v.centre).cross(x.col(r[(k + 1) % r.size()]) - v.centre) / 2;
  v.area = area.norm();
  return v;
}

// One opening holding both valves of a ventricle (an open base: the mitral and aortic
// openings touch along the aorto-mitral continuity) is cut by a chord between two of its
// nodes into two rings, each closed by that chord (their closing fans together close the
// opening exactly). With landmarks of both valves, the cut is the one that best separates
// the nodes nearer each; without, it is the shortest chord whose two arcs each hold at least
// a quarter of the perimeter: the waist between the opening's two lobes when it has them.
std::vector<ValveRing> split_opening(const Points& x, const ValveRing& opening,
                                     const std::vector<const ValveLandmark*>& marks, int inflow,
                                     const char* name, OpeningReport& report) {
  const auto& loop = opening.nodes;
  const int n = static_cast<int>(loop.size());
  if (n < 6) fail_input("the {} opening has only {} nodes: too few to split in two", name, n);
  std::vector<double> s(n + 1, 0.0);  // arc length to node k
  for (int k = 0; k < n; ++k) s[k + 1] = s[k] + (x.col(loop[(k + 1) % n]) - x.col(loop[k])).norm();
  const double perimeter = s[n];
  double width = 0;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      width = std::max(width, (x.col(loop[a]) - x.col(loop[b])).norm());
  int best_i = -1, best_j = -1;
  double best = 1e300;
  // Landmarks split the opening only when both of its valves have one.
  const bool by_landmarks =
      std::any_of(marks.begin(), marks.end(), [&](auto* m) { return m->valve == inflow; }) &&
      std::any_of(marks.begin(), marks.end(), [&](auto* m) { return m->valve != inflow; });
  std::vector<int> near_inflow(n, 0), prefix(n + 1, 0);
  if (by_landmarks) {
    for (int k = 0; k < n; ++k) {
      double d_in = 1e300, d_out = 1e300;
      for (const auto* m : marks)
        (m->valve == inflow ? d_in : d_out) =
            std::min(m->valve == inflow ? d_in : d_out, (m->position - x.col(loop[k])).norm());
      near_inflow[k] = d_in <= d_out;
      prefix[k + 1] = prefix[k] + near_inflow[k];
    }
  }
  for (int i = 0; i < n; ++i)
    for (int j = i + 2; j < n; ++j) {
      const double arc = s[j] - s[i];
      if (by_landmarks) {
        // Arc i..j the inflow valve's, the rest the outflow's (or the other way round):
        // count the nodes on the wrong side.
        const int in_arc = prefix[j] - prefix[i], arc_nodes = j - i;
        const int out_arc = prefix[n] - in_arc, rest = n - arc_nodes;
        const double wrong = std::min((arc_nodes - in_arc) + out_arc, in_arc + (rest - out_arc));
        const double cost = wrong + (x.col(loop[i]) - x.col(loop[j])).norm() / width;
        if (cost < best) best = cost, best_i = i, best_j = j;
      } else {
        if (arc < perimeter / 4 || perimeter - arc < perimeter / 4) continue;
        const double chord = (x.col(loop[i]) - x.col(loop[j])).norm();
        if (chord < best) best = chord, best_i = i, best_j = j;
      }
    }
  if (best_i < 0) fail_input("the {} opening cannot be split in two", name);
  std::vector<int> a(loop.begin() + best_i, loop.begin() + best_j + 1), b;
  for (int k = best_j; k != best_i; k = (k + 1) % n) b.push_back(loop[k]);
  b.push_back(loop[best_i]);
  const double chord = (x.col(loop[best_i]) - x.col(loop[best_j])).norm();
  report.split = true;
  report.split_chord = chord;
  report.split_width = width;
  report.split_by_landmarks = by_landmarks;
  return {make_ring(x, std::move(a)), make_ring(x, std::move(b))};
}

std::vector<ValveRing> rings_of(const Points& x, const std::vector<Triangle>& faces,
                                const char* name, int inflow, int outflow,
                                const std::vector<ValveLandmark>& landmarks,
                                const std::string& source, OpeningReport& report) {
  RepairedSurface r =
      repair_surface(x, faces, 0.0, fmt::format("{} ({} endocardium)", source, name));
  if (r.cavity.rings.empty())
    fail_input(
        "{}: the {} endocardium has no opening: each ventricle needs its valve openings "
        "(the blood pool must reach the outside there)",
        source, name);
  std::vector<ValveRing> out;
  for (auto& ring : r.cavity.rings) out.push_back(make_ring(x, std::move(ring)));
  // Tiny openings (under 5% of the largest) that touch a larger one at a vertex are a pinch
  // of its rim in the mesh: splice them into it, so each valve is one loop.
  std::sort(out.begin(), out.end(),
            [](const ValveRing& a, const ValveRing& b) { return a.area > b.area; });
  for (std::size_t i = out.size(); i-- > 1;) {
    if (out[i].area >= 0.05 * out[0].area) continue;
    for (std::size_t k = 0; k < i; ++k) {
      auto& big = out[k].nodes;
      const auto& small = out[i].nodes;
      std::size_t pb = big.size(), ps = small.size();
      for (std::size_t a = 0; a < big.size() && pb == big.size(); ++a)
        for (std::size_t b = 0; b < small.size(); ++b)
          if (big[a] == small[b]) pb = a, ps = b;
      if (pb == big.size()) continue;
      std::vector<int> merged(big.begin(), big.begin() + pb + 1);
      for (std::size_t s = 1; s <= small.size(); ++s)
        merged.push_back(small[(ps + s) % small.size()]);
      merged.insert(merged.end(), big.begin() + pb + 1, big.end());
      big = std::move(merged);
      out[k].area += out[i].area;
      out.erase(out.begin() + static_cast<long>(i));
      break;
    }
  }
  auto areas = [&] {
    std::string a;
    for (const auto& v : out) a += fmt::format(" {:.1f}", v.area / (units::mm * units::mm));
    return a;
  };
  for (const auto& v : out)
    spdlog::debug("{} opening: {:.1f} mm^2 at ({:.1f}, {:.1f}, {:.1f}) mm", name,
                  v.area / (units::mm * units::mm), v.centre.x() / units::mm,
                  v.centre.y() / units::mm, v.centre.z() / units::mm);
  // Openings under 5% of the largest are no valve (the smallest, the aortic, is about half
  // the mitral) but perforations, where the meshed wall did not close (the labels' own leaks
  // were sealed before meshing). Under 2% the cavity's closing fan covers them (reported);
  // larger ones, or more than two valve-sized openings, refuse the mesh.
  const std::string all_areas = areas();
  const std::size_t openings = out.size();
  std::vector<Eigen::Vector3d> holes;
  while (out.size() > 1 && out.back().area < 0.05 * out.front().area) {
    if (out.back().area < 0.02 * out.front().area) {
      ++report.perforations;
      report.perforation_area += out.back().area;
      report.perforation_centres.push_back(out.back().centre);
    } else {
      holes.push_back(out.back().centre);
    }
    out.pop_back();
  }
  for (std::size_t i = 2; i < out.size(); ++i) holes.push_back(out[i].centre);
  if (!holes.empty())
    throw PerforatedWall(
        fmt::format("{}: the {} endocardium has {} openings (areas{} mm^2), expected the two "
                    "valves; a thin wall may be perforated: seal it in the label map",
                    source, name, openings, all_areas),
        std::move(holes));
  std::vector<const ValveLandmark*> marks;
  for (const auto& l : landmarks)
    if (l.valve == inflow || l.valve == outflow) marks.push_back(&l);
  if (out.size() == 1) {
    const ValveRing whole = out.front();
    out = split_opening(x, whole, marks, inflow, name, report);
    if (out.front().area < out.back().area) std::swap(out.front(), out.back());
  }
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
      if ((l->position - rings[i].centre).norm() < (best->position - rings[i].centre).norm())
        best = l;
    rings[i].valve = best->valve;
  }
  if (rings.size() == 2 && rings[0].valve == rings[1].valve)
    fail_input("the landmarks give both openings of a ventricle the {} valve",
               valve_name(rings[0].valve));
}

// The label across a face is sampled from the image, so a few faces in a crevice or at a
// staircase can get a stray label; such islands (fewer than 20 faces and under 5% of their
// label's largest patch) take the label most common among their neighbours.
std::vector<int> remove_label_islands(const std::vector<Triangle>& faces, std::vector<int> label) {
  const std::size_t n = faces.size();
  std::map<std::pair<int, int>, std::vector<int>> edge_faces;
  for (std::size_t f = 0; f < n; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = faces[f][k], b = faces[f][(k + 1) % 3];
      edge_faces[{std::min(a, b), std::max(a, b)}].push_back(static_cast<int>(f));
    }
  std::vector<std::vector<int>> adj(n);
  for (const auto& [e, fs] : edge_faces)
    for (int f : fs)
      for (int g : fs)
        if (f != g) adj[f].push_back(g);
  for (int pass = 0; pass < 20; ++pass) {
    std::vector<int> comp(n, -1), comp_size;
    for (std::size_t s0 = 0; s0 < n; ++s0) {
      if (comp[s0] >= 0) continue;
      const int id = static_cast<int>(comp_size.size());
      std::vector<int> stack{static_cast<int>(s0)};
      comp[s0] = id;
      int size = 0;
      while (!stack.empty()) {
        const int f = stack.back();
        stack.pop_back();
        ++size;
        for (int g : adj[f])
          if (comp[g] < 0 && label[g] == label[f]) comp[g] = id, stack.push_back(g);
      }
      comp_size.push_back(size);
    }
    std::map<int, int> largest;
    for (std::size_t f = 0; f < n; ++f)
      largest[label[f]] = std::max(largest[label[f]], comp_size[comp[f]]);
    bool changed = false;
    std::vector<int> next = label;
    for (std::size_t f = 0; f < n; ++f) {
      const int size = comp_size[comp[f]];
      if (size >= 20 || size >= 0.05 * largest[label[f]]) continue;
      std::map<int, int> votes;
      for (int g : adj[f])
        if (comp[g] != comp[f]) ++votes[label[g]];
      if (votes.empty()) continue;
      const int winner = std::max_element(votes.begin(), votes.end(), [](auto& a, auto& b) {
                           return a.second < b.second;
                         })->first;
      if (winner != label[f]) next[f] = winner, changed = true;
    }
    label = next;
    // A label's faces that meet another fan of the same label only at a vertex would make
    // openings touch there: the smaller fans take the label of their other neighbours.
    std::map<int, std::vector<int>> at_vertex;
    for (std::size_t f = 0; f < n; ++f)
      for (int v : faces[f]) at_vertex[v].push_back(static_cast<int>(f));
    for (const auto& [v, fs] : at_vertex) {
      std::map<int, int> fan;  // face -> fan id, per label, through edges at v
      int n_fans = 0;
      for (int f : fs) {
        if (fan.count(f)) continue;
        std::vector<int> stack{f};
        fan[f] = n_fans;
        while (!stack.empty()) {
          const int u = stack.back();
          stack.pop_back();
          for (int g : adj[u])
            if (!fan.count(g) && label[g] == label[u] &&
                std::find(faces[g].begin(), faces[g].end(), v) != faces[g].end())
              fan[g] = n_fans, stack.push_back(g);
        }
        ++n_fans;
      }
      std::map<int, std::vector<std::vector<int>>> fans_of_label;
      std::map<int, std::vector<int>> members;
      for (const auto& [f, id] : fan) members[id].push_back(f);
      for (auto& [id, m] : members) fans_of_label[label[m.front()]].push_back(m);
      for (auto& [l, fl] : fans_of_label) {
        if (fl.size() < 2) continue;
        std::sort(fl.begin(), fl.end(), [](auto& a, auto& b) { return a.size() > b.size(); });
        for (std::size_t k = 1; k < fl.size(); ++k)
          for (int f : fl[k]) {
            std::map<int, int> votes;
            for (int g : adj[f])
              if (label[g] != l) ++votes[label[g]];
            if (!votes.empty())
              next[f] = std::max_element(votes.begin(), votes.end(),
                                         [](auto& a, auto& b) { return a.second < b.second; })
                            ->first,
              changed = true;
          }
      }
    }
    for (std::size_t f = 0; f < n; ++f) label[f] = next[f];
    if (!changed) break;
  }
  return label;
}

}  // namespace

HeartSurfaces tag_heart_surfaces(const LabelledMesh& m, const HeartLabels& labels, bool has_lv,
                                 bool has_rv, const std::vector<ValveLandmark>& landmarks,
                                 const std::string& source) {
  const Points& x = m.mesh.points;
  HeartSurfaces out;
  // The whole boundary must be a closed manifold.
  try {
    const auto all = repair_surface(x, m.boundary, 0.0, source + " (myocardial boundary)");
    if (all.report.openings != 0) fail_input("the boundary is not closed");
  } catch (const InputError& e) {
    fail_input(
        "{}; the mesh is too coarse for the image's thin walls: ask for more cells "
        "(--target-cells) or smaller ones (--cell-size, --facet-size)",
        e.what());
  }
  std::vector<Triangle> outside;
  const std::vector<int> across = remove_label_islands(m.boundary, m.label_across);
  for (std::size_t f = 0; f < m.boundary.size(); ++f) {
    const int l = across[f];
    if (l == labels.lv)
      out.by_tag[1].push_back(m.boundary[f]);
    else if (l == labels.rv)
      out.by_tag[2].push_back(m.boundary[f]);
    else if (l == 0)
      outside.push_back(m.boundary[f]);
    else
      out.by_tag[4].push_back(m.boundary[f]);
  }
  for (const auto& [present, tag, name] :
       {std::tuple{has_lv, 1, "LV"}, std::tuple{has_rv, 2, "RV"}})
    if (present && out.by_tag[tag].empty())
      fail_input("{}: the {} blood pool never touches the myocardium", source, name);
  if (has_lv) {
    auto r = rings_of(x, out.by_tag[1], "LV", kMitral, kAortic, landmarks, source, out.lv_openings);
    assign_valves(r, kMitral, kAortic, landmarks);
    out.rings.insert(out.rings.end(), r.begin(), r.end());
  }
  if (has_rv) {
    auto r = rings_of(x, out.by_tag[2], "RV", kTricuspid, kPulmonary, landmarks, source,
                      out.rv_openings);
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
  for (std::size_t i = 0; i < ids.size(); ++i)
    local[static_cast<int>(ids[i])] = static_cast<int>(i);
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
