#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <array>
#include <fstream>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/vtk_files.h"
#include "support/test_support.h"

using namespace heart;
namespace fs = std::filesystem;

namespace {
TetMesh one_tet() {
  TetMesh m;
  m.points.resize(3, 4);
  m.points << 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1;
  m.points *= units::mm;
  m.tets = {{0, 1, 2, 3}};
  m.cell_data["region"] = {1, true, {7}};
  m.cell_data["fibre"] = {3, false, {1, 0, 0}};
  m.point_data["activation_ms"] = {1, false, {0, 1.5, 2.5, 3.5}};
  return m;
}
}  // namespace

TEST(VtkFiles, TetMeshRoundTripKeepsMillimetresAndArrays) {
  const auto path = test::temp_dir() / "m.vtu";
  const TetMesh m = one_tet();
  io::write_tet_mesh(path, m);
  const TetMesh r = io::read_tet_mesh(path);
  EXPECT_TRUE(r.points.isApprox(m.points));
  EXPECT_EQ(r.tets, m.tets);
  EXPECT_EQ(r.cell_data.at("region").values, std::vector<double>{7});
  EXPECT_TRUE(r.cell_data.at("region").integer);
  EXPECT_EQ(r.cell_data.at("fibre").components, 3);
  EXPECT_EQ(r.point_data.at("activation_ms").values, m.point_data.at("activation_ms").values);
  // The file is binary appended and zlib-compressed, coordinates in mm.
  const std::string text = test::read_text(path);
  EXPECT_NE(text.find("format=\"appended\""), std::string::npos);
  EXPECT_NE(text.find("vtkZLibDataCompressor"), std::string::npos);
}

TEST(VtkFiles, SurfaceInXmlAndBothLegacyVersions) {
  SurfaceMesh s;
  s.points.resize(3, 4);
  s.points << 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0;
  s.triangles = {{0, 1, 2}, {1, 3, 2}};
  s.cell_data["tag"] = {1, true, {1, 2}};
  const auto dir = test::temp_dir();
  for (const auto& [name, version] :
       {std::pair{"s.vtp", 0}, std::pair{"s42.vtk", 42}, std::pair{"s51.vtk", 51}}) {
    io::write_surface(dir / name, s, version ? version : 42);
    const SurfaceMesh r = io::read_surface(dir / name);
    EXPECT_TRUE(r.points.isApprox(s.points)) << name;
    EXPECT_EQ(r.triangles, s.triangles) << name;
    EXPECT_EQ(r.cell_data.at("tag").values, (std::vector<double>{1, 2})) << name;
  }
  EXPECT_NE(test::read_text(dir / "s42.vtk").find("vtk DataFile Version 4.2"), std::string::npos);
  EXPECT_NE(test::read_text(dir / "s51.vtk").find("vtk DataFile Version 5.1"), std::string::npos);
}

TEST(VtkFiles, HandWrittenLegacyAsciiFilesWithQuads) {
  const auto dir = test::temp_dir();
  std::ofstream(dir / "v42.vtk") << "# vtk DataFile Version 4.2\nfit\nASCII\nDATASET POLYDATA\n"
                                    "POINTS 4 float\n0 0 0 1 0 0 1 1 0 0 1 0\n"
                                    "POLYGONS 1 5\n4 0 1 2 3\n";
  std::ofstream(dir / "v51.vtk") << "# vtk DataFile Version 5.1\nfit\nASCII\nDATASET POLYDATA\n"
                                    "POINTS 4 float\n0 0 0 1 0 0 1 1 0 0 1 0\n"
                                    "POLYGONS 2 4\nOFFSETS vtktypeint64\n0 4\n"
                                    "CONNECTIVITY vtktypeint64\n0 1 2 3\n";
  for (const char* name : {"v42.vtk", "v51.vtk"}) {
    const SurfaceMesh r = io::read_surface(dir / name);
    ASSERT_EQ(r.triangles.size(), 2u) << name;  // the quad, split into a fan
    EXPECT_EQ(r.triangles[1], (Triangle{0, 2, 3})) << name;
    EXPECT_NEAR(r.points(0, 1), 1 * units::mm, 1e-15) << name;
  }
}

TEST(VtkFiles, BadFilesAreInputErrors) {
  const auto dir = test::temp_dir();
  std::ofstream(dir / "junk.vtu") << "<VTKFile type=\"UnstructuredGrid\"><broken";
  std::ofstream(dir / "junk.vtk") << "not a vtk file\n";
  EXPECT_THROW(io::read_tet_mesh(dir / "junk.vtu"), InputError);
  EXPECT_THROW(io::read_surface(dir / "junk.vtk"), InputError);
  EXPECT_THROW(io::read_surface(dir / "missing.vtp"), InputError);
  EXPECT_THROW(io::read_surface(dir / "file.stl"), InputError);
  SurfaceMesh empty;
  empty.points.resize(3, 0);
  io::write_surface(dir / "empty.vtp", empty);
  try {
    io::read_surface(dir / "empty.vtp");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no triangles"), std::string::npos);
  }
}

TEST(VtkFiles, PvdRoundTrip) {
  const auto dir = test::temp_dir();
  io::write_pvd(dir / "s.pvd", {{0.0, dir / "f" / "a.vtu"}, {0.031, dir / "f" / "b.vtu"}}, dir);
  const auto e = io::read_pvd(dir / "s.pvd");
  ASSERT_EQ(e.size(), 2u);
  EXPECT_DOUBLE_EQ(e[1].time_s, 0.031);
  EXPECT_EQ(e[1].file, dir / "f" / "b.vtu");
  EXPECT_NE(test::read_text(dir / "s.pvd").find("file=\"f/b.vtu\""), std::string::npos);
}

// The XML reader is our own (heart/io/vtk_xml.h): every encoding VTK's own writer makes reads
// back the same, including VTK's FieldData strings (length_unit in metres here).
TEST(VtkFiles, EveryEncodingVtkWritesIsRead) {
  const fs::path d = test::temp_dir();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToFloat();
  for (const auto& p : {std::array<double, 3>{0, 0, 0},
                        {0.002, 0, 0},
                        {0, 0.002, 0},
                        {0, 0, 0.002},
                        {0.002, 0.002, 0.002}})
    pts->InsertNextPoint(p.data());
  vtkNew<vtkUnstructuredGrid> ug;
  ug->SetPoints(pts);
  const vtkIdType a[4] = {0, 1, 2, 3}, b[4] = {1, 4, 2, 3};
  ug->InsertNextCell(VTK_TETRA, 4, a);
  ug->InsertNextCell(VTK_TETRA, 4, b);
  vtkNew<vtkIntArray> region;
  region->SetName("region");
  region->InsertNextValue(3);
  region->InsertNextValue(-4);
  ug->GetCellData()->AddArray(region);
  vtkNew<vtkDoubleArray> fibre;
  fibre->SetName("fibre");
  fibre->SetNumberOfComponents(3);
  for (int p = 0; p < 5; ++p) fibre->InsertNextTuple3(p, 0.5, -1e-300);
  ug->GetPointData()->AddArray(fibre);
  vtkNew<vtkStringArray> unit;
  unit->SetName("length_unit");
  unit->InsertNextValue("m");
  ug->GetFieldData()->AddArray(unit);

  int variant = 0;
  for (int mode : {0, 1, 2})  // ascii, binary (base64 inline), appended
    for (bool zlib : {false, true})
      for (bool wide : {false, true})          // UInt32 or UInt64 headers
        for (bool big : {false, true})         // byte order
          for (bool encode : {false, true}) {  // appended: raw or base64
            if ((mode != 2 && encode) || (mode == 0 && (zlib || wide || big))) continue;
            const fs::path path = d / fmt::format("v{}.vtu", variant++);
            vtkNew<vtkXMLUnstructuredGridWriter> w;
            w->SetInputData(ug);
            w->SetFileName(path.c_str());
            if (mode == 0) w->SetDataModeToAscii();
            if (mode == 1) w->SetDataModeToBinary();
            if (mode == 2) w->SetDataModeToAppended();
            w->SetEncodeAppendedData(encode);
            if (zlib)
              w->SetCompressorTypeToZLib();
            else
              w->SetCompressorTypeToNone();
            w->SetBlockSize(64);  // several blocks per array
            if (wide) w->SetHeaderTypeToUInt64();
            if (big) w->SetByteOrderToBigEndian();
            ASSERT_EQ(w->Write(), 1);
            const TetMesh m = io::read_tet_mesh(path);
            ASSERT_EQ(m.points.cols(), 5) << path;
            EXPECT_NEAR(m.points(0, 4), 0.002, 1e-9) << path << ": metres, from length_unit";
            EXPECT_EQ(m.tets, (std::vector<Tetrahedron>{{0, 1, 2, 3}, {1, 4, 2, 3}})) << path;
            EXPECT_EQ(m.cell_data.at("region").values, (std::vector<double>{3, -4})) << path;
            EXPECT_EQ(m.point_data.at("fibre").values[12], 4) << path;
            EXPECT_EQ(m.point_data.at("fibre").values[14], -1e-300) << path;
          }
  EXPECT_EQ(variant, 25);  // 1 ascii, 8 binary, 16 appended
}
