#include "heart/cli/output_files.h"

#include <unistd.h>

#include <system_error>

#include "heart/core/error.h"

namespace heart::cli {

namespace fs = std::filesystem;

OutputFiles::~OutputFiles() {
  if (committed_) return;
  std::error_code ec;
  for (const auto& e : entries_) fs::remove(e.temp, ec);
}

fs::path OutputFiles::add(const fs::path& final_path) {
  if (final_path.empty()) fail_input("empty output path");
  const fs::path parent = final_path.parent_path();
  std::error_code ec;
  if (!parent.empty()) {
    fs::create_directories(parent, ec);
    if (ec) fail_runtime("cannot create folder {}: {}", parent.string(), ec.message());
  }
  fs::path temp = parent / fmt::format(".tmp-{}-{}-{}", getpid(), entries_.size(),
                                       final_path.filename().string());
  entries_.push_back({temp, final_path});
  return temp;
}

void OutputFiles::commit() {
  for (const auto& e : entries_) {
    std::error_code ec;
    if (!fs::exists(e.temp, ec)) fail_runtime("output {} was not written", e.final.string());
  }
  for (const auto& e : entries_) {
    std::error_code ec;
    fs::rename(e.temp, e.final, ec);
    if (ec)
      fail_runtime("cannot rename {} to {}: {}", e.temp.string(), e.final.string(), ec.message());
  }
  committed_ = true;
}

}  // namespace heart::cli
