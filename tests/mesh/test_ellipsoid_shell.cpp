#include <gtest/gtest.h>

#include <map>

#include "heart/mesh/cavity.h"
#include "heart/mesh/surface_repair.h"
#include "heart/mesh/tet_mesh_ops.h"
#include "heart/phantom/ellipsoid.h"

using namespace heart;

TEST(EllipsoidShell, ConformingPositiveTetsFillingTheWall) {
  phantom::Shell shell;
  shell.endo = {0.007, 0.017, 0.005};
  shell.epi = {0.010, 0.020, 0.005};
  const auto m = phantom::ellipsoid_shell(shell, 24, 12, 3);
  double total = 0;
  for (const auto& t : m.mesh.tets) {
    const double v = signed_volume(m.mesh.points, t);
    EXPECT_GT(v, 0);
    total += v;
  }
  // Conforming: every face is shared by at most two tets, and the boundary is closed
  // (every boundary edge on exactly two boundary faces).
  std::map<std::pair<int, int>, int> edge_count;
  for (const auto& f : boundary_faces(m.mesh))
    for (int k = 0; k < 3; ++k) {
      const int a = f.tri[k], b = f.tri[(k + 1) % 3];
      ++edge_count[{std::min(a, b), std::max(a, b)}];
    }
  for (const auto& [e, n] : edge_count) EXPECT_EQ(n, 2);
  EXPECT_EQ(m.endo.size(), 24u + 2 * 24 * 11);
  EXPECT_EQ(m.epi.size(), m.endo.size());
  EXPECT_EQ(m.base.size(), 2u * 24 * 3);
  // The wall's volume is the epicardial minus the endocardial cavity (same base plane).
  auto cavity_of = [&](const std::vector<Triangle>& tris) {
    const auto r = repair_surface(m.mesh.points, tris, 0, "shell");
    return cavity_volume(r.cavity, m.mesh.points);
  };
  EXPECT_NEAR(total, cavity_of(m.epi) - cavity_of(m.endo), 1e-12);
}
