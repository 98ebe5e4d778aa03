#include <gtest/gtest.h>

#include <map>
#include <set>

#include "heart/mesh/cavity.h"
#include "heart/mesh/surface_repair.h"
#include "heart/mesh/tet_mesh_ops.h"
#include "heart/phantom/ellipsoid.h"

using namespace heart;

namespace {

phantom::ShellMesh test_shell(bool mirrored) {
  phantom::Shell shell;
  shell.endo = {0.007, 0.017, 0.005};
  shell.epi = {0.010, 0.020, 0.005};
  return phantom::ellipsoid_shell(shell, 24, 12, 3, mirrored);
}

void expect_conforming_positive_tets_filling_the_wall(const phantom::ShellMesh& m) {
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

std::set<std::pair<int, int>> edges(const phantom::ShellMesh& m) {
  std::set<std::pair<int, int>> out;
  for (const auto& t : m.mesh.tets)
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) out.insert({std::min(t[a], t[b]), std::max(t[a], t[b])});
  return out;
}

}  // namespace

TEST(EllipsoidShell, ConformingPositiveTetsFillingTheWall) {
  expect_conforming_positive_tets_filling_the_wall(test_shell(false));
}

TEST(EllipsoidShell, MirroredLayersConformAndTakeTheOtherDiagonals) {
  const auto plain = test_shell(false), mirrored = test_shell(true);
  expect_conforming_positive_tets_filling_the_wall(mirrored);
  // Same points and tet count; layers 0 and 2 split alike, layer 1 on the other diagonal of
  // every quadrilateral between two points of different layers.
  ASSERT_EQ(mirrored.mesh.tets.size(), plain.mesh.tets.size());
  const int per_layer = 1 + 24 * 12;
  int same = 0, other = 0;
  const auto e_plain = edges(plain), e_mirrored = edges(mirrored);
  for (const auto& e : e_mirrored) {
    const int la = e.first / per_layer, lb = e.second / per_layer;
    if (la == lb || e.first % per_layer == e.second % per_layer) continue;  // not a diagonal
    ++(e_plain.count(e) ? same : other);
    EXPECT_EQ(e_plain.count(e) == 1, std::min(la, lb) != 1) << "layer " << std::min(la, lb);
  }
  EXPECT_GT(same, 0);
  EXPECT_GT(other, 0);
}
