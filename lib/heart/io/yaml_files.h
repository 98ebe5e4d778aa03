#pragma once
// Loading YAML input (parameters, problems, designs, studies) with the checks every reader
// needs: the file's size, the nesting depth, and the size of the tree once aliases are
// expanded (a few lines of anchors can name 2^30 nodes), all within heart/io/input_limits.h,
// so that walking the tree afterwards is bounded. Malformed YAML is an InputError naming the
// source and line.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>

#include "heart/core/error.h"

namespace heart::io {

YAML::Node load_yaml(const std::string& text, const std::string& source);
YAML::Node load_yaml_file(const std::filesystem::path& path);

// The nodes a walk of the tree visits (aliases counted each time they are met), at most this.
constexpr double kMaxYamlNodes = 1e6;

// Runs read() (a walk of a loaded tree), turning a yaml-cpp exception met on the way (a value
// of the wrong kind: a map where a scalar was expected, say) into an InputError naming the
// source and line, as every reader of user YAML must.
template <class Read>
auto with_yaml_errors(const std::string& source, Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const YAML::Exception& e) {
    fail_input("{}:{}: {}", source, e.mark.line + 1, e.msg);
  }
}

}  // namespace heart::io
