#include "heart/mesh/mesh.h"

#include "heart/core/error.h"

namespace heart {

const DataArray& require_array(const ArrayMap& arrays, const std::string& name, int components,
                               std::size_t tuples, const std::string& source) {
  auto it = arrays.find(name);
  if (it == arrays.end()) fail_input("{}: no array '{}'", source, name);
  const DataArray& a = it->second;
  if (a.components != components)
    fail_input("{}: array '{}' has {} components, expected {}", source, name, a.components,
               components);
  if (a.tuples() != tuples)
    fail_input("{}: array '{}' has {} tuples, expected {}", source, name, a.tuples(), tuples);
  return a;
}

}  // namespace heart
