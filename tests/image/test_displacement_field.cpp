#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/image/displacement_field.h"
#include "heart/io/image_files.h"
#include "support/test_support.h"

using namespace heart;

namespace {
// Field u(p) = (A - I)(p - c) on an oblique grid, written in mm as ITK does; vectors in LPS
// or, for tools that write RAS vectors, with x and y negated.
Image affine_field(const Eigen::Matrix3d& A, const Eigen::Vector3d& c, bool ras_vectors) {
  Image img;
  img.size = {12, 10, 9};
  img.spacing = Eigen::Vector3d(3, 3.5, 4) * units::mm;
  img.direction =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1, 0.5).normalized()).toRotationMatrix();
  img.origin = Eigen::Vector3d(-20, -15, -18) * units::mm;
  img.components = 3;
  img.data.resize(img.voxels() * 3);
  for (int k = 0; k < img.size[2]; ++k)
    for (int j = 0; j < img.size[1]; ++j)
      for (int i = 0; i < img.size[0]; ++i) {
        const Eigen::Vector3d p = img.index_to_point(Eigen::Vector3d(i, j, k));
        Eigen::Vector3d u = (A - Eigen::Matrix3d::Identity()) * (p - c) / units::mm;
        if (ras_vectors) u.head<2>() *= -1;
        for (int a = 0; a < 3; ++a)
          img.data[3 * img.offset(i, j, k) + a] = static_cast<float>(u[a]);
      }
  return img;
}

Points mesh_points(const Image& grid) {
  // Points well inside the grid.
  Points x(3, 50);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d ijk(1 + 0.17 * i, 2 + 0.11 * (i % 13), 1.5 + 0.1 * (i % 37));
    x.col(i) = grid.index_to_point(ijk);
  }
  return x;
}
}  // namespace

TEST(DisplacementField, ScalingAndRotationMoveMeshPointsToAnalyticPositions) {
  const Eigen::Vector3d c = Eigen::Vector3d(1, 2, 3) * units::mm;
  const Eigen::Matrix3d scale = Eigen::Vector3d(0.9, 0.9, 0.95).asDiagonal();
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (const Eigen::Matrix3d& A : {scale, rot, Eigen::Matrix3d(rot * scale)}) {
    const auto path = test::temp_dir() / "u.mha";
    io::write_image(path, affine_field(A, c, false));
    const DisplacementField field(io::read_image(path), VectorFrame::LPS, path.string());
    const Points x = mesh_points(field.image());
    const Points moved = warp_points(field, x);
    for (Eigen::Index i = 0; i < x.cols(); ++i) {
      const Eigen::Vector3d expected = c + A * (x.col(i) - c);
      EXPECT_LT((moved.col(i) - expected).norm(), 1e-8) << i;  // float storage: ~1e-6 mm
    }
  }
}

TEST(DisplacementField, NiftiWithRasVectors) {
  const Eigen::Vector3d c = Eigen::Vector3d::Zero();
  const Eigen::Matrix3d A = Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const auto dir = test::temp_dir();
  io::write_image(dir / "lps.nii.gz", affine_field(A, c, false));
  io::write_image(dir / "ras.nii.gz", affine_field(A, c, true));
  const DisplacementField lps(io::read_image(dir / "lps.nii.gz"), VectorFrame::LPS, "lps");
  const DisplacementField ras(io::read_image(dir / "ras.nii.gz"), VectorFrame::RAS, "ras");
  const Points x = mesh_points(lps.image());
  const Points a = warp_points(lps, x), b = warp_points(ras, x);
  for (Eigen::Index i = 0; i < x.cols(); ++i) {
    EXPECT_LT((a.col(i) - A * x.col(i)).norm(), 1e-8);
    EXPECT_LT((b.col(i) - A * x.col(i)).norm(), 1e-8);
  }
  // Read as LPS, the RAS-vector field would move points wrongly.
  const DisplacementField wrong(io::read_image(dir / "ras.nii.gz"), VectorFrame::LPS, "ras");
  EXPECT_GT((warp_points(wrong, x) - a).norm(), 1e-3);
}

TEST(DisplacementField, WrongComponentsOrPointsOutsideAreInputErrors) {
  Image scalar;
  scalar.size = {2, 2, 2};
  scalar.data.assign(8, 0);
  EXPECT_THROW(DisplacementField(scalar, VectorFrame::LPS, "s.mha"), InputError);
  const DisplacementField f(
      affine_field(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), false), VectorFrame::LPS,
      "f.mha");
  Points far(3, 1);
  far.col(0) = Eigen::Vector3d(1, 1, 1);  // 1 m away
  try {
    warp_points(f, far);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("f.mha"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("outside"), std::string::npos);
  }
}
