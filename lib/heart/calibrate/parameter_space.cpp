#include "heart/calibrate/parameter_space.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/files.h"
#include "heart/io/yaml_files.h"

namespace heart::calibrate {

double VariedParameter::to_theta(double x) const {
  return transform == Transform::log ? std::log(x) : x;
}

double VariedParameter::to_x(double theta) const {
  return transform == Transform::log ? std::exp(theta) : theta;
}

double VariedParameter::prior_sd() const {
  return 0.5 * (to_theta(hi) - to_theta(lo));
}

double VariedParameter::to_unit(double si) const {
  return si / units::parse_unit(unit).to_si;
}

Eigen::VectorXd ParameterSpace::theta(const io::Parameters& p) const {
  Eigen::VectorXd t(size());
  for (std::size_t i = 0; i < size(); ++i) {
    const double x = p.si(params_[i].key);
    if (params_[i].transform == Transform::log && !(x > 0))
      fail_input("parameter '{}' = {} {} must be positive to be varied in log coordinates",
                 params_[i].key, params_[i].to_unit(x), params_[i].unit);
    t[static_cast<Eigen::Index>(i)] = params_[i].to_theta(x);
  }
  return t;
}

Eigen::VectorXd ParameterSpace::prior_sd() const {
  Eigen::VectorXd sd(size());
  for (std::size_t i = 0; i < size(); ++i) sd[static_cast<Eigen::Index>(i)] = params_[i].prior_sd();
  return sd;
}

io::Parameters ParameterSpace::apply(const io::Parameters& base, const Eigen::VectorXd& theta,
                                     std::vector<std::string>* clipped) const {
  io::Parameters p = base;
  for (std::size_t i = 0; i < size(); ++i) {
    const VariedParameter& v = params_[i];
    double x = v.to_x(theta[static_cast<Eigen::Index>(i)]);
    if (!std::isfinite(x)) fail_runtime("parameter '{}' is not finite ({})", v.key, x);
    if (x < v.min || x > v.max) {
      x = std::clamp(x, v.min, v.max);
      if (clipped) clipped->push_back(v.key);
    }
    p.set_si(v.key, x);
  }
  return p;
}

namespace {

VariedParameter from_spec(const io::ParameterSpec& s) {
  VariedParameter v;
  const double to_si = units::parse_unit(s.unit).to_si;
  v.key = s.key;
  v.unit = s.unit;
  v.lo = s.range_lo * to_si;
  v.hi = s.range_hi * to_si;
  v.min = s.min * to_si;
  v.max = s.max * to_si;
  v.transform = v.lo > 0 ? Transform::log : Transform::linear;
  return v;
}

const io::ParameterSpec& spec_for(const std::string& key, const io::ParameterSchema& schema,
                                  const std::string& where) {
  const io::ParameterSpec* s = schema.find(key);
  if (!s)
    fail_input("{}unknown parameter '{}' (heart-simulate --print-defaults lists them)", where, key);
  return *s;
}

void check_range(const VariedParameter& v, const std::string& where) {
  if (!(v.lo < v.hi))
    fail_input("{}parameter '{}' needs a range lo < hi (got {} .. {} {})", where, v.key,
               v.to_unit(v.lo), v.to_unit(v.hi), v.unit);
  if (v.lo < v.min || v.hi > v.max)
    fail_input("{}parameter '{}': range {} .. {} {} leaves the accepted bounds {} .. {} {}", where,
               v.key, v.to_unit(v.lo), v.to_unit(v.hi), v.unit, v.to_unit(v.min), v.to_unit(v.max),
               v.unit);
  if (v.transform == Transform::log && !(v.lo > 0))
    fail_input("{}parameter '{}': a log transform needs a positive range (got {} .. {} {})", where,
               v.key, v.to_unit(v.lo), v.to_unit(v.hi), v.unit);
}

}  // namespace

ParameterSpace space_from_keys(const std::string& keys, const io::ParameterSchema& schema) {
  std::vector<VariedParameter> out;
  std::set<std::string> seen;
  std::stringstream ss(keys);
  for (std::string key; std::getline(ss, key, ',');) {
    key.erase(0, key.find_first_not_of(" \t"));
    key.erase(key.find_last_not_of(" \t") + 1);
    if (key.empty()) continue;
    if (!seen.insert(key).second) fail_input("parameter '{}' is named twice", key);
    const io::ParameterSpec& s = spec_for(key, schema, "");
    if (!s.has_range())
      fail_input("parameter '{}' has no sweep range in the schema: give one in a space file", key);
    out.push_back(from_spec(s));
  }
  if (out.empty()) fail_input("no parameters named (expected a comma-separated list of keys)");
  return ParameterSpace(std::move(out));
}

ParameterSpace space_with_all_ranges(const io::ParameterSchema& schema) {
  std::vector<VariedParameter> out;
  for (const auto& s : schema.specs())
    if (s.has_range()) out.push_back(from_spec(s));
  return ParameterSpace(std::move(out));
}

ParameterSpace read_space(const std::filesystem::path& path, const io::ParameterSchema& schema,
                          bool study) {
  return io::with_yaml_errors(path.string(), [&] {
    const std::string src = path.string();
    const YAML::Node root = io::load_yaml_file(path);
    if (!root.IsMap() || !root["parameters"] || !root["parameters"].IsMap())
      fail_input("{}: expected a map 'parameters:' of schema keys", src);
    for (const auto& kv : root) {
      const std::string k = kv.first.as<std::string>();
      if (k != "parameters" && !(study && (k == "kind" || k == "ut" || k == "iteration")))
        fail_input("{}:{}: unknown key '{}' (expected 'parameters')", src, kv.first.Mark().line + 1,
                   k);
    }
    std::vector<VariedParameter> out;
    for (const auto& kv : root["parameters"]) {
      const std::string key = kv.first.as<std::string>();
      const std::string where = fmt::format("{}:{}: ", src, kv.first.Mark().line + 1);
      for (const auto& v : out)
        if (v.key == key) fail_input("{}parameter '{}' is named twice", where, key);
      VariedParameter v = from_spec(spec_for(key, schema, where));
      const YAML::Node& node = kv.second;
      if (!node.IsNull() && !node.IsMap())
        fail_input("{}parameter '{}': expected a map with range, levels, transform", where, key);
      bool transform_given = false;
      if (node.IsMap()) {
        for (const auto& field : node) {
          const std::string name = field.first.as<std::string>();
          const std::string at = fmt::format("{}:{}: ", src, field.first.Mark().line + 1);
          const YAML::Node& value = field.second;
          if (name == "range") {
            if (!value.IsSequence() || value.size() != 2)
              fail_input("{}{}.range: expected [lo, hi] with units", at, key);
            double r[2];
            for (int k = 0; k < 2; ++k) {
              try {
                r[k] = units::parse_quantity(value[k].as<std::string>(), v.unit);
              } catch (const std::exception& e) {
                fail_input("{}{}.range: {}", at, key, e.what());
              }
            }
            v.lo = r[0];
            v.hi = r[1];
          } else if (name == "levels") {
            try {
              v.levels = value.as<int>();
            } catch (const YAML::Exception&) {
              fail_input("{}{}.levels: expected a whole number", at, key);
            }
            if (v.levels < 2 || v.levels > 1000)
              fail_input("{}{}.levels: {} (expected 2 to 1000)", at, key, v.levels);
          } else if (name == "transform") {
            const std::string t = value.as<std::string>();
            if (t == "log")
              v.transform = Transform::log;
            else if (t == "linear")
              v.transform = Transform::linear;
            else
              fail_input("{}{}.transform: '{}' (expected log or linear)", at, key, t);
            transform_given = true;
          } else if (!(study && name == "sd")) {
            fail_input("{}{}: unknown field '{}' (expected range, levels, transform)", at, key,
                       name);
          }
        }
      }
      if (!transform_given) v.transform = v.lo > 0 ? Transform::log : Transform::linear;
      check_range(v, where);
      out.push_back(v);
    }
    if (out.empty()) fail_input("{}: 'parameters' is empty", src);
    return ParameterSpace(std::move(out));
  });
}

}  // namespace heart::calibrate
