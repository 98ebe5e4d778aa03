#include "heart/io/input_limits.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "heart/core/error.h"

namespace heart::io {
namespace fs = std::filesystem;

InputLimits parse_input_limits(const std::string& spec) {
  InputLimits l;
  struct Key {
    const char* name;
    double InputLimits::*field;
  };
  const Key keys[] = {{"points", &InputLimits::points},   {"cells", &InputLimits::cells},
                      {"voxels", &InputLimits::voxels},   {"components", &InputLimits::components},
                      {"columns", &InputLimits::columns}, {"text_bytes", &InputLimits::text_bytes},
                      {"depth", &InputLimits::depth}};
  std::istringstream in(spec);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.find_first_not_of(" \t") == std::string::npos) continue;
    const auto eq = item.find('=');
    std::string key = item.substr(0, eq);
    key.erase(0, key.find_first_not_of(" \t"));
    key.erase(key.find_last_not_of(" \t") + 1);
    const Key* k = nullptr;
    for (const auto& c : keys)
      if (key == c.name) k = &c;
    if (!k || eq == std::string::npos)
      fail_input(
          "HEART_INPUT_LIMITS: '{}' is not KEY=NUMBER with KEY one of points, cells, "
          "voxels, components, columns, text_bytes, depth",
          item);
    std::string value = item.substr(eq + 1);
    value.erase(0, value.find_first_not_of(" \t"));
    value.erase(value.find_last_not_of(" \t") + 1);
    double v = 0;
    auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
    if (value.empty() || ec != std::errc() || ptr != value.data() + value.size() ||
        !std::isfinite(v) || v <= 0)
      fail_input("HEART_INPUT_LIMITS: {} = '{}', expected a positive number", key, value);
    l.*(k->field) = v;
  }
  return l;
}

const InputLimits& input_limits() {
  static const InputLimits limits = [] {
    const char* spec = std::getenv("HEART_INPUT_LIMITS");
    return spec ? parse_input_limits(spec) : InputLimits{};
  }();
  return limits;
}

void check_count(const fs::path& file, std::string_view what, double claimed, double limit,
                 std::string_view key) {
  if (!(claimed >= 0) || claimed != std::floor(claimed))
    fail_input("{}: {} is {}, expected a whole number >= 0", file.string(), what, claimed);
  if (claimed > limit)
    fail_input(
        "{}: {} claims {:.0f}, above the limit of {:.0f} (HEART_INPUT_LIMITS={}=... "
        "raises it)",
        file.string(), what, claimed, limit, key);
}

void check_inflation(const fs::path& file, std::string_view what, double decoded_bytes,
                     double stored_bytes) {
  if (decoded_bytes > kMaxDeflateRatio * stored_bytes + 1024)
    fail_input(
        "{}: {} claims {:.0f} bytes from {:.0f} stored, more than zlib can inflate "
        "(at most {:.0f}:1)",
        file.string(), what, decoded_bytes, stored_bytes, kMaxDeflateRatio);
}

std::uintmax_t file_bytes(const fs::path& file) {
  std::error_code ec;
  const auto n = fs::file_size(file, ec);
  if (ec) fail_input("{}: cannot be read ({})", file.string(), ec.message());
  return n;
}

void check_text_size(const fs::path& file) {
  const double n = static_cast<double>(file_bytes(file));
  if (n > input_limits().text_bytes)
    fail_input(
        "{}: {:.0f} bytes, above the limit of {:.0f} for a text file "
        "(HEART_INPUT_LIMITS=text_bytes=... raises it)",
        file.string(), n, input_limits().text_bytes);
}

}  // namespace heart::io
