#pragma once
// Atomic outputs: every file is written under a temporary name in its own folder and renamed
// when the whole job has succeeded, so an interrupted or failed run never leaves a truncated
// file that Make would take as up to date.
#include <filesystem>
#include <vector>

namespace heart::cli {

class OutputFiles {
 public:
  OutputFiles() = default;
  ~OutputFiles();  // removes the temporaries of an uncommitted set
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  // Registers a final path and returns the temporary path to write it to (same folder, same
  // extension, so writers that look at the extension behave). Creates the parent folder.
  std::filesystem::path add(const std::filesystem::path& final_path);

  // Renames every temporary to its final name.
  void commit();

 private:
  struct Entry {
    std::filesystem::path temp, final;
  };
  std::vector<Entry> entries_;
  bool committed_ = false;
};

}  // namespace heart::cli
