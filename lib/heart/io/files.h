#pragma once
// Opening files with messages that name them. Outputs are opened on the temporary path that
// heart::cli::OutputFiles hands out.
#include <filesystem>
#include <fstream>
#include <string>

namespace heart::io {

// InputError when path is missing, a folder, or unreadable.
void require_readable(const std::filesystem::path& path);
std::ifstream open_input(const std::filesystem::path& path, bool binary = false);
std::ofstream open_output(const std::filesystem::path& path, bool binary = false);
void close_output(std::ofstream& out, const std::filesystem::path& path);

// Lower-case extension including compound ones: ".nii.gz", ".vtu".
std::string extension(const std::filesystem::path& path);

}  // namespace heart::io
