#include "heart/io/vtk_files.h"

#include <spdlog/spdlog.h>
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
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
#include <Eigen/Geometry>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/files.h"
#include "heart/io/input_limits.h"
#include "heart/io/legacy_vtk.h"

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

Points to_points(vtkPoints* pts, double scale, const fs::path& path) {
  const vtkIdType n = pts ? pts->GetNumberOfPoints() : 0;
  Points out(3, n);
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    pts->GetPoint(i, p);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      fail_input("{}: point {} is ({}, {}, {}), expected finite coordinates", path.string(), i,
                 p[0], p[1], p[2]);
    out.col(i) = Eigen::Vector3d(p[0], p[1], p[2]) * scale;
  }
  return out;
}

// A cell's point id, in range before it is narrowed to int.
int point_id(vtkIdList* ids, vtkIdType k, vtkIdType n_points, vtkIdType cell,
             const fs::path& path) {
  const vtkIdType v = ids->GetId(k);
  if (v < 0 || v >= n_points)
    fail_input("{}: cell {} refers to point {}, but there are {} points", path.string(), cell, v,
               n_points);
  return static_cast<int>(v);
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

// ---------------------------------------------------------------- claims before allocation
// VTK's readers allocate what a header claims before they read the data, so every count a
// header names is checked first: against the limits, and against what the file's bytes can
// hold (at least one byte per value, deflated at most kMaxDeflateRatio to one in XML files).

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

// Base64 of VTK's binary data, decoded up to `bytes` bytes (fewer if the text ends first).
std::string base64_prefix(std::string_view text, std::size_t bytes) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    return c == '+' ? 62 : c == '/' ? 63 : -1;
  };
  std::string out;
  unsigned buffer = 0;
  int bits = 0;
  for (char c : text) {
    if (out.size() >= bytes || c == '=' || c == '<') break;
    const int v = value(c);
    if (v < 0) continue;  // white space
    buffer = (buffer << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((buffer >> bits) & 0xff);
    }
  }
  return out;
}

// The VTK XML part of a file: its counts against the limits and the file's size, and the
// header of every binary or appended data array (its byte count, or the block table of
// zlib-compressed data) against the bytes that follow it, since VTK allocates what those
// headers say before it reads.
void check_xml_claims(const fs::path& path) {
  const auto& limits = input_limits();
  const double bytes = static_cast<double>(file_bytes(path));
  const double most_values = kMaxDeflateRatio * bytes + 1024;
  std::ifstream in = open_input(path, true);
  // The XML up to the appended data (where binary follows), read in chunks.
  std::string xml, chunk(1 << 16, '\0');
  std::size_t appended = std::string::npos;
  while (in && appended == std::string::npos) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const std::size_t from = xml.size() > 16 ? xml.size() - 16 : 0;
    xml.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
    appended = xml.find("<AppendedData", from);
    if (static_cast<double>(xml.size()) > limits.text_bytes) check_text_size(path);
  }
  std::size_t data_start = std::string::npos;  // the byte after the appended data's '_'
  bool appended_base64 = false;
  if (appended != std::string::npos) {
    const std::size_t close = xml.find('>', appended);
    if (close != std::string::npos) {
      appended_base64 =
          attribute(std::string_view(xml).substr(appended, close - appended), "encoding")
              .value_or("raw") == "base64";
      xml.resize(std::min(xml.size(), close + 1));
      in.clear();
      in.seekg(static_cast<std::streamoff>(close + 1));
      for (char c; in.get(c);)
        if (c == '_') {
          data_start = static_cast<std::size_t>(in.tellg());
          break;
        } else if (!std::isspace(static_cast<unsigned char>(c))) {
          break;
        }
    }
  }
  const std::string_view view(xml);

  struct Claim {
    const char* attribute;
    double limit;
    const char* key;
    double values_each;  // values the file must hold per unit claimed
  };
  const Claim claims[] = {
      {"NumberOfPoints", limits.points, "points", 3},
      {"NumberOfCells", limits.cells, "cells", 1},
      {"NumberOfVerts", limits.cells, "cells", 1},
      {"NumberOfLines", limits.cells, "cells", 1},
      {"NumberOfStrips", limits.cells, "cells", 1},
      {"NumberOfPolys", limits.cells, "cells", 1},
      {"NumberOfComponents", limits.components, "components", 0},
      {"NumberOfTuples", std::max(limits.points, limits.cells), "points", 1},
  };
  double points = 0;
  for (std::size_t open = view.find('<'); open != std::string_view::npos;
       open = view.find('<', open + 1)) {
    const std::size_t close = view.find('>', open);
    if (close == std::string_view::npos) break;
    const std::string_view tag = view.substr(open, close - open);
    for (const Claim& c : claims) {
      const auto value = attribute(tag, c.attribute);
      if (!value) continue;
      char* end = nullptr;
      const double n = value->empty() ? -1 : std::strtod(value->c_str(), &end);
      check_count(path, c.attribute, end && *end == '\0' ? n : -1, c.limit, c.key);
      if (c.values_each > 0 && n * c.values_each > most_values)
        fail_input("{}: {} claims {:.0f}, more than its {:.0f} bytes can hold", path.string(),
                   c.attribute, n, bytes);
      if (std::string_view(c.attribute) == "NumberOfPoints") points += n;
    }
  }
  check_count(path, "the points of all pieces", points, limits.points, "points");

  // The data arrays' headers.
  const std::size_t file_tag = view.find("<VTKFile");
  const std::string_view head =
      file_tag == std::string_view::npos ? std::string_view() : view.substr(file_tag, 512);
  const std::size_t word = attribute(head, "header_type").value_or("UInt32") == "UInt64" ? 8 : 4;
  const bool big_endian = attribute(head, "byte_order").value_or("") == "BigEndian";
  const bool compressed = attribute(head, "compressor").has_value();
  auto word_at = [&](const std::string& raw, std::size_t k) {
    std::uint64_t v = 0;
    for (std::size_t b = 0; b < word; ++b) {
      const auto byte = static_cast<unsigned char>(raw[k * word + (big_endian ? b : word - 1 - b)]);
      v = (v << 8) | byte;
    }
    return static_cast<double>(v);
  };
  // A header read by `fetch(n)` (the first n bytes of the array's data), with `left` bytes of
  // data after its start.
  auto check_header = [&](const std::string& name, auto&& fetch, double left) {
    if (!compressed) {
      const std::string raw = fetch(word);
      if (raw.size() < word) return;  // VTK reports the short read
      if (word_at(raw, 0) > left)
        fail_input("{}: data array '{}' claims {:.0f} bytes, {:.0f} follow", path.string(), name,
                   word_at(raw, 0), left);
      return;
    }
    std::string raw = fetch(3 * word);
    if (raw.size() < 3 * word) return;
    const double blocks = word_at(raw, 0), block = word_at(raw, 1), last = word_at(raw, 2);
    if (blocks * word > left)
      fail_input("{}: data array '{}' claims {:.0f} compressed blocks, {:.0f} bytes follow",
                 path.string(), name, blocks, left);
    // VTK allocates a block's buffer before it reads any: the nominal block size too must be
    // what zlib could make of the bytes that follow.
    check_inflation(path, fmt::format("the block size of data array '{}'", name), block, left);
    if (last > block)
      fail_input(
          "{}: data array '{}': last block of {:.0f} bytes, larger than the block size "
          "{:.0f}",
          path.string(), name, last, block);
    raw = fetch((3 + static_cast<std::size_t>(blocks)) * word);
    if (raw.size() < (3 + blocks) * word) return;
    double stored = 0;
    for (std::size_t b = 0; b < static_cast<std::size_t>(blocks); ++b) {
      const double packed = word_at(raw, 3 + b);
      stored += packed;
      // Every block inflates to `block` bytes, the last to `last` if that is not 0: no more
      // than zlib makes of the block's bytes.
      const bool final = b + 1 == static_cast<std::size_t>(blocks);
      check_inflation(path, fmt::format("block {} of data array '{}'", b, name),
                      final && last > 0 ? last : block, packed);
    }
    if (stored > left)
      fail_input("{}: data array '{}' claims {:.0f} compressed bytes, {:.0f} follow", path.string(),
                 name, stored, left);
  };
  for (const char* element : {"<DataArray", "<Array"}) {
    for (std::size_t open = view.find(element); open != std::string_view::npos;
         open = view.find(element, open + 1)) {
      const std::size_t close = view.find('>', open);
      if (close == std::string_view::npos) break;
      const std::string_view tag = view.substr(open, close - open);
      const std::string format = attribute(tag, "format").value_or("ascii");
      const std::string name = attribute(tag, "Name").value_or("?");
      // VTK 9.1 dereferences the null array it makes of an unknown type.
      static const std::set<std::string> kTypes = {"Int8",    "UInt8",   "Int16", "UInt16",
                                                   "Int32",   "UInt32",  "Int64", "UInt64",
                                                   "Float32", "Float64", "String"};
      const std::string type = attribute(tag, "type").value_or("");
      if (!kTypes.count(type))
        fail_input("{}: data array '{}' has type '{}', expected one of VTK's: {}", path.string(),
                   name, type, fmt::join(kTypes, ", "));
      if (format == "binary" && tag.back() != '/') {
        const std::size_t end = view.find('<', close);
        const std::string_view text =
            view.substr(close + 1, (end == std::string_view::npos ? view.size() : end) - close - 1);
        check_header(
            name, [&](std::size_t n) { return base64_prefix(text, n); },
            static_cast<double>(text.size()) * 3 / 4);
      } else if (format == "appended" && data_start != std::string::npos) {
        const auto offset = attribute(tag, "offset");
        char* end = nullptr;
        const double at = offset ? std::strtod(offset->c_str(), &end) : -1;
        if (!offset || !end || *end != '\0' || !(at >= 0) ||
            at + static_cast<double>(data_start) > bytes)
          fail_input("{}: data array '{}' has offset '{}', outside the appended data",
                     path.string(), name, offset.value_or(""));
        const double left = appended_base64 ? (bytes - static_cast<double>(data_start) - at) * 3 / 4
                                            : bytes - static_cast<double>(data_start) - at;
        check_header(
            name,
            [&](std::size_t n) {
              std::string raw(appended_base64 ? (n + 2) / 3 * 4 + 8 : n, '\0');
              in.clear();
              in.seekg(static_cast<std::streamoff>(data_start + static_cast<std::size_t>(at)));
              in.read(raw.data(), static_cast<std::streamsize>(raw.size()));
              raw.resize(static_cast<std::size_t>(in.gcount()));
              return appended_base64 ? base64_prefix(raw, n) : raw;
            },
            left);
      }
    }
  }
}

template <class Reader>
vtkSmartPointer<Reader> read_xml(const fs::path& path) {
  require_readable(path);
  check_xml_claims(path);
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
  out.points = to_points(pd->GetPoints(), length_scale(pd->GetFieldData(), path), path);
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
      const vtkIdType np = pd->GetNumberOfPoints();
      out.triangles.push_back({point_id(ids, 0, np, c, path), point_id(ids, k, np, c, path),
                               point_id(ids, k + 1, np, c, path)});
      source_cell.push_back(first + c);
    }
  }
  out.point_data = to_arrays(pd->GetPointData());
  if (only_polys) out.cell_data = to_arrays(pd->GetCellData(), &source_cell);
  return out;
}

SurfaceMesh surface_from_grid(vtkUnstructuredGrid* ug, const fs::path& path) {
  SurfaceMesh out;
  out.points = to_points(ug->GetPoints(), length_scale(ug->GetFieldData(), path), path);
  for (vtkIdType c = 0; c < ug->GetNumberOfCells(); ++c) {
    if (ug->GetCellType(c) != VTK_TRIANGLE)
      fail_input("{}: cell {} is of VTK type {}, expected triangles", path.string(), c,
                 ug->GetCellType(c));
    vtkNew<vtkIdList> ids;
    ug->GetCellPoints(c, ids);
    const vtkIdType np = ug->GetNumberOfPoints();
    if (ids->GetNumberOfIds() != 3)
      fail_input("{}: triangle {} has {} points", path.string(), c, ids->GetNumberOfIds());
    out.triangles.push_back({point_id(ids, 0, np, c, path), point_id(ids, 1, np, c, path),
                             point_id(ids, 2, np, c, path)});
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

// Inverted or flat tetrahedra make every stage downstream (volumes, fibres, mechanics) wrong,
// quietly: they are refused where the mesh comes in. Flat: a volume below 1e-12 of the cube of
// its longest edge.
void check_orientation(const TetMesh& mesh, const fs::path& path) {
  std::size_t inverted = 0, flat = 0, first = 0;
  for (std::size_t c = 0; c < mesh.tets.size(); ++c) {
    const auto& t = mesh.tets[c];
    const Eigen::Vector3d a = mesh.points.col(t[1]) - mesh.points.col(t[0]);
    const Eigen::Vector3d b = mesh.points.col(t[2]) - mesh.points.col(t[0]);
    const Eigen::Vector3d d = mesh.points.col(t[3]) - mesh.points.col(t[0]);
    const double v6 = a.cross(b).dot(d);
    const double edge =
        std::max({a.norm(), b.norm(), d.norm(), (b - a).norm(), (d - a).norm(), (d - b).norm()});
    const bool is_flat = std::abs(v6) <= 6e-12 * edge * edge * edge;
    if (!is_flat && v6 > 0) continue;
    if (inverted + flat == 0) first = c;
    (is_flat ? flat : inverted)++;
  }
  if (inverted + flat > 0)
    fail_input(
        "{}: {} inverted and {} flat tetrahedra of {} (the first: cell {}); expected "
        "positive volumes, points ordered as VTK_TETRA says",
        path.string(), inverted, flat, mesh.tets.size(), first);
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
  out.points = to_points(ug->GetPoints(), length_scale(ug->GetFieldData(), path), path);
  out.tets.reserve(ug->GetNumberOfCells());
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < ug->GetNumberOfCells(); ++c) {
    if (ug->GetCellType(c) != VTK_TETRA)
      fail_input("{}: cell {} is of VTK type {}, expected linear tetrahedra (10)", path.string(), c,
                 ug->GetCellType(c));
    ug->GetCellPoints(c, ids);
    const vtkIdType np = ug->GetNumberOfPoints();
    if (ids->GetNumberOfIds() != 4)
      fail_input("{}: tetrahedron {} has {} points", path.string(), c, ids->GetNumberOfIds());
    out.tets.push_back({point_id(ids, 0, np, c, path), point_id(ids, 1, np, c, path),
                        point_id(ids, 2, np, c, path), point_id(ids, 3, np, c, path)});
  }
  if (out.tets.empty()) fail_input("{}: the mesh has no tetrahedra", path.string());
  check_orientation(out, path);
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
  const auto reader = read_xml<vtkXMLPolyDataReader>(path);
  vtkPolyData* pd = reader->GetOutput();
  PolylineSet out;
  out.points = to_points(pd->GetPoints(), length_scale(pd->GetFieldData(), path), path);
  vtkCellArray* lines = pd->GetLines();
  vtkNew<vtkIdList> ids;
  lines->InitTraversal();
  for (vtkIdType c = 0; lines->GetNextCell(ids); ++c) {
    std::vector<int> l;
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
      l.push_back(point_id(ids, k, pd->GetNumberOfPoints(), c, path));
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
