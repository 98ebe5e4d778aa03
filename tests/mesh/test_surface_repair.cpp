#include <gtest/gtest.h>

#include <algorithm>

#include "heart/core/error.h"
#include "heart/mesh/surface_repair.h"
#include "support/test_support.h"

using namespace heart;

namespace {
std::string error_of(const Points& x, const std::vector<Triangle>& t) {
  try {
    repair_surface(x, t, 1e-9, "s.vtk");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The closed ellipsoid split at y = 0 into two patches, each with its own copy of the seam
// vertices, the second patch flipped, and one cap cut away (an opening).
SurfaceMesh messy(const SurfaceMesh& s, int& duplicated) {
  SurfaceMesh out;
  std::vector<int> patches_using(s.points.cols(), 0);
  std::vector<Eigen::Vector3d> pts;
  for (int patch = 0; patch < 2; ++patch) {
    std::vector<int> local(s.points.cols(), -1);
    for (const auto& t : s.triangles) {
      const Eigen::Vector3d c = (s.points.col(t[0]) + s.points.col(t[1]) + s.points.col(t[2])) / 3;
      if (c.z() > 0.8 * s.points.row(2).maxCoeff()) continue;  // the opening
      if ((c.y() >= 0) != (patch == 0)) continue;
      Triangle n;
      for (int k = 0; k < 3; ++k) {
        if (local[t[k]] < 0) {
          local[t[k]] = static_cast<int>(pts.size());
          pts.push_back(s.points.col(t[k]));
          ++patches_using[t[k]];
        }
        n[k] = local[t[k]];
      }
      if (patch == 1) std::swap(n[1], n[2]);
      out.triangles.push_back(n);
    }
  }
  out.points.resize(3, static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) out.points.col(i) = pts[i];
  duplicated = static_cast<int>(std::count(patches_using.begin(), patches_using.end(), 2));
  return out;
}
}  // namespace

TEST(SurfaceRepair, PatchesWithSeamsAndFlipsGiveTheTidyVolume) {
  const SurfaceMesh s = test::closed_ellipsoid(0.03, 0.03, 0.05, 48, 24);
  int duplicated = 0;
  const SurfaceMesh m = messy(s, duplicated);
  ASSERT_GT(duplicated, 30);
  const RepairedSurface r = repair_surface(m.points, m.triangles, 1e-9, "messy");
  EXPECT_EQ(r.report.patches, 2);
  EXPECT_EQ(r.report.components, 1);
  EXPECT_EQ(r.report.openings, 1);
  EXPECT_EQ(r.report.welded_vertices, duplicated);
  EXPECT_EQ(r.report.dropped_triangles, 0);
  // Same surface without the mess: cut the same cap, keep one patch.
  std::vector<Triangle> tidy;
  for (const auto& t : s.triangles) {
    const Eigen::Vector3d c = (s.points.col(t[0]) + s.points.col(t[1]) + s.points.col(t[2])) / 3;
    if (c.z() <= 0.8 * s.points.row(2).maxCoeff()) tidy.push_back(t);
  }
  const RepairedSurface t = repair_surface(s.points, tidy, 0, "tidy");
  const double v = cavity_volume(r.cavity, m.points), vt = cavity_volume(t.cavity, s.points);
  EXPECT_GT(v, 0);
  EXPECT_NEAR(v, vt, 1e-12 * vt);
  // Whichever way the input faces, the volume is the same and positive.
  std::vector<Triangle> reversed = tidy;
  for (auto& tri : reversed) std::swap(tri[1], tri[2]);
  EXPECT_NEAR(cavity_volume(repair_surface(s.points, reversed, 0, "r").cavity, s.points), vt,
              1e-12 * vt);
}

TEST(SurfaceRepair, NonManifoldEdgeIsRefused) {
  Points x(3, 5);
  x << 0, 1, 0, 0, 0, 0, 0, 1, 0, -1, 0, 0, 0, 1, 0.5;
  const std::string msg = error_of(x, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  EXPECT_NE(msg.find("s.vtk: non-manifold"), std::string::npos) << msg;
}

TEST(SurfaceRepair, MoebiusStripCannotBeOriented) {
  const int n = 12;
  const double pi = std::acos(-1.0);
  Points x(3, 2 * n);
  for (int k = 0; k < n; ++k) {
    const double u = 2 * pi * k / n;
    for (int s = 0; s < 2; ++s) {
      const double w = s ? 0.3 : -0.3;
      x.col(2 * k + s) =
          Eigen::Vector3d((1 + w * std::cos(u / 2)) * std::cos(u),
                          (1 + w * std::cos(u / 2)) * std::sin(u), w * std::sin(u / 2));
    }
  }
  std::vector<Triangle> t;
  for (int k = 0; k < n; ++k) {
    const int a = 2 * k, b = 2 * k + 1;
    // the last strip closes with a half twist
    const int c = k + 1 < n ? 2 * (k + 1) : 1, d = k + 1 < n ? 2 * (k + 1) + 1 : 0;
    t.push_back({a, c, b});
    t.push_back({b, c, d});
  }
  const std::string msg = error_of(x, t);
  EXPECT_NE(msg.find("cannot be oriented"), std::string::npos) << msg;
}

TEST(SurfaceRepair, EmptySurfaceIsRefused) {
  Points x(3, 3);
  x.setZero();
  EXPECT_NE(error_of(x, {}).find("no triangles"), std::string::npos);
}

TEST(SurfaceRepair, OpeningsTouchingAtAVertexStaySeparateLoops) {
  // Two triangles sharing vertex 0 only: two openings that touch there (as mitral and aortic
  // rings can, at the mitral-aortic continuity).
  Points x(3, 5);
  x << 0, 1, 1, -1, -1, 0, 0, 1, 0, -1, 0, 0, 0, 0, 0;
  const RepairedSurface r = repair_surface(x, {{0, 1, 2}, {0, 3, 4}}, 0, "s");
  ASSERT_EQ(r.cavity.rings.size(), 2u);
  EXPECT_EQ(r.cavity.rings[0].size(), 3u);
  EXPECT_EQ(r.cavity.rings[1].size(), 3u);
  EXPECT_EQ(r.report.touching_vertices, 1);
}
