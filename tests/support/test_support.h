#pragma once
#include <filesystem>
#include <map>
#include <string>

#include "heart/mesh/mesh.h"

namespace heart::test {

// A fresh empty folder for one test, removed at the end of the test program's run.
std::filesystem::path temp_dir();

struct RunResult {
  int exit_code;
  std::string err;  // what the tool wrote on stderr
};
// Runs a heart-* tool from the build with the given arguments (a shell command line).
RunResult run_tool(const std::string& tool, const std::string& args);

std::string read_text(const std::filesystem::path& path);

// A quantity,value summary file (heart-simulate --summary, heart-unload --summary) as a map.
std::map<std::string, double> read_quantities(const std::filesystem::path& path);

// Closed triangulated ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 = 1 (UV sphere), outward normals.
SurfaceMesh closed_ellipsoid(double a, double b, double c, int n_theta, int n_phi);

}  // namespace heart::test
