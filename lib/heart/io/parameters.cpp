#include "heart/io/parameters.h"

#include <yaml-cpp/yaml.h>

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/csv.h"
#include "heart/io/files.h"
#include "heart/io/yaml_files.h"

namespace heart::io {

ParameterSchema::ParameterSchema(std::vector<ParameterSpec> specs) : specs_(std::move(specs)) {}

const ParameterSpec* ParameterSchema::find(const std::string& key) const {
  for (const auto& s : specs_)
    if (s.key == key) return &s;
  return nullptr;
}

Parameters::Parameters(const ParameterSchema& schema) : schema_(&schema) {
  for (const auto& s : schema.specs())
    values_[s.key] = s.default_value * units::parse_unit(s.unit).to_si;
}

double Parameters::si(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) fail_runtime("parameter '{}' is not in the schema", key);
  return it->second;
}

void Parameters::set_si(const std::string& key, double value) {
  const ParameterSpec* spec = schema_->find(key);
  if (!spec) fail_runtime("parameter '{}' is not in the schema", key);
  const double scale = units::parse_unit(spec->unit).to_si;
  if (value < spec->min * scale || value > spec->max * scale)
    fail_input("parameter '{}' = {} {} is outside [{}, {}] {}", key, value / scale, spec->unit,
               spec->min, spec->max, spec->unit);
  values_[key] = value;
}

namespace {

void flatten(const YAML::Node& node, const std::string& prefix, const std::string& source,
             Parameters& out) {
  for (const auto& kv : node) {
    const std::string key = prefix + kv.first.as<std::string>();
    const YAML::Node& value = kv.second;
    const int line = kv.first.Mark().line + 1;
    if (value.IsMap()) {
      flatten(value, key + ".", source, out);
      continue;
    }
    const ParameterSpec* spec = out.schema().find(key);
    if (!spec) fail_input("{}:{}: unknown parameter '{}'", source, line, key);
    if (!value.IsScalar())
      fail_input("{}:{}: parameter '{}' must be a number with an optional unit", source, line, key);
    double si = 0;
    try {
      si = units::parse_quantity(value.as<std::string>(), spec->unit);
    } catch (const std::invalid_argument& e) {
      fail_input("{}:{}: parameter '{}': {}", source, line, key, e.what());
    }
    try {
      out.set_si(key, si);
    } catch (const InputError& e) {
      fail_input("{}:{}: {}", source, line, e.what());
    }
  }
}

}  // namespace

namespace {

Parameters parameters_from(const YAML::Node& root, const std::string& source,
                           const ParameterSchema& schema) {
  Parameters params(schema);
  if (root.IsNull()) return params;
  if (!root.IsMap()) fail_input("{}: expected a map of parameters at the top level", source);
  with_yaml_errors(source, [&] { flatten(root, "", source, params); });
  return params;
}

}  // namespace

Parameters parse_parameters(const std::string& yaml, const std::string& source,
                            const ParameterSchema& schema) {
  return parameters_from(load_yaml(yaml, source), source, schema);
}

Parameters read_parameters(const std::filesystem::path& path, const ParameterSchema& schema) {
  return parameters_from(load_yaml_file(path), path.string(), schema);
}

void write_parameters(const std::filesystem::path& path, const Parameters& params) {
  std::ostringstream out;
  std::vector<std::string> open;  // the map path written so far
  for (const auto& spec : params.schema().specs()) {
    std::vector<std::string> parts;
    for (std::size_t a = 0, b; a <= spec.key.size(); a = b + 1) {
      b = spec.key.find('.', a);
      if (b == std::string::npos) b = spec.key.size();
      parts.push_back(spec.key.substr(a, b - a));
    }
    std::size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common])
      ++common;
    open.resize(common);
    for (std::size_t k = common; k + 1 < parts.size(); ++k) {
      out << std::string(2 * k, ' ') << parts[k] << ":\n";
      open.push_back(parts[k]);
    }
    const double v = params.si(spec.key) / units::parse_unit(spec.unit).to_si;
    std::string comment = spec.description;
    comment += fmt::format(" [{} .. {}]", format_number(spec.min, 6), format_number(spec.max, 6));
    if (spec.has_range())
      comment += fmt::format(", sweep {} .. {}", format_number(spec.range_lo, 6),
                             format_number(spec.range_hi, 6));
    out << std::string(2 * (parts.size() - 1), ' ') << parts.back() << ": " << format_number(v, 12)
        << (spec.unit == "1" ? "" : " " + spec.unit) << "  # " << comment << "\n";
  }
  std::ofstream file = open_output(path);
  file << out.str();
  close_output(file, path);
}

}  // namespace heart::io
