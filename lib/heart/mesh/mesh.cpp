#include "heart/mesh/mesh.h"

#include <algorithm>

#include "heart/core/error.h"

namespace heart {

std::vector<int> unique_nodes(const std::vector<Triangle>& triangles) {
  std::vector<int> v;
  v.reserve(3 * triangles.size());
  for (const auto& t : triangles) v.insert(v.end(), t.begin(), t.end());
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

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
