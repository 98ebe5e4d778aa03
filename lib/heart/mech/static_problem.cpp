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

// The switch of a Bestel waveform (heart/mech/bestel_waveform.h).
BestelSwitch read_switch(Reader& r) {
  BestelSwitch s;
  s.t_sys = r.quantity("t_sys", "s", -100, 100);
  s.t_dias = r.quantity("t_dias", "s", -100, 100);
  s.gamma = r.quantity("gamma", "ms", 1e-6, 1e6);
  s.a_max = r.quantity("alpha_max", "1/s", -1e6, 1e6);
  s.a_min = r.quantity("alpha_min", "1/s", -1e6, 1e6);
  if (!(s.t_dias > s.t_sys)) fail_input("{}: t_dias must come after t_sys", r.source());
  return s;
}

DynamicSettings read_dynamics(const YAML::Node& node, const std::string& source) {
  Reader d(node, source, "dynamics.");
  DynamicSettings ds;
  ds.duration = d.quantity("duration", "s", 1e-6, 100);
  ds.step = d.quantity("step", "ms", 1e-6, 1e4);
  ds.output_interval = d.quantity("output_interval", "ms", 1e-6, 1e6, ds.step);
  ds.density = d.quantity("density", "kg/m^3", 1e-6, 1e6);
  ds.viscosity = d.quantity("viscosity", "Pa*s", 0, 1e9, 0.0);
  if (d.has("scheme")) ds.order = d.text("scheme", {"bdf2", "backward_euler"}) == "bdf2" ? 2 : 1;
  auto whole = [](double a, double b) {
    const double r = a / b;
    return std::abs(r - std::round(r)) < 1e-9 * std::max(1.0, r);
  };
  if (!whole(ds.output_interval, ds.step) || !whole(ds.duration, ds.output_interval))
    fail_input(
        "{}: 'dynamics.output_interval' ({} s) must be a whole number of steps ({} s) and the "
        "duration ({} s) a whole number of output intervals",
        source, ds.output_interval, ds.step, ds.duration);
  if (d.has("face_pressure")) {
    Reader r(d.node("face_pressure"), source, "dynamics.face_pressure.");
    BestelPressure bp;
    bp.s = read_switch(r);
    bp.alpha_pre = r.quantity("alpha_pre", "1/s", -1e6, 1e6);
    bp.alpha_mid = r.quantity("alpha_mid", "1/s", -1e6, 1e6);
    bp.sigma_pre = r.quantity("sigma_pre", "kPa", -1e3, 1e3);
    bp.sigma_mid = r.quantity("sigma_mid", "kPa", -1e3, 1e3);
    ds.face_pressure = bp;
  }
  if (d.has("active_tension")) {
    Reader r(d.node("active_tension"), source, "dynamics.active_tension.");
    BestelActivation ba;
    ba.s = read_switch(r);
    ba.sigma0 = r.quantity("sigma0", "kPa", -1e4, 1e4);
    ds.active_tension = ba;
  }
  return ds;
}

StaticProblem problem_from(const YAML::Node& root, const std::string& source) {
  StaticProblem p;
  p.source = source;
  Reader top(root, source, "");
  {
    Reader m(top.node("material"), source, "material.");
    p.law = m.text("law", {"guccione", "mooney_rivlin", "holzapfel_ogden"});
    if (p.law == "holzapfel_ogden") {
      auto& h = p.holzapfel_ogden;
      h.a = m.quantity("a", "kPa", 1e-9, 1e6);
      h.b = m.quantity("b", "1", 1e-6, 1e3);
      h.af = m.quantity("af", "kPa", 0, 1e6);
      h.bf = m.quantity("bf", "1", 1e-6, 1e3);
      h.as = m.quantity("as", "kPa", 0, 1e6);
      h.bs = m.quantity("bs", "1", 1e-6, 1e3);
      h.afs = m.quantity("afs", "kPa", 0, 1e6);
      h.bfs = m.quantity("bfs", "1", 1e-6, 1e3);
      h.k = m.quantity("k", "1", 0, 1e4, 100.0);
    } else if (p.law == "guccione") {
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
    if (v.has("energy"))
      p.volumetric = v.text("energy", {"quadratic", "st91"}) == "st91" ? VolumetricForm::log
                                                                       : VolumetricForm::quadratic;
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
      SurfaceSprings sp;
      sp.tag = f.integer("tag", 1, 1000);
      sp.stiffness = f.quantity("stiffness", "kPa/mm", 0, 1e9);
      sp.damping = f.quantity("damping", "Pa*s/m", 0, 1e12, 0.0);
      if (f.has("direction")) {
        const std::string d = f.text("direction", {"all", "normal", "nodal_normal"});
        sp.normal = d != "all";
        if (d == "nodal_normal") sp.normal_kind = SpringNormal::nodal;
      }
      p.springs.push_back(sp);
    }
  }
  if (p.fixed_tags.empty() && p.fixed_components.empty() && p.springs.empty())
    fail_input("{}: nothing holds the body: give 'fixed', 'fixed_components' or 'springs'", source);
  if (top.has("cavity")) p.cavity_tag = top.integer("cavity", 1, 1000);
  if (top.has("face")) p.face_tag = top.integer("face", 1, 1000);
  if (top.has("dynamics")) {
    if (top.has("stages")) fail_input("{}: give 'stages' (static) or 'dynamics', not both", source);
    p.dynamics = read_dynamics(top.node("dynamics"), source);
    p.face_symmetric_tangent = true;
  }
  if (top.has("face_tangent"))
    p.face_symmetric_tangent = top.text("face_tangent", {"full", "symmetric"}) == "symmetric";
  const YAML::Node stages = p.dynamics ? YAML::Node(YAML::NodeType::Sequence) : top.node("stages");
  if (!p.dynamics && (!stages.IsSequence() || stages.size() == 0))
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
  if (p.dynamics) {
    if (p.quadratic)
      fail_input("{}: 'dynamics' takes 'element: linear' (a lumped mass and the viscosity)",
                 source);
    if (p.dynamics->face_pressure && p.face_tag == 0)
      fail_input("{}: 'dynamics.face_pressure' needs 'face' (a tag)", source);
  } else {
    for (const auto& sp : p.springs)
      if (sp.damping != 0)
        fail_input("{}: spring damping (tag {}) acts in 'dynamics' problems only", source, sp.tag);
  }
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

ProblemSetup setup_problem(const StaticProblem& p, const TetMesh& mesh, const SurfaceMesh& surfaces,
                           const std::string& source) {
  std::shared_ptr<IsochoricLaw> law;
  if (p.law == "guccione")
    law = std::make_shared<Guccione>(p.C, p.bf, p.bt, p.bfs);
  else if (p.law == "holzapfel_ogden")
    law = std::make_shared<HolzapfelOgden>(p.holzapfel_ogden);
  else
    law = std::make_shared<MooneyRivlin>(p.c1, p.c2);
  bool active = p.dynamics && p.dynamics->active_tension;
  for (const auto& s : p.stages) active = active || s.active_tension != 0;
  const bool isotropic =
      p.law == "mooney_rivlin" || (p.law == "guccione" && p.bf == p.bt && p.bt == p.bfs);
  std::vector<Eigen::Matrix3d> frames;
  if (!isotropic || active)
    frames = fibre_frames(mesh, source, p.fibres, p.law == "holzapfel_ogden");
  else
    frames.assign(mesh.tets.size(), Eigen::Matrix3d::Identity());
  // The solid, and the nodes of a surface triangle on it (with the edge nodes when quadratic).
  ProblemSetup setup;
  auto& quadratic = setup.quadratic;
  const std::vector<double> unit_tension(mesh.tets.size(), 1.0);
  if (p.quadratic) {
    quadratic = quadratic_mesh(mesh);
    auto q = std::make_unique<QuadraticSolid>(*quadratic, law, frames, p.bulk_modulus, p.pressure,
                                              p.volumetric);
    if (active) q->set_active_tension(unit_tension);
    setup.solid = std::move(q);
  } else {
    auto l = std::make_unique<Solid>(
        mesh, law, frames,
        SolidOptions{p.treatment, p.bulk_modulus, p.element_fraction, p.pressure, p.volumetric});
    if (active) l->set_active_tension(unit_tension);
    setup.linear = l.get();
    setup.solid = std::move(l);
  }
  const SolidBody& solid = *setup.solid;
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
  cons.fixed.assign(3 * static_cast<std::size_t>(solid.nodes()), 0);
  for (int tag : p.fixed_tags)
    for (const auto& t : tagged_triangles(surfaces, tag, mesh.points.cols(), source + " surfaces"))
      for (int a : triangle_nodes(t))
        for (int i = 0; i < 3; ++i) cons.fixed[3 * a + i] = 1;
  for (const auto& [tag, held] : p.fixed_components)
    for (const auto& t : tagged_triangles(surfaces, tag, mesh.points.cols(), source + " surfaces"))
      for (int a : triangle_nodes(t))
        for (int i = 0; i < 3; ++i)
          if (held[i]) cons.fixed[3 * a + i] = 1;
  auto& springs = cons.springs;
  const bool damped = std::any_of(p.springs.begin(), p.springs.end(),
                                  [](const auto& s) { return s.damping > 0 && !s.normal; });
  for (const auto& sp : p.springs) {
    const auto triangles =
        tagged_triangles(surfaces, sp.tag, mesh.points.cols(), source + " surfaces");
    if (sp.normal) {
      if (quadratic) fail_input("{}: normal springs take linear cells", source);
      cons.normal_springs.push_back(normal_springs(mesh.points, outward(mesh, triangles),
                                                   sp.stiffness, sp.damping, sp.normal_kind));
      continue;
    }
    const NodeAreas a = node_areas(mesh, triangles);
    springs.nodes.insert(springs.nodes.end(), a.nodes.begin(), a.nodes.end());
    for (std::size_t i = 0; i < a.nodes.size(); ++i) {
      springs.stiffness.push_back(sp.stiffness * a.area[i]);
      if (damped) springs.damping.push_back(sp.damping * a.area[i]);
    }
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
    face.symmetric_tangent = p.face_symmetric_tangent;
    if (quadratic)
      for (const auto& t : face.triangles) {
        const std::vector<int> q = triangle_nodes(t);
        face.edge_nodes.push_back({q[3], q[4], q[5]});
      }
    faces.push_back(std::move(face));
  }
  setup.mechanics = std::make_unique<Mechanics>(solid, cons, cavities, faces);
  return setup;
}

StaticResult run_static_problem(const StaticProblem& p, const TetMesh& mesh,
                                const SurfaceMesh& surfaces, const std::string& source,
                                const Points* initial) {
  if (p.dynamics) fail_input("{}: a dynamic problem (heart-simulate --dynamic)", p.source);
  ProblemSetup setup = setup_problem(p, mesh, surfaces, source);
  const auto& quadratic = setup.quadratic;
  Mechanics& mech = *setup.mechanics;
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
