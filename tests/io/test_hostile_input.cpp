// Hostile and broken files (issue 27): each class is refused with an InputError naming the
// file, before memory is allocated for what it claims. The table in docs/hostile_input.md
// lists these cases.
#include <gtest/gtest.h>
#include <nifti2_io.h>

#include <cstring>
#include <fstream>
#include <string>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/csv.h"
#include "heart/io/image_files.h"
#include "heart/io/input_limits.h"
#include "heart/io/parameters.h"
#include "heart/io/vtk_files.h"
#include "heart/io/yaml_files.h"
#include "support/test_support.h"

using namespace heart;
namespace fs = std::filesystem;

namespace {

// The call throws InputError whose message names the file and contains `what`.
template <class F>
void expect_refused(F&& read, const fs::path& file, const std::string& what) {
  try {
    read();
    ADD_FAILURE() << file << ": accepted, expected an InputError about '" << what << "'";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file.filename().string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

fs::path write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string mha_header(const std::string& dims, const std::string& extra = "") {
  return "ObjectType = Image\nNDims = 3\nDimSize = " + dims + "\nElementSpacing = 1 1 1\n" + extra +
         "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n";
}

// An ASCII .vtu of one tetrahedron with the given points and connectivity.
std::string tet_vtu(const std::string& points, const std::string& connectivity,
                    const std::string& n_points = "4") {
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n"
         "<UnstructuredGrid><Piece NumberOfPoints=\"" +
         n_points +
         "\" NumberOfCells=\"1\">\n"
         "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">" +
         points +
         "</DataArray></Points>\n<Cells>"
         "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">" +
         connectivity +
         "</DataArray><DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">4</DataArray>"
         "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">10</DataArray></Cells>\n"
         "</Piece></UnstructuredGrid></VTKFile>\n";
}

const std::string kUnitTet = "0 0 0 1 0 0 0 1 0 0 0 1";

}  // namespace

TEST(HostileInput, ImageHeadersClaimingTooMuchAreRefusedBeforeAllocation) {
  const fs::path d = test::temp_dir();
  const auto huge = write(d / "huge.mha", mha_header("10000 10000 10000") + "xx");
  expect_refused([&] { io::read_image(huge); }, huge, "above the limit");
  const auto negative = write(d / "negative.mha", mha_header("4 -5 4"));
  expect_refused([&] { io::read_image(negative); }, negative, "expected >= 1");
  const auto zero = write(d / "zero.mha", mha_header("4 0 4"));
  expect_refused([&] { io::read_image(zero); }, zero, "expected >= 1");
  const auto fraction = write(d / "fraction.mha", mha_header("4 2.5 4"));
  expect_refused([&] { io::read_image(fraction); }, fraction, "whole number");
  const auto channels =
      write(d / "channels.mha", mha_header("4 4 4", "ElementNumberOfChannels = 1000000\n"));
  expect_refused([&] { io::read_image(channels); }, channels, "components per voxel");
  const auto nan = write(d / "nan.mha",
                         "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\n"
                         "ElementSpacing = nan 1 1\nElementType = MET_UCHAR\n"
                         "ElementDataFile = LOCAL\n12345678");
  expect_refused([&] { io::read_image(nan); }, nan, "ElementSpacing");
  const auto inf = write(d / "inf.mha", mha_header("2 2 2", "Offset = 0 1e999 0\n") + "12345678");
  expect_refused([&] { io::read_image(inf); }, inf, "Offset");
  const auto shortfile = write(d / "short.mha", mha_header("100 100 100") + "xx");
  expect_refused([&] { io::read_image(shortfile); }, shortfile, "bytes of voxel data");
  // 10^9 bytes claimed from 10 compressed bytes: more than zlib can inflate.
  const auto bomb =
      write(d / "bomb.mha", mha_header("1000 1000 1000", "CompressedData = True\n") + "0123456789");
  expect_refused([&] { io::read_image(bomb); }, bomb, "more than zlib can inflate");
}

TEST(HostileInput, NiftiHeaderClaimingTooMuchIsRefusedBeforeItsDataIsRead) {
  const fs::path d = test::temp_dir();
  Image img;
  img.size = {2, 2, 2};
  img.pixel = PixelType::UInt8;
  img.data.assign(8, 1.0f);
  const auto path = d / "big.nii";
  io::write_image(path, img);
  // dim[1..3] of a NIfTI-1 header: int16 at byte 42.
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  const int16_t dims[3] = {30000, 30000, 30000};
  f.seekp(42);
  f.write(reinterpret_cast<const char*>(dims), sizeof dims);
  f.close();
  expect_refused([&] { io::read_image(path); }, path, "above the limit");

  io::write_image(path, img);
  std::fstream g(path, std::ios::in | std::ios::out | std::ios::binary);
  const int16_t some[3] = {200, 200, 200};  // within the limits, but 8 MB the file lacks
  g.seekp(42);
  g.write(reinterpret_cast<const char*>(some), sizeof some);
  g.close();
  expect_refused([&] { io::read_image(path); }, path, "too short");
}

TEST(HostileInput, VtkHeadersClaimingTooMuchAreRefused) {
  const fs::path d = test::temp_dir();
  const auto many = write(d / "many.vtu", tet_vtu(kUnitTet, "0 1 2 3", "1000000000000"));
  expect_refused([&] { io::read_tet_mesh(many); }, many, "NumberOfPoints claims");
  const auto small = write(d / "small.vtu", tet_vtu(kUnitTet, "0 1 2 3", "40000000"));
  expect_refused([&] { io::read_tet_mesh(small); }, small, "its text holds fewer");
  const auto legacy = write(d / "legacy.vtk",
                            "# vtk DataFile Version 4.2\nx\nASCII\nDATASET POLYDATA\n"
                            "POINTS 1000000000000 float\n0 0 0\n");
  expect_refused([&] { io::read_surface(legacy); }, legacy, "POINTS claims");
  const auto grid = write(d / "grid.vtk",
                          "# vtk DataFile Version 4.2\nx\nASCII\nDATASET STRUCTURED_POINTS\n"
                          "DIMENSIONS 100000 100000 100000\n");
  expect_refused([&] { io::read_surface(grid); }, grid, "expected POLYDATA");
  const auto field = write(d / "field.vtk",
                           "# vtk DataFile Version 4.2\nx\nASCII\nDATASET POLYDATA\n"
                           "POINTS 3 float\n0 0 0 1 0 0 0 1 0\nPOLYGONS 1 4\n3 0 1 2\n"
                           "FIELD FieldData 1\nbig 1000 1000000000 double\n");
  expect_refused([&] { io::read_surface(field); }, field, "tuples");
}

TEST(HostileInput, CellsOutsideTheMeshInvertedOrFlatAreRefused) {
  const fs::path d = test::temp_dir();
  const auto ok = write(d / "ok.vtu", tet_vtu(kUnitTet, "0 1 2 3"));
  EXPECT_EQ(io::read_tet_mesh(ok).tets.size(), 1u);
  const auto outside = write(d / "outside.vtu", tet_vtu(kUnitTet, "0 1 2 7"));
  expect_refused([&] { io::read_tet_mesh(outside); }, outside, "refers to point 7");
  const auto wrapped = write(d / "wrapped.vtu", tet_vtu(kUnitTet, "0 1 2 4294967297"));
  expect_refused([&] { io::read_tet_mesh(wrapped); }, wrapped, "refers to point");
  const auto inverted = write(d / "inverted.vtu", tet_vtu(kUnitTet, "0 2 1 3"));
  expect_refused([&] { io::read_tet_mesh(inverted); }, inverted, "1 inverted");
  const auto flat = write(d / "flat.vtu", tet_vtu("0 0 0 1 0 0 0 1 0 1 1 0", "0 1 2 3"));
  expect_refused([&] { io::read_tet_mesh(flat); }, flat, "1 flat");

  TetMesh nan;
  nan.points = Points::Zero(3, 4);
  nan.points.col(1) << 1e-3, 0, 0;
  nan.points.col(2) << 0, 1e-3, 0;
  nan.points.col(3) << 0, 0, std::nan("");
  nan.tets = {{0, 1, 2, 3}};
  io::write_tet_mesh(d / "nan.vtu", nan);
  expect_refused([&] { io::read_tet_mesh(d / "nan.vtu"); }, d / "nan.vtu", "finite coordinates");

  SurfaceMesh s;
  s.points = nan.points.leftCols(3);
  s.triangles = {{0, 1, 2}};
  s.point_data["mesh_point_id"] = DataArray{1, true, {0, 1, 99}};
  s.cell_data["tag"] = DataArray{1, true, {1}};
  expect_refused([&] { tagged_mesh_triangles(s, 1, 4, "surfaces.vtp"); }, "surfaces.vtp", "99");
}

TEST(HostileInput, CsvWithTenMillionColumnsIsRefusedUnsplit) {
  const fs::path d = test::temp_dir();
  const auto wide = write(d / "wide.csv", "t_s" + std::string(10'000'000, ',') + "\n");
  expect_refused([&] { io::read_csv(wide); }, wide, "column count claims");
  const auto row = write(d / "row.csv", "a,b\n1" + std::string(10'000'000, ',') + "\n");
  expect_refused([&] { io::read_csv(row); }, row, "expected 2 as in the header");
}

TEST(HostileInput, YamlBombsAndDeepNestingAreRefused) {
  // Nine levels of ten aliases each: 10^9 nodes once expanded, from a few hundred bytes.
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int k = 1; k <= 9; ++k) {
    bomb += fmt::format("a{}: &a{} [", k, k);
    for (int j = 0; j < 10; ++j) bomb += fmt::format("{}*a{}", j ? ", " : "", k - 1);
    bomb += "]\n";
  }
  expect_refused([&] { io::load_yaml(bomb, "bomb.yaml"); }, "bomb.yaml", "aliases are expanded");
  const std::string deep = std::string(200, '[') + std::string(200, ']');
  expect_refused([&] { io::load_yaml(deep, "deep.yaml"); }, "deep.yaml", "nested deeper");
  const io::ParameterSchema schema({{"a.b", "kPa", 1, 0, 10, "a value"}});
  expect_refused([&] { io::parse_parameters("? [1, 2]\n: 3\n", "key.yaml", schema); }, "key.yaml",
                 "key.yaml:");
}

TEST(HostileInput, PvdWithALongAttributeIsReadWithoutRecursion) {
  // std::regex recursed once per character here, and a 1 MB attribute overflowed the stack.
  const fs::path d = test::temp_dir();
  const auto pvd = write(d / "long.pvd", "<VTKFile><Collection><DataSet timestep=\"0.5\" file=\"" +
                                             std::string(1 << 20, 'a') +
                                             ".vtp\"/>"
                                             "<DataSetX file=\"no.vtp\"/></Collection></VTKFile>");
  const auto series = io::read_pvd(pvd);
  ASSERT_EQ(series.size(), 1u);
  EXPECT_DOUBLE_EQ(series[0].time_s, 0.5);
  const auto bad = write(d / "bad.pvd", "<Collection><DataSet timestep=\"x\" file=\"a.vtp\"/>");
  expect_refused([&] { io::read_pvd(bad); }, bad, "timestep 'x'");
}

TEST(HostileInput, LimitsAreRaisedThroughTheEnvironmentSpelling) {
  const io::InputLimits l = io::parse_input_limits("points=2e8, voxels = 8e9");
  EXPECT_DOUBLE_EQ(l.points, 2e8);
  EXPECT_DOUBLE_EQ(l.voxels, 8e9);
  EXPECT_DOUBLE_EQ(l.cells, io::InputLimits{}.cells);
  expect_refused([] { io::parse_input_limits("pionts=1"); }, "HEART_INPUT_LIMITS", "pionts");
  expect_refused([] { io::parse_input_limits("points=-1"); }, "HEART_INPUT_LIMITS",
                 "positive number");
  expect_refused([] { io::parse_input_limits("points=lots"); }, "HEART_INPUT_LIMITS", "lots");
}
