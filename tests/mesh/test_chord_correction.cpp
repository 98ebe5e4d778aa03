#include <gtest/gtest.h>

#include <cmath>

#include "heart/mesh/cavity.h"
#include "heart/mesh/chord_correction.h"
#include "heart/mesh/surface_repair.h"
#include "heart/mesh/tet_mesh_ops.h"
#include "heart/phantom/ellipsoid.h"

using namespace heart;

namespace {

double cavity_of(const Points& x, const std::vector<Triangle>& faces) {
  return cavity_volume(repair_surface(x, faces, 0, "test").cavity, x);
}

struct Tagged {
  std::vector<Triangle> faces;
  std::vector<int> kind;
};

Tagged tagged(const phantom::ShellMesh& m) {
  Tagged t;
  for (const auto& [faces, kind] :
       {std::pair{&m.endo, 1}, std::pair{&m.epi, 3}, std::pair{&m.base, 4}})
    for (const auto& f : *faces) t.faces.push_back(f), t.kind.push_back(kind);
  return t;
}

double wall_volume(const TetMesh& m) {
  double v = 0;
  for (const auto& t : m.tets) v += signed_volume(m.points, t);
  return v;
}

}  // namespace

// A coarse hemispherical shell: the chords of its 30 mm cavity cut 2.8, 1.6, 0.7% off it at
// 24, 32, 48 facets around; off the chords 0.51, 0.21, 0.06% (an order higher), and the same
// for the epicardium and the wall. No cell loses half its volume.
TEST(ChordCorrection, CoarseSphericalShellKeepsItsVolumes) {
  phantom::Shell shell;
  shell.endo = {0.030, 0.030, 0.0};
  shell.epi = {0.040, 0.040, 0.0};
  const double exact_endo = phantom::enclosed_volume(shell.endo),
               exact_epi = phantom::enclosed_volume(shell.epi);
  std::vector<double> before_error, after_error;
  for (int n : {12, 16, 24}) {
    SCOPED_TRACE(n);
    phantom::ShellMesh m = phantom::ellipsoid_shell(shell, 2 * n, n / 2, 2);
    const Tagged t = tagged(m);
    const TetMesh before = m.mesh;
    const double endo0 = cavity_of(m.mesh.points, m.endo) / exact_endo - 1,
                 epi0 = cavity_of(m.mesh.points, m.epi) / exact_epi - 1,
                 wall0 = wall_volume(m.mesh) / (exact_epi - exact_endo) - 1;
    const ChordCorrection c = correct_chords(m.mesh, t.faces, t.kind);
    const double endo1 = cavity_of(m.mesh.points, m.endo) / exact_endo - 1,
                 epi1 = cavity_of(m.mesh.points, m.epi) / exact_epi - 1,
                 wall1 = wall_volume(m.mesh) / (exact_epi - exact_endo) - 1;
    EXPECT_LT(endo0, -0.005);  // the chords' loss
    EXPECT_LT(std::abs(endo1), 0.2 * std::abs(endo0)) << endo0 << " -> " << endo1;
    EXPECT_LT(std::abs(epi1), 0.2 * std::abs(epi0)) << epi0 << " -> " << epi1;
    EXPECT_LT(std::abs(wall1), std::abs(wall0) + 1e-3) << wall0 << " -> " << wall1;
    before_error.push_back(std::abs(endo0));
    after_error.push_back(std::abs(endo1));
    EXPECT_GT(c.moved, 0u);
    EXPECT_GT(c.pinned, 0u);  // the base's rims
    for (std::size_t k = 0; k < m.mesh.tets.size(); ++k)
      EXPECT_GE(signed_volume(m.mesh.points, m.mesh.tets[k]),
                0.5 * signed_volume(before.points, before.tets[k]));
    // Rim nodes (on faces of two kinds) stay where the mesher put them.
    for (const auto& f : m.base)
      for (int v : f) EXPECT_LE(std::abs(m.mesh.points(2, v)), 1e-12);
  }
  // Halving the facets: the chords' loss falls by 4, the corrected error by about 8.
  EXPECT_NEAR(before_error[0] / before_error[2], 4, 0.3);
  EXPECT_GT(after_error[0] / after_error[2], 6);
}

// Flat faces and creases: a box of cubes (six tetrahedra each) has nothing to correct.
TEST(ChordCorrection, FlatFacesAndCreasesStay) {
  TetMesh m;
  constexpr int n = 3;
  auto id = [](int i, int j, int k) { return (k * (n + 1) + j) * (n + 1) + i; };
  m.points.resize(3, (n + 1) * (n + 1) * (n + 1));
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) m.points.col(id(i, j, k)) << i * 1e-3, j * 1e-3, k * 1e-3;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int c[8] = {
            id(i, j, k),     id(i + 1, j, k),     id(i + 1, j + 1, k),     id(i, j + 1, k),
            id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
        // Kuhn's six tetrahedra about the diagonal 0-6.
        const int kuhn[6][4] = {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6},
                                {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};
        for (const auto& t : kuhn) m.tets.push_back({c[t[0]], c[t[1]], c[t[2]], c[t[3]]});
      }
  orient_positively(m.points, m.tets);
  std::vector<Triangle> faces;
  for (const auto& f : boundary_faces(m)) faces.push_back(f.tri);
  const Points before = m.points;
  const ChordCorrection c = correct_chords(m, faces, std::vector<int>(faces.size(), 0));
  EXPECT_EQ(c.moved, 0u);
  EXPECT_LT((m.points - before).cwiseAbs().maxCoeff(), 1e-15);
}
