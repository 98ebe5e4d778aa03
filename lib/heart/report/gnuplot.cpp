#include "heart/report/gnuplot.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "heart/core/error.h"
#include "heart/io/csv.h"

namespace heart::report {

bool gnuplot_available() {
  return std::system("command -v gnuplot >/dev/null 2>&1") == 0;
}

std::string data_block(const std::string& name, const std::vector<std::vector<double>>& rows) {
  std::ostringstream out;
  out << "$" << name << " << EOD\n";
  for (const auto& r : rows) {
    for (std::size_t k = 0; k < r.size(); ++k)
      out << (k ? " " : "") << (std::isfinite(r[k]) ? io::format_number(r[k], 9) : "NaN");
    out << "\n";
  }
  out << "EOD\n";
  return out.str();
}

std::string png_output(const std::filesystem::path& path, int width, int height) {
  std::ostringstream out;
  out << "set terminal pngcairo size " << width << "," << height
      << " font 'DejaVu Sans,11' noenhanced\nset output '" << path.string() << "'\n";
  return out.str();
}

void run_gnuplot(const std::string& script, const std::string& what) {
  if (!gnuplot_available())
    fail_runtime(
        "{}: gnuplot is not installed (Debian's gnuplot-nox; scripts/install-deps.sh "
        "installs it)",
        what);
  const auto dir = std::filesystem::temp_directory_path();
  const auto log = dir / ("heartcal-gnuplot-" + std::to_string(::getpid()) + ".log");
  const std::string cmd = "gnuplot 2> '" + log.string() + "'";
  FILE* pipe = popen(cmd.c_str(), "w");
  if (!pipe) fail_runtime("{}: cannot start gnuplot", what);
  std::fwrite(script.data(), 1, script.size(), pipe);
  const int status = pclose(pipe);
  std::ifstream in(log);
  std::string messages((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(log);
  if (status != 0) fail_runtime("{}: gnuplot failed:\n{}", what, messages);
}

}  // namespace heart::report
