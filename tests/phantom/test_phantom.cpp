#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <map>
#include <set>
#include <string>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/mesh/tet_mesh_ops.h"
#include "heart/mesh/tet_quadrature.h"
#include "heart/phantom/benchmarks.h"
#include "heart/phantom/biventricular.h"

using namespace heart;
using units::mL;
using units::mm;

TEST(BiventricularPhantom, RealisticEndDiastolicDimensions) {
  const phantom::BiventricularShape s;
  const auto v = phantom::volumes(s, 0.5e-3);
  EXPECT_GT(v.lv / mL, 120);
  EXPECT_LT(v.lv / mL, 150);
  EXPECT_GT(v.rv / mL, 130);
  EXPECT_LT(v.rv / mL, 170);
  // Walls: LV 10 mm at the equator, RV free wall 4 mm; long axis apex to base top 95 mm.
  EXPECT_EQ(s.at({0, 0, 0}), phantom::Tissue::LVBlood);
  EXPECT_EQ(s.at({32 * mm, 0, 0}), phantom::Tissue::Myocardium);   // LV free wall... septum side
  EXPECT_EQ(s.at({-32 * mm, 0, 0}), phantom::Tissue::Myocardium);  // LV free wall
  EXPECT_EQ(s.at({-38 * mm, 0, 0}), phantom::Tissue::Background);
  EXPECT_EQ(s.at({50 * mm, 0, 0}), phantom::Tissue::RVBlood);     // RV cavity beyond the septum
  EXPECT_EQ(s.at({78 * mm, 0, 0}), phantom::Tissue::Myocardium);  // RV free wall (76-80 mm)
  EXPECT_EQ(s.at({81 * mm, 0, 0}), phantom::Tissue::Background);
  EXPECT_EQ(s.at({0, 0, -71 * mm}), phantom::Tissue::Myocardium);          // apex
  EXPECT_EQ(s.at({-9 * mm, -3 * mm, 22 * mm}), phantom::Tissue::LVBlood);  // mitral channel
  EXPECT_EQ(s.at({0, -20 * mm, 22 * mm}), phantom::Tissue::Myocardium);    // basal cap
  EXPECT_EQ(s.at({0, 0, 24 * mm}), phantom::Tissue::Background);
}

TEST(BiventricularPhantom, AnisotropicObliqueImageHoldsTheSameHeart) {
  const phantom::BiventricularShape s;
  const phantom::Labels labels;
  const Eigen::Vector3d spacing(1.5 * mm, 1.5 * mm, 4 * mm);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Image img = phantom::biventricular_image(s, labels, spacing, R);
  EXPECT_TRUE(img.spacing.isApprox(spacing));
  double lv = 0;
  for (float v : img.data) lv += v == labels.lv;
  EXPECT_NEAR(lv * spacing.prod() / phantom::volumes(s, 0.5e-3).lv, 1.0, 0.03);
}

TEST(Slab, UniformFibreAndExactVolume) {
  const TetMesh m = phantom::slab(Eigen::Vector3d(20, 7, 3) * mm, 0.5 * mm, {1, 1, 0});
  EXPECT_EQ(m.tets.size(), 40u * 14 * 6 * 6);
  double v = 0;
  for (const auto& t : m.tets) {
    EXPECT_GT(signed_volume(m.points, t), 0);
    v += signed_volume(m.points, t);
  }
  EXPECT_NEAR(v, 420 * mm * mm * mm, 1e-15);
  const auto& f = m.cell_data.at("fibre").values;
  EXPECT_NEAR(f[0], std::sqrt(0.5), 1e-15);
  EXPECT_EQ(f[2], 0);
  EXPECT_EQ(boundary_faces(m).size(), 2u * 2 * (40 * 14 + 40 * 6 + 14 * 6));
}

TEST(LandEllipsoid, TaggedSurfacesAndCount) {
  const auto m = phantom::land_ellipsoid(1);
  EXPECT_EQ(m.mesh.tets.size(), 60u * 19);
  std::map<int, int> count;
  for (double t : m.surfaces.cell_data.at("tag").values) ++count[static_cast<int>(t)];
  EXPECT_EQ(count.size(), 3u);
  EXPECT_EQ(count[1], 20 + 2 * 20 * 9);  // endocardium: apex fan + quads
  EXPECT_EQ(count[4], 2 * 20);           // base ring of quads
  // Apexes at z = -17 and -20 mm, base at z = 5 mm.
  EXPECT_NEAR(m.mesh.points.row(2).minCoeff(), -20 * mm, 1e-12);
  EXPECT_NEAR(m.mesh.points.row(2).maxCoeff(), 5 * mm, 1e-12);
}

TEST(LandEllipsoid, WallLayersApartFromTheSurface) {
  const auto m = phantom::land_ellipsoid(1, 3);
  EXPECT_EQ(m.mesh.tets.size(), 3 * 60u * 19);
  std::map<int, int> count;
  for (double t : m.surfaces.cell_data.at("tag").values) ++count[static_cast<int>(t)];
  EXPECT_EQ(count[1], 20 + 2 * 20 * 9);  // the surfaces of resolution 1
  EXPECT_EQ(count[3], count[1]);
  EXPECT_EQ(count[4], 3 * 2 * 20);  // three layers of quads at the base
  EXPECT_THROW(phantom::land_ellipsoid(1, -1), InputError);
}

TEST(LandEllipsoid, ProblemThreeFibresFollowTheLinearHelixRule) {
  // Near the equator (|z| < 1 mm) the wall coordinate is t = (rho - 7 mm) / 3 mm, the
  // meridian is vertical and c = (-sin phi, cos phi, 0): the helix angle atan2(f_z, f.c)
  // must be 90 - 180 t degrees, within the centroid's sampling of t.
  const auto land = phantom::land_ellipsoid(2);
  const auto& f = land.mesh.cell_data.at("fibre").values;
  int checked = 0;
  for (std::size_t c = 0; c < land.mesh.tets.size(); ++c) {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int a : land.mesh.tets[c]) x += land.mesh.points.col(a) / 4;
    const Eigen::Vector3d fc(f[3 * c], f[3 * c + 1], f[3 * c + 2]);
    ASSERT_NEAR(fc.norm(), 1, 1e-12);
    if (std::abs(x.z()) > 1e-3) continue;
    const double phi = std::atan2(x.y(), x.x()), t = (std::hypot(x.x(), x.y()) - 7e-3) / 3e-3;
    const double helix =
        std::atan2(fc.z(), fc.dot(Eigen::Vector3d(-std::sin(phi), std::cos(phi), 0))) * 180 / M_PI;
    EXPECT_NEAR(helix, 90 - 180 * t, 6.0) << "t " << t;
    ++checked;
  }
  EXPECT_GT(checked, 100);
  // fibre_points: the same rule at each point of the 4-point rule, where the point's own t
  // holds (to the meridian's tilt within 1 mm of the equator, under 2 degrees).
  const auto& fp = land.mesh.cell_data.at("fibre_points");
  ASSERT_EQ(fp.components, 12);
  checked = 0;
  for (std::size_t c = 0; c < land.mesh.tets.size(); ++c) {
    Eigen::Matrix<double, 3, 4> v;
    for (int a = 0; a < 4; ++a) v.col(a) = land.mesh.points.col(land.mesh.tets[c][a]);
    const Eigen::Matrix<double, 3, 4> p = tet_rule4_points(v);
    for (int q = 0; q < 4; ++q) {
      const Eigen::Vector3d x = p.col(q),
                            fq(fp.values[12 * c + 3 * q], fp.values[12 * c + 3 * q + 1],
                               fp.values[12 * c + 3 * q + 2]);
      ASSERT_NEAR(fq.norm(), 1, 1e-12);
      if (std::abs(x.z()) > 1e-3) continue;
      const double phi = std::atan2(x.y(), x.x()), t = (std::hypot(x.x(), x.y()) - 7e-3) / 3e-3;
      const double helix =
          std::atan2(fq.z(), fq.dot(Eigen::Vector3d(-std::sin(phi), std::cos(phi), 0))) * 180 /
          M_PI;
      EXPECT_NEAR(helix, 90 - 180 * t, 2.0) << "t " << t;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(ArosticaEllipsoid, FibresOnAMeshMadeElsewhereAreTheBenchmarks) {
  // The structured mesh handed in as a Gmsh mesh would be (cells, faces and tags only, some
  // faces wound inwards, one cell negative): the same fibres and surfaces come out.
  const phantom::TaggedMesh ref = phantom::arostica_ellipsoid(1);
  TetMesh bare;
  bare.points = ref.mesh.points;
  bare.tets = ref.mesh.tets;
  std::swap(bare.tets[5][2], bare.tets[5][3]);
  std::vector<Triangle> faces;
  std::vector<int> tags;
  for (int tag : {4, 1, 3})
    for (Triangle t : tagged_mesh_triangles(ref.surfaces, tag, bare.points.cols(), "ref")) {
      if (faces.size() % 3 == 0) std::swap(t[1], t[2]);
      faces.push_back(t);
      tags.push_back(tag);
    }
  const phantom::TaggedMesh got = phantom::arostica_ellipsoid(bare, faces, tags, "lv.msh");
  EXPECT_EQ(got.mesh.tets, ref.mesh.tets);
  for (const char* name : {"fibre", "sheet", "fibre_points", "sheet_points"}) {
    const auto &a = got.mesh.cell_data.at(name).values, &b = ref.mesh.cell_data.at(name).values;
    ASSERT_EQ(a.size(), b.size()) << name;
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], b[i], 1e-12) << name << " " << i;
  }
  for (int tag : {1, 3, 4}) {
    auto a = tagged_mesh_triangles(got.surfaces, tag, bare.points.cols(), "got");
    auto b = tagged_mesh_triangles(ref.surfaces, tag, bare.points.cols(), "ref");
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b) << "tag " << tag;  // wound outwards again, as the structured ones are
  }

  // Refused: a tag outside 1, 3, 4; a surface missing; a face inside the wall.
  auto refused = [&](std::vector<Triangle> f, std::vector<int> t, const std::string& what) {
    try {
      phantom::arostica_ellipsoid(bare, f, t, "lv.msh");
      ADD_FAILURE() << "accepted; expected " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("lv.msh"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  auto bad = tags;
  bad[0] = 2;
  refused(faces, bad, "has the tag 2");
  std::vector<Triangle> no_base;
  std::vector<int> no_base_tags;
  for (std::size_t f = 0; f < faces.size(); ++f)
    if (tags[f] != 4) no_base.push_back(faces[f]), no_base_tags.push_back(tags[f]);
  refused(no_base, no_base_tags, "no triangle has the tag 4");
  std::set<Triangle> outer;
  for (const auto& b : boundary_faces(got.mesh)) {
    Triangle t = b.tri;
    std::sort(t.begin(), t.end());
    outer.insert(t);
  }
  auto inner = faces;
  auto inner_tags = tags;
  for (const auto& t : ref.mesh.tets) {
    Triangle f{t[0], t[1], t[2]};
    std::sort(f.begin(), f.end());
    if (outer.count(f)) continue;
    inner.push_back(f);
    inner_tags.push_back(3);
    break;
  }
  refused(inner, inner_tags, "is not a boundary face of the tetrahedra");
  auto dropped = faces;
  dropped.pop_back();
  auto dropped_tags = tags;
  dropped_tags.pop_back();
  refused(dropped, dropped_tags, "1 boundary faces of the tetrahedra have no tagged triangle");
}
