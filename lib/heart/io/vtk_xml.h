#pragma once
// Reading VTK XML files (.vtu, .vtp): one piece of an UnstructuredGrid or a PolyData, its
// points, cells, point, cell and field data, in every encoding VTK writes (ascii, inline
// base64, appended raw or base64; zlib-compressed or not; UInt32 or UInt64 headers; either
// byte order).
//
// Hand-written on expat instead of VTK's readers (a change of design): fuzzing found VTK
// 9.1's XML readers allocating what a block header claims (3 to 10 GB from a 4 kB file),
// dereferencing null on an unknown array type and writing past a string array, with no way
// to check every path in front of them. Here each count is checked against the limits and
// against the bytes that carry it before anything is allocated, and every failure is an
// InputError naming the file and the array.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "heart/mesh/mesh.h"

namespace heart::io {

// Cells as VTK stores them: point ids and, per cell, one past its last id.
struct XmlCells {
  std::vector<double> connectivity, offsets;
  std::size_t size() const { return offsets.size(); }
};

struct XmlPiece {
  std::string type;                      // UnstructuredGrid or PolyData
  std::vector<double> points;            // x y z per point, in the file's unit
  double length_scale = 0;               // metres per file unit (FieldData length_unit: mm or m)
  XmlCells cells;                        // UnstructuredGrid
  std::vector<double> types;             // UnstructuredGrid: VTK cell types
  XmlCells verts, lines, strips, polys;  // PolyData
  ArrayMap point_data, cell_data;        // numeric arrays only
  std::size_t n_points() const { return points.size() / 3; }
};

// `type` is the dataset type the caller needs; anything else is an InputError.
XmlPiece read_vtk_xml(const std::filesystem::path& path, const std::string& type);

}  // namespace heart::io
