#include "heart/io/vtk_files.h"

#include <spdlog/spdlog.h>
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataWriter.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>
#include <Eigen/Geometry>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <string_view>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/files.h"
#include "heart/io/input_limits.h"
#include "heart/io/legacy_vtk.h"
#include "heart/io/vtk_xml.h"

namespace heart::io {
namespace fs = std::filesystem;

namespace {

// Collects VTK's error and warning events on one object, instead of letting VTK print them.
class VtkMessages {
 public:
  explicit VtkMessages(vtkObject* obj) {
    callback_->SetClientData(this);
    callback_->SetCallback([](vtkObject*, unsigned long event, void* self, void* data) {
      auto* me = static_cast<VtkMessages*>(self);
      std::string msg = data ? static_cast<const char*>(data) : "";
      while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
      if (event == vtkCommand::ErrorEvent) {
        if (me->error_.empty()) me->error_ = msg;
      } else {
        spdlog::debug("VTK: {}", msg);
      }
    });
    obj->AddObserver(vtkCommand::ErrorEvent, callback_);
    obj->AddObserver(vtkCommand::WarningEvent, callback_);
  }
  const std::string& error() const { return error_; }

 private:
  vtkNew<vtkCallbackCommand> callback_;
  std::string error_;
};

vtkSmartPointer<vtkPoints> from_points(const Points& pts) {
  auto out = vtkSmartPointer<vtkPoints>::New();
  out->SetDataTypeToDouble();
  out->SetNumberOfPoints(pts.cols());
  for (Eigen::Index i = 0; i < pts.cols(); ++i) {
    const Eigen::Vector3d p = pts.col(i) / units::mm;
    out->SetPoint(i, p.data());
  }
  return out;
}

void add_arrays(vtkDataSetAttributes* attrs, const ArrayMap& arrays) {
  for (const auto& [name, d] : arrays) {
    vtkSmartPointer<vtkDataArray> arr;
    if (d.integer)
      arr = vtkSmartPointer<vtkIntArray>::New();
    else
      arr = vtkSmartPointer<vtkDoubleArray>::New();
    arr->SetName(name.c_str());
    arr->SetNumberOfComponents(d.components);
    arr->SetNumberOfTuples(static_cast<vtkIdType>(d.tuples()));
    for (std::size_t t = 0; t < d.tuples(); ++t)
      for (int c = 0; c < d.components; ++c)
        arr->SetComponent(static_cast<vtkIdType>(t), c, d.values[t * d.components + c]);
    attrs->AddArray(arr);
  }
}

void add_field_data(vtkDataObject* obj) {
  auto add = [&](const char* key, const char* value) {
    vtkNew<vtkStringArray> a;
    a->SetName(key);
    a->InsertNextValue(value);
    obj->GetFieldData()->AddArray(a);
  };
  add("SPACE", "LPS");
  add("length_unit", "mm");
  add("heartcal_version", "1");
}

// The value of attribute `name` in a tag's attribute text (`name = "value"` or with single
// quotes); nullopt when absent. Written by hand: std::regex recurses once per character and
// overflows the stack on a long attribute.
std::optional<std::string> attribute(std::string_view attrs, std::string_view name) {
  for (std::size_t at = attrs.find(name); at != std::string_view::npos;
       at = attrs.find(name, at + 1)) {
    const bool starts = at == 0 || std::isspace(static_cast<unsigned char>(attrs[at - 1]));
    std::size_t q = at + name.size();
    while (q < attrs.size() && std::isspace(static_cast<unsigned char>(attrs[q]))) ++q;
    if (!starts || q >= attrs.size() || attrs[q] != '=') continue;
    ++q;
    while (q < attrs.size() && std::isspace(static_cast<unsigned char>(attrs[q]))) ++q;
    if (q >= attrs.size() || (attrs[q] != '"' && attrs[q] != '\'')) continue;
    const std::size_t end = attrs.find(attrs[q], q + 1);
    if (end == std::string_view::npos) return std::nullopt;
    return std::string(attrs.substr(q + 1, end - q - 1));
  }
  return std::nullopt;
}

vtkSmartPointer<vtkPolyData> to_polydata(const SurfaceMesh& mesh) {
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(from_points(mesh.points));
  vtkNew<vtkCellArray> polys;
  for (const auto& t : mesh.triangles) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    polys->InsertNextCell(3, ids);
  }
  pd->SetPolys(polys);
  add_arrays(pd->GetPointData(), mesh.point_data);
  add_arrays(pd->GetCellData(), mesh.cell_data);
  add_field_data(pd);
  return pd;
}

void check_indices(const auto& cells, Eigen::Index n_points, const fs::path& path) {
  for (std::size_t c = 0; c < cells.size(); ++c)
    for (int v : cells[c])
      if (v < 0 || v >= n_points)
        fail_input("{}: cell {} refers to point {}, but there are {} points", path.string(), c, v,
                   n_points);
}

// The mesh value types from a VTK XML piece: points in metres, ids checked before they are
// narrowed to int.
Points points_of(const XmlPiece& p) {
  Points out(3, static_cast<Eigen::Index>(p.n_points()));
  for (std::size_t i = 0; i < p.points.size(); ++i)
    out(static_cast<Eigen::Index>(i % 3), static_cast<Eigen::Index>(i / 3)) =
        p.points[i] * p.length_scale;
  return out;
}

// Cell c of `cells`: its point ids, each a point of the piece.
std::vector<int> cell_ids(const XmlCells& cells, std::size_t c, const XmlPiece& p,
                          const fs::path& path) {
  const auto from = static_cast<std::size_t>(c ? cells.offsets[c - 1] : 0);
  const auto to = static_cast<std::size_t>(cells.offsets[c]);
  std::vector<int> ids;
  for (std::size_t k = from; k < to; ++k) {
    const double v = cells.connectivity[k];
    if (!(v >= 0 && v < static_cast<double>(p.n_points())) || v != std::floor(v))
      fail_input("{}: cell {} refers to point {}, but there are {} points", path.string(), c, v,
                 p.n_points());
    ids.push_back(static_cast<int>(v));
  }
  return ids;
}

template <class Writer>
void finish_write(Writer* writer, const fs::path& path) {
  VtkMessages messages(writer);
  writer->SetFileName(path.c_str());
  if constexpr (std::is_base_of_v<vtkXMLWriter, Writer>) {
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    writer->SetCompressorTypeToZLib();
  }
  if (writer->Write() != 1 || !messages.error().empty())
    fail_runtime("{}: write failed: {}", path.string(), messages.error());
}

}  // namespace

TetMesh read_tet_mesh(const fs::path& path) {
  if (extension(path) != ".vtu") fail_input("{}: expected a .vtu volume mesh", path.string());
  const XmlPiece p = read_vtk_xml(path, "UnstructuredGrid");
  TetMesh out;
  out.points = points_of(p);
  out.tets.reserve(p.cells.size());
  for (std::size_t c = 0; c < p.cells.size(); ++c) {
    if (p.types[c] != 10)
      fail_input("{}: cell {} is of VTK type {}, expected linear tetrahedra (10)", path.string(), c,
                 p.types[c]);
    const auto ids = cell_ids(p.cells, c, p, path);
    if (ids.size() != 4)
      fail_input("{}: tetrahedron {} has {} points", path.string(), c, ids.size());
    out.tets.push_back({ids[0], ids[1], ids[2], ids[3]});
  }
  if (out.tets.empty()) fail_input("{}: the mesh has no tetrahedra", path.string());
  require_positive_tets(out, path.string(), "points ordered as VTK_TETRA says");
  out.point_data = p.point_data;
  out.cell_data = p.cell_data;
  return out;
}

void write_tet_mesh(const fs::path& path, const TetMesh& mesh) {
  check_indices(mesh.tets, mesh.points.cols(), path);
  vtkNew<vtkUnstructuredGrid> ug;
  ug->SetPoints(from_points(mesh.points));
  vtkNew<vtkCellArray> cells;
  for (const auto& t : mesh.tets) {
    const vtkIdType ids[4] = {t[0], t[1], t[2], t[3]};
    cells->InsertNextCell(4, ids);
  }
  ug->SetCells(VTK_TETRA, cells);
  add_arrays(ug->GetPointData(), mesh.point_data);
  add_arrays(ug->GetCellData(), mesh.cell_data);
  add_field_data(ug);
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputData(ug);
  finish_write(writer.Get(), path);
}

SurfaceMesh read_surface(const fs::path& path) {
  const std::string ext = extension(path);
  SurfaceMesh out;
  if (ext == ".vtp" || ext == ".vtu") {
    const XmlPiece p = read_vtk_xml(path, ext == ".vtp" ? "PolyData" : "UnstructuredGrid");
    out.points = points_of(p);
    const XmlCells& faces = ext == ".vtp" ? p.polys : p.cells;
    if (ext == ".vtp" && p.strips.size() > 0)
      fail_input("{}: triangle strips are not supported, expected polygons", path.string());
    // Cell data follow VTK's cell order (vertices, lines, strips, polygons): kept only when
    // the polygons are all there is (or for grids, of triangles only).
    const std::size_t first = ext == ".vtp" ? p.verts.size() + p.lines.size() : 0;
    std::vector<std::size_t> source;
    for (std::size_t c = 0; c < faces.size(); ++c) {
      if (ext == ".vtu" && p.types[c] != 5)
        fail_input("{}: cell {} is of VTK type {}, expected triangles", path.string(), c,
                   p.types[c]);
      const auto ids = cell_ids(faces, c, p, path);
      if (ids.size() < 3 || (ext == ".vtu" && ids.size() != 3))
        fail_input("{}: polygon {} has {} vertices", path.string(), c, ids.size());
      for (std::size_t k = 1; k + 1 < ids.size(); ++k) {
        out.triangles.push_back({ids[0], ids[k], ids[k + 1]});
        source.push_back(first + c);
      }
    }
    out.point_data = p.point_data;
    if (first == 0)
      for (const auto& [name, d] : p.cell_data) {
        DataArray t{d.components, d.integer, {}};
        for (std::size_t c : source)
          for (int k = 0; k < d.components; ++k)
            t.values.push_back(
                d.values[c * static_cast<std::size_t>(d.components) + static_cast<std::size_t>(k)]);
        out.cell_data[name] = std::move(t);
      }
  } else if (ext == ".vtk") {
    out = read_legacy_surface(path);
  } else {
    fail_input("{}: unknown surface format '{}', expected .vtp, .vtk or .vtu", path.string(), ext);
  }
  if (out.triangles.empty()) fail_input("{}: the surface has no triangles", path.string());
  check_indices(out.triangles, out.points.cols(), path);
  return out;
}

void write_surface(const fs::path& path, const SurfaceMesh& mesh, int legacy_version) {
  check_indices(mesh.triangles, mesh.points.cols(), path);
  auto pd = to_polydata(mesh);
  const std::string ext = extension(path);
  if (ext == ".vtk") {
    vtkNew<vtkPolyDataWriter> writer;
    writer->SetInputData(pd);
    writer->SetFileTypeToBinary();
    if (legacy_version == 42)
      writer->SetFileVersion(vtkPolyDataWriter::VTK_LEGACY_READER_VERSION_4_2);
    else if (legacy_version != 51)
      fail_runtime("legacy VTK version {} is not 42 or 51", legacy_version);
    finish_write(writer.Get(), path);
  } else {
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetInputData(pd);
    finish_write(writer.Get(), path);
  }
}

void write_polylines(const fs::path& path, const PolylineSet& set) {
  check_indices(set.lines, set.points.cols(), path);
  vtkNew<vtkPolyData> pd;
  pd->SetPoints(from_points(set.points));
  vtkNew<vtkCellArray> lines;
  for (const auto& l : set.lines) {
    std::vector<vtkIdType> ids(l.begin(), l.end());
    lines->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  }
  pd->SetLines(lines);
  add_arrays(pd->GetPointData(), set.point_data);
  add_arrays(pd->GetCellData(), set.cell_data);
  add_field_data(pd);
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(pd);
  finish_write(writer.Get(), path);
}

PolylineSet read_polylines(const fs::path& path) {
  const XmlPiece p = read_vtk_xml(path, "PolyData");
  PolylineSet out;
  out.points = points_of(p);
  for (std::size_t c = 0; c < p.lines.size(); ++c)
    out.lines.push_back(cell_ids(p.lines, c, p, path));
  if (out.lines.empty()) fail_input("{}: no polylines", path.string());
  out.point_data = p.point_data;
  if (p.polys.size() == 0 && p.verts.size() == 0) out.cell_data = p.cell_data;
  return out;
}

std::vector<SeriesEntry> read_pvd(const fs::path& path) {
  std::ifstream in = open_input(path);
  check_text_size(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.find("<Collection") == std::string::npos)
    fail_input("{}: not a ParaView data file (no <Collection>)", path.string());
  std::vector<SeriesEntry> out;
  for (std::size_t at = text.find("<DataSet"); at != std::string::npos;
       at = text.find("<DataSet", at + 1)) {
    const std::size_t b = at + 8;
    if (b < text.size() && !std::isspace(static_cast<unsigned char>(text[b])) && text[b] != '/' &&
        text[b] != '>')
      continue;  // <DataSetFoo
    const std::size_t e = text.find('>', b);
    if (e == std::string::npos) fail_input("{}: a <DataSet> tag is not closed", path.string());
    const std::string_view attrs(text.data() + b, e - b);
    const auto file = attribute(attrs, "file");
    if (!file || file->empty())
      fail_input("{}: a <DataSet> without a file attribute", path.string());
    check_count(path, "the <DataSet> entries", static_cast<double>(out.size() + 1),
                input_limits().cells, "cells");
    SeriesEntry entry;
    entry.file = path.parent_path() / *file;
    if (const auto t = attribute(attrs, "timestep")) {
      char* end = nullptr;
      entry.time_s = std::strtod(t->c_str(), &end);
      if (t->empty() || *end != '\0' || !std::isfinite(entry.time_s))
        fail_input("{}: timestep '{}' is not a number", path.string(), *t);
    } else {
      entry.time_s = static_cast<double>(out.size());
    }
    out.push_back(entry);
  }
  if (out.empty()) fail_input("{}: the collection has no <DataSet>", path.string());
  return out;
}

void write_pvd(const fs::path& path, const std::vector<SeriesEntry>& entries,
               const fs::path& base) {
  std::ofstream out = open_output(path);
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n";
  for (const auto& e : entries)
    out << fmt::format("    <DataSet timestep=\"{:.10g}\" part=\"0\" file=\"{}\"/>\n", e.time_s,
                       fs::relative(e.file, base).generic_string());
  out << "  </Collection>\n</VTKFile>\n";
  close_output(out, path);
}

}  // namespace heart::io
