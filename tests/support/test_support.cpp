#include "support/test_support.h"

#include "heart/io/csv.h"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace heart::test {
namespace fs = std::filesystem;

namespace {
struct Root {
  fs::path path;
  Root() {
    std::string tmpl = (fs::temp_directory_path() / "heartcal-test-XXXXXX").string();
    path = mkdtemp(tmpl.data());
  }
  ~Root() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};
}  // namespace

fs::path temp_dir() {
  static Root root;
  static int counter = 0;
  fs::path d = root.path / std::to_string(counter++);
  fs::create_directories(d);
  return d;
}

RunResult run_tool(const std::string& tool, const std::string& args) {
  const fs::path err = temp_dir() / "stderr.txt";
  const std::string cmd = fmt::format("{}/{} {} 2> {}", HEART_TOOLS_DIR, tool, args, err.string());
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(err)};
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

SurfaceMesh closed_ellipsoid(double a, double b, double c, int nt, int np) {
  SurfaceMesh s;
  const double pi = std::acos(-1.0);
  s.points.resize(3, 2 + nt * (np - 1));
  s.points.col(0) = Eigen::Vector3d(0, 0, -c);
  s.points.col(1) = Eigen::Vector3d(0, 0, c);
  auto id = [&](int i, int k) { return 2 + (i - 1) * nt + (k % nt); };
  for (int i = 1; i < np; ++i) {
    const double phi = -pi / 2 + pi * i / np;
    for (int k = 0; k < nt; ++k) {
      const double th = 2 * pi * k / nt;
      s.points.col(id(i, k)) = Eigen::Vector3d(a * std::cos(phi) * std::cos(th),
                                               b * std::cos(phi) * std::sin(th), c * std::sin(phi));
    }
  }
  for (int k = 0; k < nt; ++k) {
    s.triangles.push_back({0, id(1, k + 1), id(1, k)});
    s.triangles.push_back({1, id(np - 1, k), id(np - 1, k + 1)});
  }
  for (int i = 1; i < np - 1; ++i)
    for (int k = 0; k < nt; ++k) {
      s.triangles.push_back({id(i, k), id(i, k + 1), id(i + 1, k + 1)});
      s.triangles.push_back({id(i, k), id(i + 1, k + 1), id(i + 1, k)});
    }
  return s;
}

std::map<std::string, double> read_quantities(const fs::path& path) {
  const io::Table t = io::read_csv(path);
  const auto& names = t.text("quantity");
  const auto values = t.numbers("value");
  std::map<std::string, double> q;
  for (std::size_t i = 0; i < names.size(); ++i) q[names[i]] = values[i];
  return q;
}

}  // namespace heart::test
