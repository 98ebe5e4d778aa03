#include "heart/io/yaml_files.h"

#include <fstream>
#include <iterator>

#include "heart/core/error.h"
#include "heart/io/files.h"
#include "heart/io/input_limits.h"

namespace heart::io {
namespace {

// Walks the tree as a reader would, aliases included, and stops at the first limit passed.
void check_tree(const YAML::Node& node, int depth, double& visited, const std::string& source) {
  if (++visited > kMaxYamlNodes)
    fail_input("{}: more than {:.0f} YAML nodes once aliases are expanded", source, kMaxYamlNodes);
  if (depth > input_limits().depth)
    fail_input(
        "{}:{}: YAML nested deeper than {:.0f} levels (HEART_INPUT_LIMITS=depth=... "
        "raises it)",
        source, node.Mark().line + 1, input_limits().depth);
  if (node.IsMap()) {
    for (const auto& kv : node) {
      check_tree(kv.first, depth + 1, visited, source);
      check_tree(kv.second, depth + 1, visited, source);
    }
  } else if (node.IsSequence()) {
    for (const auto& v : node) check_tree(v, depth + 1, visited, source);
  }
}

}  // namespace

YAML::Node load_yaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail_input("{}:{}: malformed YAML: {}", source, e.mark.line + 1, e.msg);
  }
  double visited = 0;
  check_tree(root, 0, visited, source);
  return root;
}

YAML::Node load_yaml_file(const std::filesystem::path& path) {
  std::ifstream in = open_input(path);
  check_text_size(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return load_yaml(text, path.string());
}

}  // namespace heart::io
