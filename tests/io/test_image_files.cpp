#include <gtest/gtest.h>

#include <nifti2_io.h>
#include <Eigen/Geometry>

#include <fstream>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/image_files.h"
#include "support/test_support.h"

using namespace heart;

namespace {
Image oblique_vector_image() {
  Image img;
  img.size = {4, 3, 2};
  img.spacing = Eigen::Vector3d(1.5, 2.0, 8.0) * units::mm;  // anisotropic, like cine MRI
  img.origin = Eigen::Vector3d(-10, 20, 5) * units::mm;
  img.direction = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  img.components = 3;
  for (std::size_t i = 0; i < img.voxels() * 3; ++i) img.data.push_back(0.25f * i - 3);
  return img;
}

// tol: NIfTI-1 keeps its geometry in float32, MetaImage in 12 printed digits.
void expect_same(const Image& a, const Image& b, double tol) {
  EXPECT_EQ(a.size, b.size);
  EXPECT_EQ(a.components, b.components);
  EXPECT_TRUE(a.spacing.isApprox(b.spacing, tol));
  EXPECT_TRUE(a.origin.isApprox(b.origin, tol));
  EXPECT_TRUE(a.direction.isApprox(b.direction, tol)) << a.direction << "\n" << b.direction;
  EXPECT_EQ(a.data, b.data);
}
}  // namespace

TEST(ImageFiles, MetaImageRoundTripKeepsObliqueDirection) {
  const auto path = test::temp_dir() / "f.mha";
  const Image img = oblique_vector_image();
  io::write_image(path, img);
  expect_same(io::read_image(path), img, 1e-9);
}

TEST(ImageFiles, MetaImageHeaderWithSeparateRawFile) {
  const auto dir = test::temp_dir();
  // ITK writes TransformMatrix row by row, each row an axis direction.
  std::ofstream(dir / "l.mhd") << "ObjectType = Image\nNDims = 3\nDimSize = 2 1 1\n"
                                  "ElementSpacing = 1 1 1\nOffset = 1 2 3\n"
                                  "TransformMatrix = 0 1 0 -1 0 0 0 0 1\n"
                                  "ElementType = MET_SHORT\nElementDataFile = l.raw\n";
  const int16_t raw[2] = {3, -4};
  std::ofstream(dir / "l.raw", std::ios::binary).write(reinterpret_cast<const char*>(raw), 4);
  const Image img = io::read_image(dir / "l.mhd");
  EXPECT_EQ(img.data, (std::vector<float>{3, -4}));
  // Axis i points along +y, axis j along -x.
  const Eigen::Vector3d p = img.index_to_point(Eigen::Vector3d(1, 0, 0)) / units::mm;
  EXPECT_TRUE(p.isApprox(Eigen::Vector3d(1, 3, 3))) << p.transpose();
  std::ofstream(dir / "short.mhd") << "NDims = 3\nDimSize = 2 2 2\nElementSpacing = 1 1 1\n"
                                      "ElementType = MET_SHORT\nElementDataFile = l.raw\n";
  EXPECT_THROW(io::read_image(dir / "short.mhd"), InputError);
}

TEST(ImageFiles, NiftiRoundTripInLps) {
  for (const char* name : {"f.nii.gz", "f.nii"}) {
    const auto path = test::temp_dir() / name;
    const Image img = oblique_vector_image();
    io::write_image(path, img);
    expect_same(io::read_image(path), img, 1e-6);
  }
}

TEST(ImageFiles, NiftiSformIsRasAndBecomesLps) {
  // A NIfTI written by nifticlib directly: identity sform in RAS with an offset.
  const auto path = test::temp_dir() / "ras.nii.gz";
  const int64_t dims[8] = {3, 2, 2, 2, 1, 1, 1, 1};
  nifti_image* nim = nifti_make_new_nim(dims, DT_UINT8, 1);
  nim->sform_code = 1;
  nim->qform_code = 0;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) nim->sto_xyz.m[r][c] = r == c ? (r < 3 ? 2.0 : 1.0) : 0.0;
  nim->sto_xyz.m[0][3] = 10;
  nim->sto_xyz.m[1][3] = 20;
  nim->sto_xyz.m[2][3] = 30;
  nim->xyz_units = NIFTI_UNITS_MM;
  static_cast<uint8_t*>(nim->data)[1] = 9;
  ASSERT_EQ(nifti_set_filenames(nim, path.c_str(), 0, 1), 0);
  nifti_image_write(nim);
  nifti_image_free(nim);

  const Image img = io::read_image(path);
  EXPECT_TRUE((img.origin / units::mm).isApprox(Eigen::Vector3d(-10, -20, 30)));
  EXPECT_TRUE(img.direction.isApprox(Eigen::Vector3d(-1, -1, 1).asDiagonal().toDenseMatrix()));
  EXPECT_TRUE((img.spacing / units::mm).isApprox(Eigen::Vector3d(2, 2, 2)));
  EXPECT_EQ(img.data[1], 9.0f);
  EXPECT_EQ(img.pixel, PixelType::UInt8);
}

TEST(ImageFiles, UnknownOrMissingFilesAreInputErrors) {
  const auto dir = test::temp_dir();
  EXPECT_THROW(io::read_image(dir / "none.mha"), InputError);
  std::ofstream(dir / "x.png") << "png";
  EXPECT_THROW(io::read_image(dir / "x.png"), InputError);
  std::ofstream(dir / "bad.nii") << "garbage";
  EXPECT_THROW(io::read_image(dir / "bad.nii"), InputError);
}
