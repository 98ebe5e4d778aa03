#include "heart/io/vtk_files.h"

#include <spdlog/spdlog.h>
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkGenericDataObjectReader.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataWriter.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/files.h"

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

// Length unit of the points: FieldData length_unit if present, mm otherwise (the contract).
double length_scale(vtkFieldData* fd, const fs::path& path) {
  if (!fd) return units::mm;
  auto* unit = vtkStringArray::SafeDownCast(fd->GetAbstractArray("length_unit"));
  if (!unit || unit->GetNumberOfValues() == 0) return units::mm;
  const std::string u = unit->GetValue(0);
  if (u == "mm") return units::mm;
  if (u == "m") return units::m;
  fail_input("{}: FieldData length_unit is '{}', expected 'mm' or 'm'", path.string(), u);
}

Points to_points(vtkPoints* pts, double scale) {
  const vtkIdType n = pts ? pts->GetNumberOfPoints() : 0;
  Points out(3, n);
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    pts->GetPoint(i, p);
    out.col(i) = Eigen::Vector3d(p[0], p[1], p[2]) * scale;
  }
  return out;
}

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

// Arrays of a point or cell data set; `keep` maps the output tuples to input tuples.
ArrayMap to_arrays(vtkDataSetAttributes* attrs, const std::vector<vtkIdType>* keep = nullptr) {
  ArrayMap out;
  if (!attrs) return out;
  for (int a = 0; a < attrs->GetNumberOfArrays(); ++a) {
    vtkDataArray* arr = attrs->GetArray(a);
    if (!arr || !arr->GetName()) continue;
    DataArray d;
    d.components = arr->GetNumberOfComponents();
    d.integer = arr->GetDataType() != VTK_FLOAT && arr->GetDataType() != VTK_DOUBLE;
    const vtkIdType n = keep ? static_cast<vtkIdType>(keep->size()) : arr->GetNumberOfTuples();
    d.values.resize(static_cast<std::size_t>(n) * d.components);
    for (vtkIdType t = 0; t < n; ++t) {
      const vtkIdType src = keep ? (*keep)[t] : t;
      for (int c = 0; c < d.components; ++c)
        d.values[t * d.components + c] = arr->GetComponent(src, c);
    }
    out[arr->GetName()] = std::move(d);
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

template <class Reader>
vtkSmartPointer<Reader> read_xml(const fs::path& path) {
  require_readable(path);
  auto reader = vtkSmartPointer<Reader>::New();
  VtkMessages messages(reader);
  reader->SetFileName(path.c_str());
  reader->Update();
  if (!messages.error().empty() || !reader->GetOutputAsDataSet())
    fail_input("{}: not a readable VTK XML file: {}", path.string(), messages.error());
  return reader;
}

SurfaceMesh surface_from_polydata(vtkPolyData* pd, const fs::path& path) {
  SurfaceMesh out;
  out.points = to_points(pd->GetPoints(), length_scale(pd->GetFieldData(), path));
  if (pd->GetNumberOfStrips() > 0)
    fail_input("{}: triangle strips are not supported, expected polygons", path.string());
  const bool only_polys = pd->GetNumberOfVerts() == 0 && pd->GetNumberOfLines() == 0;
  std::vector<vtkIdType> source_cell;
  vtkCellArray* polys = pd->GetPolys();
  vtkNew<vtkIdList> ids;
  const vtkIdType first = pd->GetNumberOfVerts() + pd->GetNumberOfLines();
  polys->InitTraversal();
  for (vtkIdType c = 0; polys->GetNextCell(ids); ++c) {
    const vtkIdType n = ids->GetNumberOfIds();
    if (n < 3) fail_input("{}: polygon {} has {} vertices", path.string(), c, n);
    for (vtkIdType k = 1; k + 1 < n; ++k) {
      out.triangles.push_back({static_cast<int>(ids->GetId(0)), static_cast<int>(ids->GetId(k)),
                               static_cast<int>(ids->GetId(k + 1))});
      source_cell.push_back(first + c);
    }
  }
  out.point_data = to_arrays(pd->GetPointData());
  if (only_polys) out.cell_data = to_arrays(pd->GetCellData(), &source_cell);
  return out;
}

SurfaceMesh surface_from_grid(vtkUnstructuredGrid* ug, const fs::path& path) {
  SurfaceMesh out;
  out.points = to_points(ug->GetPoints(), length_scale(ug->GetFieldData(), path));
  for (vtkIdType c = 0; c < ug->GetNumberOfCells(); ++c) {
    if (ug->GetCellType(c) != VTK_TRIANGLE)
      fail_input("{}: cell {} is of VTK type {}, expected triangles", path.string(), c,
                 ug->GetCellType(c));
    vtkNew<vtkIdList> ids;
    ug->GetCellPoints(c, ids);
    out.triangles.push_back({static_cast<int>(ids->GetId(0)), static_cast<int>(ids->GetId(1)),
                             static_cast<int>(ids->GetId(2))});
  }
  out.point_data = to_arrays(ug->GetPointData());
  out.cell_data = to_arrays(ug->GetCellData());
  return out;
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
  auto reader = read_xml<vtkXMLUnstructuredGridReader>(path);
  vtkUnstructuredGrid* ug = reader->GetOutput();
  TetMesh out;
  out.points = to_points(ug->GetPoints(), length_scale(ug->GetFieldData(), path));
  out.tets.reserve(ug->GetNumberOfCells());
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < ug->GetNumberOfCells(); ++c) {
    if (ug->GetCellType(c) != VTK_TETRA)
      fail_input("{}: cell {} is of VTK type {}, expected linear tetrahedra (10)", path.string(), c,
                 ug->GetCellType(c));
    ug->GetCellPoints(c, ids);
    out.tets.push_back({static_cast<int>(ids->GetId(0)), static_cast<int>(ids->GetId(1)),
                        static_cast<int>(ids->GetId(2)), static_cast<int>(ids->GetId(3))});
  }
  if (out.tets.empty()) fail_input("{}: the mesh has no tetrahedra", path.string());
  out.point_data = to_arrays(ug->GetPointData());
  out.cell_data = to_arrays(ug->GetCellData());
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
  if (ext == ".vtp") {
    out = surface_from_polydata(read_xml<vtkXMLPolyDataReader>(path)->GetOutput(), path);
  } else if (ext == ".vtu") {
    out = surface_from_grid(read_xml<vtkXMLUnstructuredGridReader>(path)->GetOutput(), path);
  } else if (ext == ".vtk") {
    require_readable(path);
    vtkNew<vtkGenericDataObjectReader> reader;
    VtkMessages messages(reader);
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkDataObject* data = reader->GetOutput();
    if (!messages.error().empty() || !data)
      fail_input("{}: not a readable legacy VTK file: {}", path.string(), messages.error());
    if (auto* pd = vtkPolyData::SafeDownCast(data))
      out = surface_from_polydata(pd, path);
    else if (auto* ug = vtkUnstructuredGrid::SafeDownCast(data))
      out = surface_from_grid(ug, path);
    else
      fail_input("{}: legacy VTK dataset of type {}, expected POLYDATA or UNSTRUCTURED_GRID",
                 path.string(), data->GetClassName());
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
  const auto reader = read_xml<vtkXMLPolyDataReader>(path);
  vtkPolyData* pd = reader->GetOutput();
  PolylineSet out;
  out.points = to_points(pd->GetPoints(), length_scale(pd->GetFieldData(), path));
  vtkCellArray* lines = pd->GetLines();
  vtkNew<vtkIdList> ids;
  lines->InitTraversal();
  while (lines->GetNextCell(ids)) {
    std::vector<int> l;
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
      l.push_back(static_cast<int>(ids->GetId(k)));
    out.lines.push_back(std::move(l));
  }
  if (out.lines.empty()) fail_input("{}: no polylines", path.string());
  out.point_data = to_arrays(pd->GetPointData());
  if (pd->GetNumberOfPolys() == 0 && pd->GetNumberOfVerts() == 0)
    out.cell_data = to_arrays(pd->GetCellData());
  return out;
}

std::vector<SeriesEntry> read_pvd(const fs::path& path) {
  std::ifstream in = open_input(path);
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  if (text.find("<Collection") == std::string::npos)
    fail_input("{}: not a ParaView data file (no <Collection>)", path.string());
  std::vector<SeriesEntry> out;
  const std::regex dataset(R"(<DataSet\b([^>]*)>)");
  const std::regex timestep(R"(timestep\s*=\s*"([^"]*)\")");
  const std::regex file(R"(file\s*=\s*"([^"]*)\")");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), dataset);
       it != std::sregex_iterator(); ++it) {
    const std::string attrs = (*it)[1];
    std::smatch t, f;
    if (!std::regex_search(attrs, f, file))
      fail_input("{}: a <DataSet> without a file attribute", path.string());
    SeriesEntry e;
    e.file = path.parent_path() / f[1].str();
    if (std::regex_search(attrs, t, timestep)) {
      try {
        e.time_s = std::stod(t[1].str());
      } catch (const std::exception&) {
        fail_input("{}: timestep '{}' is not a number", path.string(), t[1].str());
      }
    } else {
      e.time_s = static_cast<double>(out.size());
    }
    out.push_back(e);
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
