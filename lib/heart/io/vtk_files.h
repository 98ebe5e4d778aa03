#pragma once
// VTK files: XML (.vtu volume meshes, .vtp surfaces, .pvd series) and legacy .vtk surfaces,
// read by heart/io/vtk_xml.h and heart/io/legacy_vtk.h, written through VTK (XML: binary
// appended, zlib; legacy: binary, 4.2 or 5.1).
// Coordinates in files are mm in the LPS frame (FieldData SPACE and length_unit say so);
// in memory they are metres.
#include <filesystem>
#include <vector>

#include "heart/mesh/mesh.h"

namespace heart::io {

TetMesh read_tet_mesh(const std::filesystem::path& path);
void write_tet_mesh(const std::filesystem::path& path, const TetMesh& mesh);

// .vtp, legacy .vtk, or a .vtu made of triangles. Quads and polygons are split into fans.
SurfaceMesh read_surface(const std::filesystem::path& path);
// .vtp (XML) or .vtk (legacy; legacy_version 42 or 51).
void write_surface(const std::filesystem::path& path, const SurfaceMesh& mesh,
                   int legacy_version = 42);

// Polylines (.vtp), such as valve rings: each line lists point indices, a closed one repeats
// its first index at the end.
struct PolylineSet {
  Points points;
  std::vector<std::vector<int>> lines;
  ArrayMap point_data, cell_data;
};
void write_polylines(const std::filesystem::path& path, const PolylineSet& set);
PolylineSet read_polylines(const std::filesystem::path& path);

struct SeriesEntry {
  double time_s = 0;
  std::filesystem::path file;  // as resolved against the .pvd's folder
};
std::vector<SeriesEntry> read_pvd(const std::filesystem::path& path);
// Entry files are written relative to the .pvd's final folder `base`.
void write_pvd(const std::filesystem::path& path, const std::vector<SeriesEntry>& entries,
               const std::filesystem::path& base);

}  // namespace heart::io
