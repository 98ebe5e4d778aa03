// The Gmsh reader: formats 4.1 and 2.2, the physical tags, the nodes the tetrahedra use, and
// the refusals with the file and the line.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/gmsh_files.h"
#include "support/test_support.h"

using namespace heart;
namespace fs = std::filesystem;

namespace {

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = test::temp_dir() / name;
  std::ofstream(p) << text;
  return p;
}

// Two tetrahedra on the square pyramid's base split along a diagonal: nodes tagged 10..50 (60
// is on no cell and dropped), physical volume 7, the base (z = 0) tagged 4 and the four
// slanted faces tagged 3; a point and a line element on the way, skipped.
const char* kMsh41 = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$PhysicalNames
2
2 3 "side"
2 4 "base"
$EndPhysicalNames
$Entities
1 1 2 1
1 0 0 0 0
1 0 0 0 1 0 0 0 0
11 0 0 0 1 1 0 1 4 0
12 0 0 0 1 1 1 1 3 0
21 0 0 0 1 1 1 1 7 0
$EndEntities
$Nodes
2 6 10 60
3 21 0 5
10
20
30
40
50
0 0 0
1 0 0
1 1 0
0 1 0
0.5 0.5 1
0 0 0 1
60
9 9 9
$EndNodes
$Elements
5 10 1 10
0 1 15 1
1 10
1 1 1 1
2 10 20
2 11 2 2
3 10 20 30
4 10 30 40
2 12 2 4
5 10 20 50
6 20 30 50
7 30 40 50
8 40 10 50
3 21 4 2
9 10 20 30 50
10 10 30 40 50
$EndElements
)";

const char* kMsh22 = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
5
10 0 0 0
20 1 0 0
30 1 1 0
40 0 1 0
50 0.5 0.5 1
$EndNodes
$Elements
9
1 15 2 0 1 10
2 2 2 4 11 10 20 30
3 2 2 4 11 10 30 40
4 2 2 3 12 10 20 50
5 2 2 3 12 20 30 50
6 2 2 3 12 30 40 50
7 2 2 3 12 40 10 50
8 4 2 7 21 10 20 30 50
9 4 2 7 21 10 30 40 50
$EndElements
)";

void expect_pyramid(const io::GmshMesh& g) {
  ASSERT_EQ(g.mesh.points.cols(), 5);
  EXPECT_DOUBLE_EQ(g.mesh.points(0, 4), 0.5 * units::mm);
  EXPECT_DOUBLE_EQ(g.mesh.points(2, 4), 1.0 * units::mm);
  ASSERT_EQ(g.mesh.tets.size(), 2u);
  EXPECT_EQ(g.mesh.tets[0], (Tetrahedron{0, 1, 2, 4}));
  EXPECT_EQ(g.mesh.tets[1], (Tetrahedron{0, 2, 3, 4}));
  EXPECT_EQ(g.mesh.cell_data.at("region").values, (std::vector<double>{7, 7}));
  ASSERT_EQ(g.triangles.size(), 6u);
  EXPECT_EQ(g.triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(g.triangle_tags, (std::vector<int>{4, 4, 3, 3, 3, 3}));
}

// The call throws InputError whose message contains every one of `parts`.
template <class... Parts>
void expect_refused(const fs::path& file, const Parts&... parts) {
  try {
    io::read_gmsh(file);
    FAIL() << "read " << file;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    for (const std::string& part : {std::string(parts)...})
      EXPECT_NE(what.find(part), std::string::npos) << what << " lacks " << part;
  }
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

}  // namespace

TEST(GmshFiles, ReadsFormat41WithEntityTags) {
  expect_pyramid(io::read_gmsh(write("p41.msh", kMsh41)));
}

TEST(GmshFiles, ReadsFormat22WithElementTags) {
  expect_pyramid(io::read_gmsh(write("p22.msh", kMsh22)));
}

TEST(GmshFiles, RefusesWhatItDoesNotRead) {
  expect_refused(write("bin.msh", replaced(kMsh41, "4.1 0 8", "4.1 1 8")), "line 2", "binary");
  expect_refused(write("v3.msh", replaced(kMsh41, "4.1 0 8", "3.0 0 8")), "format 3", "msh41");
  expect_refused(write("quad.msh", replaced(kMsh22, "2 2 4 11 10 20 30", "3 2 4 11 10 20 30 40")),
                 "line 15", "element type 3 (quadrangle)");
  expect_refused(write("t10.msh", replaced(kMsh41, "3 21 4 2", "3 21 11 2")), "line 48",
                 "second-order tetrahedron");
  expect_refused(
      write("node.msh", replaced(kMsh22, "9 4 2 7 21 10 30 40 50", "9 4 2 7 21 10 30 40 70")),
      "tetrahedron 2 uses node 70");
  expect_refused(
      write("inverted.msh", replaced(kMsh22, "9 4 2 7 21 10 30 40 50", "9 4 2 7 21 30 10 40 50")),
      "1 inverted and 0 flat tetrahedra of 2 (the first: cell 1)");
  expect_refused(write("twice.msh", replaced(kMsh22, "20 1 0 0", "10 1 0 0")),
                 "node 10 appears twice");
  expect_refused(write("word.msh", replaced(kMsh22, "0.5 0.5 1", "0.5 x 1")), "line 10",
                 "'x' is not a number");
  expect_refused(write("cut.msh", std::string(kMsh22).substr(0, 200)), "the file ends");
  expect_refused(write("many.msh", replaced(kMsh22, "$Nodes\n5", "$Nodes\n5000000")),
                 "more than the rest of the file holds");
  expect_refused(write("huge.msh", replaced(kMsh22, "$Nodes\n5", "$Nodes\n5e99")),
                 "not a whole number");
  expect_refused(
      write("flat.msh", replaced(replaced(kMsh22, "9\n", "7\n"),
                                 "8 4 2 7 21 10 20 30 50\n9 4 2 7 21 10 30 40 50\n", "")),
      "no tetrahedra");
  expect_refused(write("loose.msh", replaced(replaced(kMsh22, "5\n10", "6\n60 2 2 2\n10"),
                                             "7 2 2 3 12 40 10 50", "7 2 2 3 12 40 10 60")),
                 "triangle 6 has node 60, which no tetrahedron uses");
}
