#include "heart/calibrate/design.h"

#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <fmt/format.h>

#include <cmath>
#include <fstream>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/files.h"
#include "heart/io/yaml_files.h"

namespace heart::calibrate {
namespace {

int levels_of(const VariedParameter& v, int levels) {
  const int l = v.levels > 0 ? v.levels : levels;
  if (l < 2) fail_input("parameter '{}': at least 2 levels are needed (got {})", v.key, l);
  return l;
}

double level_theta(const VariedParameter& v, int k, int levels) {
  const double a = v.to_theta(v.lo), b = v.to_theta(v.hi);
  return a + (b - a) * k / (levels - 1);
}

std::string column_name(const VariedParameter& v) {
  return v.key + "_" + v.unit;
}

Study make_study(const std::string& kind, const ParameterSpace& space, const io::Parameters& base) {
  Study s(base.schema());
  s.kind = kind;
  s.space = space;
  s.base = base;
  return s;
}

}  // namespace

Eigen::MatrixXd Study::sigma_matrix() const {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(space.size()),
                    static_cast<Eigen::Index>(runs.size()));
  for (std::size_t j = 0; j < runs.size(); ++j) m.col(static_cast<Eigen::Index>(j)) = runs[j].theta;
  return m;
}

Study one_at_a_time_design(const ParameterSpace& space, const io::Parameters& base, int levels) {
  Study s = make_study("oat", space, base);
  const Eigen::VectorXd t0 = space.theta(base);
  s.runs.push_back({"centre", -1, t0});
  for (std::size_t i = 0; i < space.size(); ++i) {
    const int l = levels_of(space[i], levels);
    for (int k = 0; k < l; ++k) {
      Eigen::VectorXd t = t0;
      t[static_cast<Eigen::Index>(i)] = level_theta(space[i], k, l);
      s.runs.push_back({"oat", static_cast<int>(i), t});
    }
  }
  return s;
}

Study grid_design(const ParameterSpace& space, const io::Parameters& base, int levels) {
  if (space.size() != 2)
    fail_input("a grid design takes exactly two parameters (got {})", space.size());
  Study s = make_study("grid", space, base);
  const Eigen::VectorXd t0 = space.theta(base);
  const int la = levels_of(space[0], levels), lb = levels_of(space[1], levels);
  for (int a = 0; a < la; ++a)
    for (int b = 0; b < lb; ++b) {
      Eigen::VectorXd t = t0;
      t[0] = level_theta(space[0], a, la);
      t[1] = level_theta(space[1], b, lb);
      s.runs.push_back({"grid", -1, t});
    }
  return s;
}

Study sigma_design(const ParameterSpace& space, const io::Parameters& base,
                   const Eigen::VectorXd& sd, const UtSettings& ut, int iteration) {
  Study s = make_study("sigma", space, base);
  s.ut = ut;
  s.sd = sd;
  s.iteration = iteration;
  const UtWeights w = ut_weights(static_cast<int>(space.size()), ut);
  const Eigen::MatrixXd pts = sigma_points(space.theta(base), s.covariance(), w);
  for (Eigen::Index j = 0; j < pts.cols(); ++j)
    s.runs.push_back({j == 0 ? "centre" : "sigma", -1, pts.col(j)});
  return s;
}

std::string run_name(std::size_t index) {
  return fmt::format("runs/{:03d}", index);
}

void write_study(const Study& s, const std::filesystem::path& folder, cli::OutputFiles& out) {
  YAML::Emitter y;
  y << YAML::BeginMap << YAML::Key << "kind" << YAML::Value << s.kind;
  if (s.kind == "sigma") {
    y << YAML::Key << "iteration" << YAML::Value << s.iteration;
    y << YAML::Key << "ut" << YAML::Value << YAML::BeginMap << YAML::Key << "alpha" << YAML::Value
      << fmt::format("{}", s.ut.alpha) << YAML::Key << "beta" << YAML::Value
      << fmt::format("{}", s.ut.beta) << YAML::Key << "kappa" << YAML::Value
      << fmt::format("{}", s.ut.kappa) << YAML::EndMap;
  }
  y << YAML::Key << "parameters" << YAML::Value << YAML::BeginMap;
  for (std::size_t i = 0; i < s.space.size(); ++i) {
    const VariedParameter& v = s.space[i];
    y << YAML::Key << v.key << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "range" << YAML::Value << YAML::Flow << YAML::BeginSeq
      << fmt::format("{}", v.to_unit(v.lo)) + " " + v.unit
      << fmt::format("{}", v.to_unit(v.hi)) + " " + v.unit << YAML::EndSeq;
    y << YAML::Key << "transform" << YAML::Value
      << (v.transform == Transform::log ? "log" : "linear");
    if (v.levels > 0) y << YAML::Key << "levels" << YAML::Value << v.levels;
    if (s.kind == "sigma")
      y << YAML::Key << "sd" << YAML::Value
        << fmt::format("{}", s.sd[static_cast<Eigen::Index>(i)]);
    y << YAML::EndMap;
  }
  y << YAML::EndMap << YAML::EndMap;
  {
    const auto path = out.add(folder / "design.yaml");
    std::ofstream f = io::open_output(path);
    f << "# heartcal study: written by heart-sweep plan or heart-ut sigma; sd in the parameter's\n"
         "# coordinates (ln x for a log transform)\n"
      << y.c_str() << "\n";
    io::close_output(f, path);
  }
  io::write_parameters(out.add(folder / "base.yaml"), s.base);

  // Each run's complete parameter set, once: its values fill design.csv and its params.yaml.
  std::vector<io::Parameters> params;
  for (std::size_t j = 0; j < s.runs.size(); ++j) {
    std::vector<std::string> clipped;
    params.push_back(s.space.apply(s.base, s.runs[j].theta, &clipped));
    for (const auto& key : clipped)
      spdlog::warn("run {}: {} clipped into its accepted bounds", j, key);
  }
  io::Table table;
  std::vector<double> ids;
  std::vector<std::string> kinds, varied;
  for (std::size_t j = 0; j < s.runs.size(); ++j) {
    ids.push_back(static_cast<double>(j));
    kinds.push_back(s.runs[j].kind);
    varied.push_back(s.runs[j].varied >= 0 ? s.space[static_cast<std::size_t>(s.runs[j].varied)].key
                                           : std::string());
  }
  table.add("run", ids);
  table.add_text("kind", kinds);
  table.add_text("varied", varied);
  for (std::size_t i = 0; i < s.space.size(); ++i) {
    std::vector<double> col;
    for (const auto& p : params) col.push_back(s.space[i].to_unit(p.si(s.space[i].key)));
    table.add(column_name(s.space[i]), col, 12);
  }
  io::write_csv(out.add(folder / "design.csv"), table);
  for (std::size_t j = 0; j < s.runs.size(); ++j)
    io::write_parameters(out.add(folder / run_name(j) / "params.yaml"), params[j]);
}

Study read_study(const std::filesystem::path& folder, const io::ParameterSchema& schema) {
  return io::with_yaml_errors((folder / "design.yaml").string(), [&] {
    const auto yaml_path = folder / "design.yaml";
    Study s(schema);
    s.space = read_space(yaml_path, schema, true);
    const YAML::Node root = io::load_yaml_file(yaml_path);
    if (!root["kind"]) fail_input("{}: no 'kind'", yaml_path.string());
    s.kind = root["kind"].as<std::string>();
    if (s.kind != "oat" && s.kind != "grid" && s.kind != "sigma")
      fail_input("{}: kind '{}' (expected oat, grid or sigma)", yaml_path.string(), s.kind);
    if (s.kind == "sigma") {
      const YAML::Node ut = root["ut"];
      if (!ut || !ut["alpha"] || !ut["beta"] || !ut["kappa"])
        fail_input("{}: a sigma design needs ut: {{alpha, beta, kappa}}", yaml_path.string());
      s.ut = {ut["alpha"].as<double>(), ut["beta"].as<double>(), ut["kappa"].as<double>()};
      s.iteration = root["iteration"] ? root["iteration"].as<int>() : 1;
      s.sd.resize(static_cast<Eigen::Index>(s.space.size()));
      for (std::size_t i = 0; i < s.space.size(); ++i) {
        const YAML::Node sd = root["parameters"][s.space[i].key]["sd"];
        if (!sd) fail_input("{}: {} has no sd", yaml_path.string(), s.space[i].key);
        s.sd[static_cast<Eigen::Index>(i)] = sd.as<double>();
      }
    }
    s.base = io::read_parameters(folder / "base.yaml", schema);
    const io::Table t = io::read_csv(folder / "design.csv");
    const auto ids = t.numbers("run");
    const auto& kinds = t.text("kind");
    const auto& varied = t.text("varied");
    std::vector<std::vector<double>> cols;
    for (std::size_t i = 0; i < s.space.size(); ++i)
      cols.push_back(t.numbers(column_name(s.space[i])));
    for (std::size_t j = 0; j < ids.size(); ++j) {
      if (ids[j] != static_cast<double>(j))
        fail_input("{}: row {} has run {} (expected {})", t.source(), j + 1, ids[j], j);
      DesignRun r;
      r.kind = kinds[j];
      for (std::size_t i = 0; i < s.space.size(); ++i)
        if (varied[j] == s.space[i].key) r.varied = static_cast<int>(i);
      r.theta.resize(static_cast<Eigen::Index>(s.space.size()));
      for (std::size_t i = 0; i < s.space.size(); ++i)
        r.theta[static_cast<Eigen::Index>(i)] =
            s.space[i].to_theta(cols[i][j] * units::parse_unit(s.space[i].unit).to_si);
      s.runs.push_back(r);
    }
    if (s.runs.empty()) fail_input("{}: no runs", t.source());
    return s;
  });
}

}  // namespace heart::calibrate
