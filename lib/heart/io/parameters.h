#pragma once
// Model parameters in YAML. Every value may carry a unit ("7 MPa", "120 mmHg", "900 mm/s"); a
// bare number is in the unit the schema names. Unknown keys and out-of-range values are input
// errors that name the file, line and key. Nested maps flatten to dotted keys (active.sigma0).
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace heart::io {

struct ParameterSpec {
  std::string key;
  std::string unit;  // unit of bare numbers and of min, max, default_value
  double default_value = 0, min = 0, max = 0;  // min, max: what the model accepts
  std::string description;
  // The range a sensitivity sweep explores (the paper's Table 1 where it gives one); equal
  // when there is none.
  double range_lo = 0, range_hi = 0;
  bool has_range() const { return range_lo < range_hi; }
};

class ParameterSchema {
 public:
  explicit ParameterSchema(std::vector<ParameterSpec> specs);
  const ParameterSpec* find(const std::string& key) const;
  const std::vector<ParameterSpec>& specs() const { return specs_; }

 private:
  std::vector<ParameterSpec> specs_;
};

class Parameters {
 public:
  Parameters(const ParameterSchema& schema);  // all defaults
  double si(const std::string& key) const;    // SI value
  void set_si(const std::string& key, double value);
  const ParameterSchema& schema() const { return *schema_; }

 private:
  const ParameterSchema* schema_;
  std::map<std::string, double> values_;
};

Parameters read_parameters(const std::filesystem::path& path, const ParameterSchema& schema);
Parameters parse_parameters(const std::string& yaml, const std::string& source,
                            const ParameterSchema& schema);
// Writes every parameter in its schema unit, with the unit spelled out, nested by the dots of
// the keys, each with its description, accepted bounds and sweep range as a comment.
void write_parameters(const std::filesystem::path& path, const Parameters& params);

}  // namespace heart::io
