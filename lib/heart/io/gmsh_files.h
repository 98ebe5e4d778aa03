#pragma once
// Gmsh meshes (.msh): formats 4.1 and 2.2, ASCII, linear tetrahedra with the triangles of the
// physical surfaces, as `gmsh -3 file.geo -o file.msh` writes them (4.1 is Gmsh 4's default;
// `-format msh22` the older). Points, lines and vertices are skipped; any other element type
// (prisms, hexahedra, second-order cells) is an InputError naming it, as are a binary file
// and inverted or flat tetrahedra (Gmsh writes them positive).
//
// Hand-written, not Gmsh's API: the reader needs only the nodes, the tetrahedra and the tagged
// triangles, and libgmsh would bring the whole mesher (and its OpenCASCADE) to every build for
// that. Every count is checked against the limits (heart/io/input_limits.h) and the file's
// size before it is allocated; failures name the file and the line.
#include <filesystem>
#include <vector>

#include "heart/mesh/mesh.h"

namespace heart::io {

struct GmshMesh {
  // The nodes that tetrahedra use (in the file's order, in metres: the file's unit is mm), the
  // tetrahedra, and the cell array `region`: the volume's physical tag (0 where it has none).
  TetMesh mesh;
  std::vector<Triangle> triangles;  // into mesh.points
  std::vector<int> triangle_tags;   // each triangle's physical tag (0 where it has none)
};

GmshMesh read_gmsh(const std::filesystem::path& path);

}  // namespace heart::io
