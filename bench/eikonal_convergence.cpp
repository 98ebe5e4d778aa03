// Prints the Eikonal point-source error table of the README: max relative error on the
// 20 x 7 x 3 mm slab, source at its centre, exact values within the onset radius, for
// r = 1, r = 0.2 along x and r = 0.2 oblique to every axis, at 1, 0.5, 0.25 and 0.125 mm.
// Run by bench/eikonal.sh.
#include <Eigen/Geometry>

#include <cstdio>

#include "heart/core/units.h"
#include "heart/ep/eikonal.h"
#include "heart/phantom/benchmarks.h"

int main() {
  using namespace heart;
  using units::mm;
  const Eigen::Vector3d oblique = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, -2, 1).normalized()) *
                                  Eigen::Vector3d(1, 1, 1).normalized();
  struct Case {
    const char* name;
    double r;
    Eigen::Vector3d f;
  };
  const Case cases[] = {{"r = 1", 1.0, {1, 0, 0}},
                        {"r = 0.2 along x", 0.2, {1, 0, 0}},
                        {"r = 0.2 oblique", 0.2, oblique}};
  std::printf("%-18s %8s %14s %14s\n", "case", "h_mm", "err_r0_2mm_pct", "err_r0_0_pct");
  for (const Case& c : cases)
    for (double h : {1.0, 0.5, 0.25, 0.125}) {
      const TetMesh m = phantom::slab(Eigen::Vector3d(20, 7, 3) * mm, h * mm, c.f);
      const Eigen::Vector3d f = c.f.normalized();
      const std::vector<Eigen::Vector3d> fibres(m.tets.size(), f);
      const Eigen::Matrix3d M =
          f * f.transpose() + (Eigen::Matrix3d::Identity() - f * f.transpose()) / c.r;
      const Eigen::Vector3d src = Eigen::Vector3d(10, 3.5, 1.5) * mm;
      double err[2] = {0, 0};
      for (int k = 0; k < 2; ++k) {
        const EikonalSolver solver(m, fibres, {0.9, c.r, k == 0 ? 2 * mm : 0.0});
        const auto T = solver.solve(solver.point_onset(src, 0));
        for (Eigen::Index i = 0; i < m.points.cols(); ++i) {
          const Eigen::Vector3d d = m.points.col(i) - src;
          const double e = std::sqrt(d.dot(M * d)) / 0.9;
          if (e > 0) err[k] = std::max(err[k], std::abs(T[i] - e) / e);
        }
      }
      std::printf("%-18s %8.3f %14.4f %14.4f\n", c.name, h, 100 * err[0], 100 * err[1]);
    }
}
