// Rule-based fibres on the phantom's mesh: helix angle, septum and RV rules, unit vectors.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>

#include "heart/core/error.h"
#include "heart/fibres/rule_based.h"
#include "heart/io/vtk_files.h"
#include "support/test_support.h"

using namespace heart;
namespace fs = std::filesystem;

namespace {
struct Phantom {
  TetMesh mesh;
  SurfaceMesh surfaces;
  FibreField field;
};
const Phantom& phantom_fibres() {
  static const Phantom p = [] {
    const fs::path d = test::temp_dir();
    EXPECT_EQ(test::run_tool("heart-phantom", fmt::format("-q -o {}/p.mha", d.string())).exit_code,
              0);
    EXPECT_EQ(
        test::run_tool("heart-mesh", fmt::format("-q {0}/p.mha -o {0}/m.vtu --surfaces {0}/s.vtp "
                                                 "--target-cells 40000",
                                                 d.string()))
            .exit_code,
        0);
    Phantom out{io::read_tet_mesh(d / "m.vtu"), io::read_surface(d / "s.vtp"), {}};
    out.field = rule_based_fibres(out.mesh, out.surfaces, {}, "s.vtp");
    return out;
  }();
  return p;
}
Eigen::Vector3d centroid(const TetMesh& m, std::size_t c) {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int v : m.tets[c]) x += m.points.col(v) / 4;
  return x;
}
}  // namespace

TEST(Fibres, UnitVectorsNoNanAndAxis) {
  const auto& p = phantom_fibres();
  ASSERT_EQ(p.field.fibre.size(), p.mesh.tets.size());
  for (const auto& f : p.field.fibre) ASSERT_NEAR(f.norm(), 1.0, 1e-12);
  for (double e : p.field.transmural) ASSERT_TRUE(e >= 0 && e <= 1);
  EXPECT_GT(p.field.long_axis.z(), 0.99);  // apex at -z, base at +z in the phantom
}

TEST(Fibres, HelixAngleFollowsTheLinearRuleInTheLvFreeWall) {
  // LV lateral wall (x < -20 mm, mid-ventricle): r is the outward radial direction.
  const auto& p = phantom_fibres();
  const Eigen::Vector3d u = p.field.long_axis;
  int n = 0;
  double worst = 0;
  for (std::size_t c = 0; c < p.mesh.tets.size(); ++c) {
    const Eigen::Vector3d x = centroid(p.mesh, c);
    if (!(x.x() < -20e-3 && std::abs(x.y()) < 10e-3 && x.z() > -30e-3 && x.z() < 0)) continue;
    const Eigen::Vector3d r = Eigen::Vector3d(x.x(), x.y(), 0).normalized();
    const Eigen::Vector3d circ = u.cross(r).normalized();
    const Eigen::Vector3d& f = p.field.fibre[c];
    const double measured = std::atan2(f.dot(u), f.dot(circ)) * 180 / M_PI;
    const double rule = 70 - 140 * p.field.transmural[c];
    worst = std::max(worst, std::abs(measured - rule));
    ++n;
  }
  EXPECT_GT(n, 100);
  EXPECT_LT(worst, 2.0);
}

TEST(Fibres, TransmuralRulesInTheSeptumAndRvFreeWall) {
  // Along the phantom's x axis at z = -10 mm: LV free wall -37..-27 mm (e 1 -> 0), septum
  // 27..37 mm (e 0 -> 1, LV endocardium to RV endocardium), RV free wall 76..80 mm (e 0 -> 1).
  const auto& p = phantom_fibres();
  auto mean_e = [&](double x0, double x1) {
    double s = 0;
    int n = 0;
    for (std::size_t c = 0; c < p.mesh.tets.size(); ++c) {
      const Eigen::Vector3d x = centroid(p.mesh, c);
      if (x.x() > x0 && x.x() < x1 && std::abs(x.y()) < 4e-3 && std::abs(x.z() + 10e-3) < 6e-3)
        s += p.field.transmural[c], ++n;
    }
    EXPECT_GT(n, 0) << x0;
    return n ? s / n : -1;
  };
  EXPECT_GT(mean_e(-37e-3, -34e-3), 0.7);  // LV free wall, epicardial side
  EXPECT_LT(mean_e(-30e-3, -27e-3), 0.3);  // LV free wall, endocardial side
  EXPECT_LT(mean_e(27e-3, 30e-3), 0.3);    // septum, LV side
  EXPECT_GT(mean_e(34e-3, 37e-3), 0.7);    // septum, RV side
  // (The meshed wall runs 75.5-79.5 mm: its surfaces lie at the label voxels' faces.)
  EXPECT_LT(mean_e(75.5e-3, 77.0e-3), 0.45);  // RV free wall, endocardial side
  EXPECT_GT(mean_e(78.0e-3, 80.5e-3), 0.55);  // RV free wall, epicardial side
}

TEST(Fibres, MissingTagsAreInputErrors) {
  const auto& p = phantom_fibres();
  SurfaceMesh s = p.surfaces;
  for (double& t : s.cell_data.at("tag").values) t = t == 3 ? 4 : t;
  EXPECT_THROW(rule_based_fibres(p.mesh, s, {}, "s.vtp"), InputError);
  s = p.surfaces;
  s.point_data.erase("valve");
  EXPECT_THROW(rule_based_fibres(p.mesh, s, {}, "s.vtp"), InputError);
}
