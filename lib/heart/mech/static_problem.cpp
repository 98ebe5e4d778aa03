#include "heart/mech/static_problem.h"

#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>

#include <algorithm>
#include <fstream>
#include <memory>
#include <optional>
#include <set>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/files.h"
#include "heart/io/input_limits.h"
#include "heart/io/yaml_files.h"
#include "heart/mech/quadratic_solid.h"
#include "heart/mesh/quadratic_mesh.h"
#include "heart/mesh/surface_repair.h"
#include "heart/mesh/tet_mesh_ops.h"

namespace heart::mech {
namespace {

// A YAML map read key by key: unknown keys and bad values are input errors naming file:line.
class Reader {
 public:
  Reader(const YAML::Node& node, std::string source, std::string prefix)
      : node_(node), source_(std::move(source)), prefix_(std::move(prefix)) {
    if (!node.IsMap()) fail_input("{}:{}: '{}' must be a map", source_, line(node), prefix_);
  }
  ~Reader() noexcept(false) {
    if (std::uncaught_exceptions()) return;
    for (const auto& kv : node_) {
      const auto key = kv.first.as<std::string>();
      if (!used_.count(key))
        fail_input("{}:{}: unknown key '{}{}'", source_, line(kv.first), prefix_, key);
    }
  }
  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  YAML::Node node(const std::string& key) {
    used_.insert(key);
    const YAML::Node n = node_[key];
    if (!n) fail_input("{}: missing key '{}{}'", source_, prefix_, key);
    return n;
  }
  double quantity(const std::string& key, const std::string& unit, double lo, double hi,
                  std::optional<double> fallback = std::nullopt) {
    if (!has(key)) {
      if (fallback) return *fallback;
      node(key);
    }
    const YAML::Node n = node(key);
    double v = 0;
    try {
      if (!n.IsScalar()) throw std::invalid_argument("expected a number with an optional unit");
      v = units::parse_quantity(n.as<std::string>(), unit);
    } catch (const std::invalid_argument& e) {
      fail_input("{}:{}: '{}{}': {}", source_, line(n), prefix_, key, e.what());
    }
    const double to_si = units::parse_unit(unit).to_si;
    if (!(v >= lo * to_si && v <= hi * to_si))
      fail_input("{}:{}: '{}{}' = {} is outside [{}, {}] {}", source_, line(n), prefix_, key,
                 n.as<std::string>(), lo, hi, unit);
    return v;
  }
  std::string text(const std::string& key, const std::set<std::string>& choices) {
    const YAML::Node n = node(key);
    const auto v = n.as<std::string>();
    if (!choices.count(v)) {
      std::string list;
      for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
      fail_input("{}:{}: '{}{}' = '{}': expected one of {}", source_, line(n), prefix_, key, v,
                 list);
    }
    return v;
  }
  int integer(const std::string& key, int lo, int hi) {
    const YAML::Node n = node(key);
    int v = 0;
    try {
      v = n.as<int>();
    } catch (const YAML::Exception&) {
      fail_input("{}:{}: '{}{}' must be an integer", source_, line(n), prefix_, key);
    }
    if (v < lo || v > hi)
      fail_input("{}:{}: '{}{}' = {} is outside [{}, {}]", source_, line(n), prefix_, key, v, lo,
                 hi);
    return v;
  }
  const std::string& source() const { return source_; }
  static int line(const YAML::Node& n) { return n.Mark().line + 1; }

 private:
  YAML::Node node_;
  std::string source_, prefix_;
  std::set<std::string> used_;
};

std::vector<Triangle> tagged_triangles(const SurfaceMesh& s, int tag, Eigen::Index mesh_points,
                                       const std::string& source) {
  auto out = tagged_mesh_triangles(s, tag, mesh_points, source);
  if (out.empty()) fail_input("{}: no triangles with tag {}", source, tag);
  return out;
}

}  // namespace

namespace {

StaticProblem problem_from(const YAML::Node& root, const std::string& source) {
  StaticProblem p;
  p.source = source;
  Reader top(root, source, "");
  {
    Reader m(top.node("material"), source, "material.");
    p.law = m.text("law", {"guccione", "mooney_rivlin"});
    if (p.law == "guccione") {
      p.C = m.quantity("C", "kPa", 1e-6, 1e6);
      p.bf = m.quantity("bf", "1", 0, 1e3);
      p.bt = m.quantity("bt", "1", 0, 1e3);
      p.bfs = m.quantity("bfs", "1", 0, 1e3);
    } else {
      p.c1 = m.quantity("c1", "kPa", 0, 1e6);
      p.c2 = m.quantity("c2", "kPa", 0, 1e6);
    }
  }
  {
    Reader v(top.node("volume"), source, "volume.");
    p.treatment = v.text("treatment", {"nodal", "element"}) == "nodal" ? VolumeTreatment::nodal
                                                                       : VolumeTreatment::element;
    p.bulk_modulus = v.quantity("K", "kPa", 1e-6, 1e9);
    p.element_fraction = v.quantity("element_fraction", "1", 0, 1, 0.0);
    if (v.has("pressure"))
      p.pressure = v.text("pressure", {"mixed", "displacement"}) == "mixed"
                       ? PressureIterate::mixed
                       : PressureIterate::displacement;
  }
  if (top.has("element")) {
    p.quadratic = top.text("element", {"linear", "quadratic"}) == "quadratic";
    if (p.quadratic && p.treatment != VolumeTreatment::element)
      fail_input(
          "{}: 'element: quadratic' takes 'volume: {{treatment: element}}' (one mean "
          "dilatation per cell)",
          source);
    if (p.quadratic && p.element_fraction != 0)
      fail_input("{}: 'volume.element_fraction' belongs to the nodal treatment", source);
  }
  if (top.has("fibres")) {
    p.fibres = top.text("fibres", {"cells", "points"}) == "points" ? FibreSampling::points
                                                                   : FibreSampling::cells;
    if (p.fibres == FibreSampling::points && !p.quadratic)
      fail_input("{}: 'fibres: points' (the cell array fibre_points) takes 'element: quadratic'",
                 source);
  }
  if (top.has("fixed"))
    for (const auto& t : top.node("fixed")) p.fixed_tags.push_back(t.as<int>());
  auto list = [&](const char* key) {
    const YAML::Node n = top.node(key);
    if (!n.IsSequence()) fail_input("{}:{}: '{}' must be a list", source, Reader::line(n), key);
    return n;
  };
  if (top.has("fixed_components")) {
    const YAML::Node n = list("fixed_components");
    for (std::size_t i = 0; i < n.size(); ++i) {
      Reader f(n[i], source, fmt::format("fixed_components[{}].", i));
      const int tag = f.integer("tag", 1, 1000);
      std::array<bool, 3> held = {false, false, false};
      const YAML::Node c = f.node("components");
      for (const auto& comp : c) {
        const auto name = comp.as<std::string>();
        if (name != "x" && name != "y" && name != "z")
          fail_input("{}:{}: 'fixed_components[{}].components': '{}' is not x, y or z", source,
                     Reader::line(comp), i, name);
        held[name[0] - 'x'] = true;
      }
      p.fixed_components.emplace_back(tag, held);
    }
  }
  if (top.has("springs")) {
    const YAML::Node n = list("springs");
    for (std::size_t i = 0; i < n.size(); ++i) {
      Reader f(n[i], source, fmt::format("springs[{}].", i));
      const int tag = f.integer("tag", 1, 1000);
      p.springs.emplace_back(tag, f.quantity("stiffness", "kPa/mm", 0, 1e9));
    }
  }
  if (p.fixed_tags.empty() && p.fixed_components.empty() && p.springs.empty())
    fail_input("{}: nothing holds the body: give 'fixed', 'fixed_components' or 'springs'", source);
  if (top.has("cavity")) p.cavity_tag = top.integer("cavity", 1, 1000);
  if (top.has("face")) p.face_tag = top.integer("face", 1, 1000);
  const YAML::Node stages = top.node("stages");
  if (!stages.IsSequence() || stages.size() == 0)
    fail_input("{}: 'stages' must be a non-empty list", source);
  for (std::size_t i = 0; i < stages.size(); ++i) {
    Reader s(stages[i], source, fmt::format("stages[{}].", i));
    StaticStage st;
    st.steps = s.integer("steps", 1, 100000);
    st.cavity_pressure = s.quantity("cavity_pressure", "kPa", -1e3, 1e3, 0.0);
    st.face_pressure = s.quantity("face_pressure", "kPa", -1e3, 1e3, 0.0);
    st.active_tension = s.quantity("active_tension", "kPa", -1e4, 1e4, 0.0);
    p.stages.push_back(st);
  }
  if (top.has("probes")) {
    Reader pr(top.node("probes"), source, "probes.");
    for (const auto& kv : top.node("probes")) {
      const auto name = kv.first.as<std::string>();
      const YAML::Node v = pr.node(name);
      if (!v.IsSequence() || v.size() != 3)
        fail_input("{}:{}: probe '{}' must be [x, y, z] in mm", source, Reader::line(v), name);
      p.probes.emplace_back(
          name,
          Eigen::Vector3d(v[0].as<double>(), v[1].as<double>(), v[2].as<double>()) * units::mm);
    }
  }
  if (top.has("newton")) {
    Reader n(top.node("newton"), source, "newton.");
    p.newton.residual_tolerance = n.quantity("tolerance", "1", 1e-16, 1e-2, 1e-9);
    if (n.has("max_iterations")) p.newton.max_iterations = n.integer("max_iterations", 1, 1000);
    if (n.has("reuse_iterations"))
      p.newton.reuse_iterations = n.integer("reuse_iterations", 0, 1000);
    p.newton.forcing_max = n.quantity("forcing", "1", 0, 0.9, p.newton.forcing_max);
    if (n.has("factorisation"))
      p.newton.saddle_point =
          n.text("factorisation", {"saddle_point", "condensed"}) == "saddle_point";
    if (n.has("factor_precision"))
      p.newton.single_precision_factor =
          n.text("factor_precision", {"single", "double"}) == "single";
  }
  if (p.cavity_tag == 0)
    for (const auto& s : p.stages)
      if (s.cavity_pressure != 0)
        fail_input("{}: a cavity pressure needs 'cavity' (a tag)", source);
  if (p.face_tag == 0)
    for (const auto& s : p.stages)
      if (s.face_pressure != 0) fail_input("{}: a face pressure needs 'face' (a tag)", source);
  if (p.quadratic && !p.springs.empty())
    fail_input("{}: 'springs' are not available with 'element: quadratic'", source);
  return p;
}

}  // namespace

StaticProblem parse_static_problem(const std::string& yaml, const std::string& source) {
  const YAML::Node root = io::load_yaml(yaml, source);
  return io::with_yaml_errors(source, [&] { return problem_from(root, source); });
}

StaticProblem read_static_problem(const std::filesystem::path& path) {
  std::ifstream in = io::open_input(path);
  io::check_text_size(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_static_problem(text, path.string());
}

StaticResult run_static_problem(const StaticProblem& p, const TetMesh& mesh,
                                const SurfaceMesh& surfaces, const std::string& source,
                                const Points* initial) {
  std::shared_ptr<IsochoricLaw> law;
  if (p.law == "guccione")
    law = std::make_shared<Guccione>(p.C, p.bf, p.bt, p.bfs);
  else
    law = std::make_shared<MooneyRivlin>(p.c1, p.c2);
  bool active = false;
  for (const auto& s : p.stages) active = active || s.active_tension != 0;
  const bool isotropic = p.law != "guccione" || (p.bf == p.bt && p.bt == p.bfs);
  std::vector<Eigen::Matrix3d> frames;
  if (!isotropic || active)
    frames = fibre_frames(mesh, source, p.fibres);
  else
    frames.assign(mesh.tets.size(), Eigen::Matrix3d::Identity());
  // The solid, and the nodes of a surface triangle on it (with the edge nodes when quadratic).
  std::optional<QuadraticMesh> quadratic;
  std::unique_ptr<SolidBody> solid;
  const std::vector<double> unit_tension(mesh.tets.size(), 1.0);
  if (p.quadratic) {
    quadratic = quadratic_mesh(mesh);
    auto q = std::make_unique<QuadraticSolid>(*quadratic, law, frames, p.bulk_modulus, p.pressure);
    if (active) q->set_active_tension(unit_tension);
    solid = std::move(q);
  } else {
    auto l = std::make_unique<Solid>(
        mesh, law, frames,
        SolidOptions{p.treatment, p.bulk_modulus, p.element_fraction, p.pressure});
    if (active) l->set_active_tension(unit_tension);
    solid = std::move(l);
  }
  auto triangle_nodes = [&](const Triangle& t) {
    std::vector<int> nodes(t.begin(), t.end());
    if (quadratic) {
      const QuadraticTriangle q = quadratic->triangle(t);
      if (*std::min_element(q.begin(), q.end()) < 0)
        fail_input("{} surfaces: triangle ({}, {}, {}) is not a face of the mesh's cells", source,
                   t[0], t[1], t[2]);
      nodes.assign(q.begin(), q.end());
    }
    return nodes;
  };
  Constraints cons;
  cons.fixed.assign(3 * static_cast<std::size_t>(solid->nodes()), 0);
  for (int tag : p.fixed_tags)
    for (const auto& t : tagged_triangles(surfaces, tag, mesh.points.cols(), source + " surfaces"))
      for (int a : triangle_nodes(t))
        for (int i = 0; i < 3; ++i) cons.fixed[3 * a + i] = 1;
  for (const auto& [tag, held] : p.fixed_components)
    for (const auto& t : tagged_triangles(surfaces, tag, mesh.points.cols(), source + " surfaces"))
      for (int a : triangle_nodes(t))
        for (int i = 0; i < 3; ++i)
          if (held[i]) cons.fixed[3 * a + i] = 1;
  for (const auto& [tag, k] : p.springs) {
    const NodeAreas a =
        node_areas(mesh, tagged_triangles(surfaces, tag, mesh.points.cols(), source + " surfaces"));
    cons.springs.nodes.insert(cons.springs.nodes.end(), a.nodes.begin(), a.nodes.end());
    for (double A : a.area) cons.springs.stiffness.push_back(k * A);
  }
  std::vector<CavityLoad> cavities;
  std::vector<FaceLoad> faces;
  if (p.cavity_tag) {
    Cavity cavity =
        repair_surface(mesh.points,
                       tagged_triangles(surfaces, p.cavity_tag, mesh.points.cols(), "surfaces"), 0,
                       fmt::format("surfaces (tag {})", p.cavity_tag))
            .cavity;
    if (quadratic) cavity = quadratic_cavity(cavity, *quadratic);
    cavities.push_back({std::move(cavity), {}});
  }
  if (p.face_tag) {
    FaceLoad face{tagged_triangles(surfaces, p.face_tag, mesh.points.cols(), "surfaces"), {}, {}};
    if (quadratic)
      for (const auto& t : face.triangles) {
        const std::vector<int> q = triangle_nodes(t);
        face.edge_nodes.push_back({q[3], q[4], q[5]});
      }
    faces.push_back(std::move(face));
  }
  Mechanics mech(*solid, cons, cavities, faces);
  // Probes: nearest nodes.
  std::vector<int> probe_nodes;
  for (const auto& [name, q] : p.probes) {
    Eigen::Index best = 0;
    (mesh.points.colwise() - q).colwise().squaredNorm().minCoeff(&best);
    const double d = (mesh.points.col(best) - q).norm();
    if (d > 1e-3 * units::mm)
      spdlog::warn("probe {}: the nearest node is {:.3g} mm away", name, d / units::mm);
    probe_nodes.push_back(static_cast<int>(best));
  }
  StaticResult result;
  std::vector<std::string> cols = {
      "stage",     "load_factor", "cavity_pressure_kPa", "face_pressure_kPa", "active_tension_kPa",
      "iterations"};
  for (const auto& [name, q] : p.probes)
    for (const char* c : {"x", "y", "z"}) cols.push_back(fmt::format("{}_{}_mm", name, c));
  const bool has_cavity = !mech.cavity_loads().empty();
  if (has_cavity) cols.push_back("cavity_volume_mL");
  result.path.set_columns(cols);
  StaticSolver solver(mech, p.newton);
  if (initial && initial->cols() != mesh.points.cols())
    fail_input("the initial state does not fit the mesh");
  // Quadratic cells start their edge nodes at the midpoints of the initial vertices.
  Points x = initial ? *initial : mesh.points;
  if (quadratic) x = quadratic_positions(*quadratic, x);
  StaticStage previous;
  for (std::size_t i = 0; i < p.stages.size(); ++i) {
    const StaticStage& s = p.stages[i];
    if (!mech.cavity_loads().empty())
      mech.cavity_loads()[0].pressure = {previous.cavity_pressure, s.cavity_pressure};
    if (!mech.face_loads().empty())
      mech.face_loads()[0].pressure = {previous.face_pressure, s.face_pressure};
    mech.active_scale() = {previous.active_tension, s.active_tension};
    solver.solve(x, s.steps, [&](double lambda, const Points& y, const NewtonReport& r) {
      auto at = [&](double a, double b) { return a + lambda * (b - a); };
      std::vector<std::string> row = {
          std::to_string(i + 1),
          io::format_number(lambda),
          io::format_number(at(previous.cavity_pressure, s.cavity_pressure) / units::kPa),
          io::format_number(at(previous.face_pressure, s.face_pressure) / units::kPa),
          io::format_number(at(previous.active_tension, s.active_tension) / units::kPa),
          std::to_string(r.iterations)};
      for (int n : probe_nodes)
        for (int k = 0; k < 3; ++k) row.push_back(io::format_number(y(k, n) / units::mm));
      if (has_cavity)
        row.push_back(
            io::format_number(cavity_volume(mech.cavity_loads()[0].cavity, y) / units::mL));
      result.path.add_row(row);
      spdlog::info("stage {} load {:.4f}: {} Newton iterations, residual {:.2e} N", i + 1, lambda,
                   r.iterations, r.residuals.back());
    });
    previous = s;
  }
  result.x = x.leftCols(mesh.points.cols());  // the vertices
  result.solver = solver.totals();
  result.factor_nonzeros = solver.factor_nonzeros();
  result.free_dofs = mech.matrix().free_dofs();
  result.blocks = mech.matrix().blocks();
  return result;
}

Points unload_static_problem(const StaticProblem& problem, const TetMesh& mesh,
                             const SurfaceMesh& surfaces, const std::string& mesh_source,
                             const UnloadOptions& options, UnloadReport& report) {
  if (problem.quadratic)
    fail_input("{}: unloading takes linear cells (element: linear)", problem.source);
  StaticProblem quiet = problem;
  quiet.probes.clear();  // the probes' nearest nodes move with the reference
  auto load = [&](const Points& X, const Points*) {
    TetMesh at = mesh;
    at.points = X;
    pull_back_fibres(at, mesh.points);
    return run_static_problem(quiet, at, surfaces, mesh_source).x;
  };
  return unload(mesh.points, mesh.points, mesh.tets, load, options, report);
}

}  // namespace heart::mech
