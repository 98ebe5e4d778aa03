#include "heart/io/files.h"

#include <algorithm>
#include <cctype>

#include "heart/core/error.h"

namespace heart::io {

namespace fs = std::filesystem;

void require_readable(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail_input("{}: no such file", path.string());
  if (fs::is_directory(path, ec)) fail_input("{}: is a folder, expected a file", path.string());
  std::ifstream probe(path);
  if (!probe) fail_input("{}: cannot be read", path.string());
}

std::ifstream open_input(const fs::path& path, bool binary) {
  require_readable(path);
  std::ifstream in(path, binary ? std::ios::binary : std::ios::in);
  if (!in) fail_input("{}: cannot be opened", path.string());
  return in;
}

std::ofstream open_output(const fs::path& path, bool binary) {
  std::ofstream out(path, binary ? std::ios::binary | std::ios::out : std::ios::out);
  if (!out) fail_runtime("{}: cannot be written", path.string());
  return out;
}

void close_output(std::ofstream& out, const fs::path& path) {
  out.close();
  if (!out) fail_runtime("{}: write failed", path.string());
}

std::string extension(const fs::path& path) {
  std::string name = path.filename().string();
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* compound : {".nii.gz", ".vtk.gz"})
    if (name.size() > std::char_traits<char>::length(compound) && name.ends_with(compound))
      return compound;
  const auto dot = name.rfind('.');
  return dot == std::string::npos ? std::string() : name.substr(dot);
}

}  // namespace heart::io
