#pragma once
// Figures by gnuplot (Debian's gnuplot-nox): a script with inline data blocks is piped to
// gnuplot, which writes PNG (pngcairo) files. One place knows how gnuplot is started and how
// its failures are reported.
#include <filesystem>
#include <string>
#include <vector>

namespace heart::report {

bool gnuplot_available();

// An inline data block "$name << EOD ... EOD" of whitespace-separated columns; NaN cells are
// written as "NaN" (gnuplot skips them); blank rows (empty vectors) separate data sets.
std::string data_block(const std::string& name, const std::vector<std::vector<double>>& rows);

// Runs the script; RuntimeError with gnuplot's messages when it fails, InputError-free.
void run_gnuplot(const std::string& script, const std::string& what);

// The terminal line for a PNG of the given size, set to write `path`.
std::string png_output(const std::filesystem::path& path, int width = 1000, int height = 700);

}  // namespace heart::report
