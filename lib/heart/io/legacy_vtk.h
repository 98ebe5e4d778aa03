#pragma once
// Legacy VTK surfaces (.vtk): versions 4.2 and 5.1 (OFFSETS and CONNECTIVITY), ASCII or
// BINARY, POLYDATA (polygons split into fans; vertices and lines skipped) or UNSTRUCTURED_GRID
// of triangles, with point, cell and field data (SCALARS, COLOR_SCALARS, VECTORS, NORMALS,
// TENSORS, TEXTURE_COORDINATES, FIELD; LOOKUP_TABLE and METADATA skipped).
//
// Hand-written instead of VTK's vtkGenericDataObjectReader: fuzzing found VTK 9.1's legacy
// readers dereferencing null on a malformed binary string (vtkDataReader::ReadString) and
// leaking the arrays of every section they gave up on. Here every count is checked against
// the limits and against the bytes left before anything is allocated for it, and every
// failure is an InputError naming the file and the line (ASCII) or byte (BINARY).
#include <filesystem>

#include "heart/mesh/mesh.h"

namespace heart::io {

// Points in the file's unit (FieldData length_unit "mm", the default, or "m"), returned in
// metres as every reader does.
SurfaceMesh read_legacy_surface(const std::filesystem::path& path);

}  // namespace heart::io
