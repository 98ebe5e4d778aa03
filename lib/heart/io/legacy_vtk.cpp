#include "heart/io/legacy_vtk.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/files.h"
#include "heart/io/input_limits.h"

namespace heart::io {
namespace fs = std::filesystem;

namespace {

// Bytes per value of a legacy type name; 0 for a type that is not numeric.
int type_size(const std::string& type) {
  if (type == "unsigned_char" || type == "char") return 1;
  if (type == "unsigned_short" || type == "short") return 2;
  if (type == "unsigned_int" || type == "int" || type == "float" || type == "vtkIdType" ||
      type == "vtktypeint32" || type == "vtktypeuint32")
    return 4;
  if (type == "unsigned_long" || type == "long" || type == "double" || type == "vtktypeint64" ||
      type == "vtktypeuint64")
    return 8;
  return 0;
}

bool is_real(const std::string& type) {
  return type == "float" || type == "double";
}

// Reads the file: keyword lines, and values in ASCII tokens or big-endian binary.
class Cursor {
 public:
  Cursor(std::string bytes, fs::path path) : buf_(std::move(bytes)), path_(std::move(path)) {}

  const fs::path& path() const { return path_; }
  void set_binary(bool b) { binary_ = b; }
  bool binary() const { return binary_; }

  // "line N" in ASCII files, "byte N" in binary ones (where lines mean little).
  std::string where() const {
    if (binary_) return fmt::format("byte {}", pos_);
    return fmt::format("line {}", 1 + std::count(buf_.begin(), buf_.begin() + pos_, '\n'));
  }

  template <class... Args>
  [[noreturn]] void fail(fmt::format_string<Args...> f, Args&&... args) const {
    fail_input("{}: {}: {}", path_.string(), where(), fmt::format(f, std::forward<Args>(args)...));
  }

  // The next non-blank line's words; false at the end of the file.
  bool keyword_line(std::vector<std::string>& words) {
    words.clear();
    while (pos_ < buf_.size()) {
      const std::size_t end = std::min(buf_.find('\n', pos_), buf_.size());
      std::istringstream in(buf_.substr(pos_, std::min<std::size_t>(end - pos_, 4096)));
      pos_ = end + (end < buf_.size());
      for (std::string w; words.size() < 8 && in >> w;) words.push_back(w);
      if (!words.empty()) return true;
    }
    return false;
  }

  // The rest of the current line as it is (the title).
  std::string raw_line() {
    const std::size_t end = std::min(buf_.find('\n', pos_), buf_.size());
    std::string out = buf_.substr(pos_, end - pos_);
    pos_ = end + (end < buf_.size());
    if (!out.empty() && out.back() == '\r') out.pop_back();
    return out;
  }

  // n values of `type`: checked against the bytes left before the vector is made.
  std::vector<double> values(double n, const std::string& type, const char* what) {
    const int size = type_size(type);
    if (size == 0) fail("{}: type '{}' is not a numeric type", what, type);
    const double left = static_cast<double>(buf_.size() - pos_);
    if (!(n >= 0) || n * (binary_ ? size : 2) > left + (binary_ ? 0 : 1))
      fail("{}: {:.0f} values of {} claimed, {:.0f} bytes left", what, n, type, left);
    const auto count = static_cast<std::size_t>(n);
    std::vector<double> out(count);
    if (binary_) {
      for (std::size_t i = 0; i < count; ++i) out[i] = binary_value(type, size);
      return out;
    }
    for (std::size_t i = 0; i < count; ++i) {
      skip_space();
      const char* b = buf_.data() + pos_;
      const char* e = buf_.data() + buf_.size();
      double v = 0;
      auto [ptr, ec] = std::from_chars(b, e, v);
      if (ec != std::errc() || ptr == b ||
          (ptr < e && !std::isspace(static_cast<unsigned char>(*ptr))))
        fail("{}: value {} of {} is not a number", what, i, count);
      pos_ = static_cast<std::size_t>(ptr - buf_.data());
      out[i] = v;
    }
    return out;
  }

  // n strings (FieldData): binary ones carry a length prefix, ASCII ones a line each.
  std::vector<std::string> strings(double n, const char* what) {
    if (!(n >= 0) || n > static_cast<double>(buf_.size() - pos_) + 1)
      fail("{}: {:.0f} strings claimed", what, n);
    std::vector<std::string> out;
    for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
      if (!binary_) {
        out.push_back(raw_line());
        continue;
      }
      if (pos_ >= buf_.size()) fail("{}: the file ends in string {}", what, i);
      const auto head = static_cast<unsigned char>(buf_[pos_++]);
      std::uint64_t length = 0;
      int extra = 0;  // VTK's encoding: the two high bits say how many bytes hold the length
      switch (head & 0xC0) {
        case 0xC0:
          length = head & 0x3F;
          break;
        case 0x80:
          extra = 1;
          length = head & 0x3F;
          break;
        case 0x40:
          extra = 3;
          length = head & 0x3F;
          break;
        default:
          extra = 7;
          length = head & 0x3F;
          break;
      }
      for (int k = 0; k < extra; ++k) {
        if (pos_ >= buf_.size()) fail("{}: the file ends in string {}", what, i);
        length = (length << 8) | static_cast<unsigned char>(buf_[pos_++]);
      }
      if (length > buf_.size() - pos_) fail("{}: string {} claims {} bytes", what, i, length);
      out.push_back(buf_.substr(pos_, length));
      pos_ += length;
    }
    return out;
  }

 private:
  void skip_space() {
    while (pos_ < buf_.size() && std::isspace(static_cast<unsigned char>(buf_[pos_]))) ++pos_;
  }

  double binary_value(const std::string& type, int size) {
    std::uint64_t bits = 0;
    for (int k = 0; k < size; ++k) bits = (bits << 8) | static_cast<unsigned char>(buf_[pos_ + k]);
    pos_ += size;
    auto as_signed = [&](int bytes) {
      const std::uint64_t sign = std::uint64_t{1} << (8 * bytes - 1);
      return static_cast<double>(static_cast<std::int64_t>((bits ^ sign) - sign));
    };
    if (type == "float") {
      const auto u = static_cast<std::uint32_t>(bits);
      float f;
      std::memcpy(&f, &u, 4);
      return f;
    }
    if (type == "double") {
      double d;
      std::memcpy(&d, &bits, 8);
      return d;
    }
    if (type.rfind("unsigned", 0) == 0 || type == "vtktypeuint32" || type == "vtktypeuint64")
      return static_cast<double>(bits);
    return as_signed(size);
  }

  std::string buf_;
  fs::path path_;
  std::size_t pos_ = 0;
  bool binary_ = false;
};

double count_of(const Cursor& c, const std::vector<std::string>& words, std::size_t i,
                const char* what) {
  if (i >= words.size()) c.fail("{}: expected a count", what);
  double v = -1;
  auto [ptr, ec] = std::from_chars(words[i].data(), words[i].data() + words[i].size(), v);
  if (ec != std::errc() || ptr != words[i].data() + words[i].size())
    c.fail("{}: '{}' is not a count", what, words[i]);
  return v;
}

struct Cells {
  std::vector<std::vector<double>> cells;  // point ids as read: checked before narrowing
};

// A cell section: 4.x "KEY n size" then size values (count, ids ...); 5.x "KEY n+1 size" then
// OFFSETS and CONNECTIVITY.
Cells read_cells(Cursor& c, const std::vector<std::string>& words, bool offsets_form) {
  const char* what = words[0].c_str();
  const auto& limits = input_limits();
  const double n = count_of(c, words, 1, what), size = count_of(c, words, 2, what);
  check_count(c.path(), fmt::format("{} (cells)", words[0]), n, limits.cells + 1, "cells");
  check_count(c.path(), fmt::format("{} (size)", words[0]), size, 8 * limits.cells, "cells");
  Cells out;
  std::vector<std::string> line;
  if (offsets_form) {
    if (!c.keyword_line(line) || line[0] != "OFFSETS" || line.size() < 2)
      c.fail("{}: expected OFFSETS type", what);
    const auto offsets = c.values(n, line[1], "OFFSETS");
    if (!c.keyword_line(line) || line[0] != "CONNECTIVITY" || line.size() < 2)
      c.fail("{}: expected CONNECTIVITY type", what);
    const auto ids = c.values(size, line[1], "CONNECTIVITY");
    for (std::size_t k = 0; k + 1 < offsets.size(); ++k) {
      if (!(offsets[k] >= 0 && offsets[k] <= offsets[k + 1] && offsets[k + 1] <= size))
        c.fail("{}: offsets {} and {} do not index the {} ids", what, offsets[k], offsets[k + 1],
               size);
      out.cells.emplace_back(ids.begin() + static_cast<std::ptrdiff_t>(offsets[k]),
                             ids.begin() + static_cast<std::ptrdiff_t>(offsets[k + 1]));
    }
    return out;
  }
  const auto v = c.values(size, "int", what);
  std::size_t at = 0;
  for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k) {
    if (at >= v.size()) c.fail("{}: cell {} is past the {} values", what, k, size);
    const double m = v[at++];
    if (!(m >= 0) || m > static_cast<double>(v.size() - at))
      c.fail("{}: cell {} claims {} points, {} values left", what, k, m, v.size() - at);
    out.cells.emplace_back(v.begin() + static_cast<std::ptrdiff_t>(at),
                           v.begin() + static_cast<std::ptrdiff_t>(at + std::size_t(m)));
    at += static_cast<std::size_t>(m);
  }
  return out;
}

// FIELD name k: k arrays "NAME COMPONENTS TUPLES TYPE" and their values (strings kept only
// for length_unit).
void read_field(Cursor& c, const std::vector<std::string>& words, double tuples_expected,
                ArrayMap* arrays, std::string* length_unit) {
  const auto& limits = input_limits();
  const double k = count_of(c, words, 2, "FIELD");
  check_count(c.path(), "FIELD (arrays)", k, limits.components, "components");
  std::vector<std::string> line;
  for (std::size_t a = 0; a < static_cast<std::size_t>(k); ++a) {
    if (!c.keyword_line(line) || line.size() < 4)
      c.fail("FIELD: expected NAME COMPONENTS TUPLES TYPE");
    if (line[0] == "NULL_ARRAY") continue;
    const double comps = count_of(c, line, 1, "FIELD array"),
                 tuples = count_of(c, line, 2, "FIELD array");
    check_count(c.path(), fmt::format("FIELD array '{}' (components)", line[0]), comps,
                limits.components, "components");
    check_count(c.path(), fmt::format("FIELD array '{}' (tuples)", line[0]), tuples,
                std::max(limits.points, limits.cells), "points");
    if (line[3] == "string" || line[3] == "utf8_string") {
      const auto s = c.strings(comps * tuples, "FIELD string array");
      if (line[0] == "length_unit" && length_unit && !s.empty()) *length_unit = s.front();
      continue;
    }
    auto values = c.values(comps * tuples, line[3], "FIELD array");
    if (!arrays) continue;
    if (tuples_expected >= 0 && tuples != tuples_expected)
      c.fail("FIELD array '{}' has {} tuples, expected {}", line[0], tuples, tuples_expected);
    (*arrays)[line[0]] = DataArray{static_cast<int>(comps), !is_real(line[3]), std::move(values)};
  }
}

}  // namespace

SurfaceMesh read_legacy_surface(const fs::path& path) {
  std::ifstream in = open_input(path, true);
  check_text_size(path);
  Cursor c(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()),
           path);
  const auto& limits = input_limits();
  const std::string version = c.raw_line();
  if (version.rfind("# vtk DataFile Version ", 0) != 0)
    fail_input("{}: not a legacy VTK file (the first line is not '# vtk DataFile Version N')",
               path.string());
  const bool offsets_form = version.size() > 23 && version[23] >= '5';
  c.raw_line();  // the title
  std::vector<std::string> words;
  if (!c.keyword_line(words)) c.fail("expected ASCII or BINARY");
  std::string mode = words[0];
  std::transform(mode.begin(), mode.end(), mode.begin(), ::toupper);
  if (mode != "ASCII" && mode != "BINARY") c.fail("'{}', expected ASCII or BINARY", words[0]);
  c.set_binary(mode == "BINARY");

  bool grid = false, have_dataset = false;
  std::string length_unit = "mm";
  std::vector<double> points;
  Cells polys, grid_cells;
  std::vector<double> cell_types;
  std::size_t other_cells = 0;  // vertices and lines, before the polygons in cell order
  ArrayMap point_data, cell_data;
  ArrayMap* attributes = nullptr;
  double attribute_tuples = -1;
  while (c.keyword_line(words)) {
    const std::string& key = words[0];
    if (key == "DATASET") {
      if (words.size() < 2 || (words[1] != "POLYDATA" && words[1] != "UNSTRUCTURED_GRID"))
        c.fail("DATASET {}, expected POLYDATA or UNSTRUCTURED_GRID",
               words.size() > 1 ? words[1] : "");
      grid = words[1] == "UNSTRUCTURED_GRID";
      have_dataset = true;
    } else if (!have_dataset) {
      c.fail("'{}' before DATASET", key);
    } else if (key == "POINTS") {
      const double n = count_of(c, words, 1, "POINTS");
      check_count(path, "POINTS", n, limits.points, "points");
      if (words.size() < 3) c.fail("POINTS: expected a type");
      points = c.values(3 * n, words[2], "POINTS");
    } else if (key == "POLYGONS" || key == "VERTICES" || key == "LINES") {
      if (grid) c.fail("{} in an UNSTRUCTURED_GRID", key);
      Cells cs = read_cells(c, words, offsets_form);
      if (key == "POLYGONS")
        polys = std::move(cs);
      else
        other_cells += cs.cells.size();
    } else if (key == "TRIANGLE_STRIPS") {
      c.fail("triangle strips are not supported, expected polygons");
    } else if (key == "CELLS") {
      if (!grid) c.fail("CELLS in POLYDATA");
      grid_cells = read_cells(c, words, offsets_form);
    } else if (key == "CELL_TYPES") {
      const double n = count_of(c, words, 1, "CELL_TYPES");
      if (n != static_cast<double>(grid_cells.cells.size()))
        c.fail("CELL_TYPES {}, expected {} as CELLS says", n, grid_cells.cells.size());
      cell_types = c.values(n, "int", "CELL_TYPES");
    } else if (key == "POINT_DATA" || key == "CELL_DATA") {
      attribute_tuples = count_of(c, words, 1, key.c_str());
      const double expected = key == "POINT_DATA"
                                  ? static_cast<double>(points.size() / 3)
                                  : static_cast<double>(grid ? grid_cells.cells.size()
                                                             : other_cells + polys.cells.size());
      if (attribute_tuples != expected)
        c.fail("{} {}, expected {}", key, attribute_tuples, expected);
      attributes = key == "POINT_DATA" ? &point_data : &cell_data;
    } else if (key == "FIELD") {
      read_field(c, words, attributes ? attribute_tuples : -1, attributes, &length_unit);
    } else if (key == "METADATA") {
      std::string l;
      do l = c.raw_line();
      while (!l.empty() && l.find_first_not_of(" \t\r") != std::string::npos);
    } else if (!attributes) {
      c.fail("unknown keyword '{}'", key);
    } else {
      // Attributes: the values per tuple and the type follow from the keyword.
      double per = 0;
      std::string type, name = words.size() > 1 ? words[1] : "";
      if (key == "SCALARS") {
        if (words.size() < 3) c.fail("SCALARS: expected NAME TYPE [COMPONENTS]");
        type = words[2];
        per = words.size() > 3 ? count_of(c, words, 3, "SCALARS") : 1;
        std::vector<std::string> table;
        if (!c.keyword_line(table) || table[0] != "LOOKUP_TABLE")
          c.fail("SCALARS: expected LOOKUP_TABLE");
      } else if (key == "COLOR_SCALARS") {
        per = count_of(c, words, 2, "COLOR_SCALARS");
        type = c.binary() ? "unsigned_char" : "float";
      } else if (key == "VECTORS" || key == "NORMALS" || key == "TENSORS") {
        if (words.size() < 3) c.fail("{}: expected NAME TYPE", key);
        per = key == "TENSORS" ? 9 : 3;
        type = words[2];
      } else if (key == "TEXTURE_COORDINATES") {
        per = count_of(c, words, 2, "TEXTURE_COORDINATES");
        if (words.size() < 4) c.fail("TEXTURE_COORDINATES: expected NAME DIM TYPE");
        type = words[3];
      } else if (key == "LOOKUP_TABLE") {  // a table of its own: size RGBA entries, skipped
        c.values(4 * count_of(c, words, 2, "LOOKUP_TABLE"), c.binary() ? "unsigned_char" : "float",
                 "LOOKUP_TABLE");
        continue;
      } else {
        c.fail("unknown keyword '{}'", key);
      }
      check_count(path, fmt::format("{} '{}' (components)", key, name), per, limits.components,
                  "components");
      auto values = c.values(per * attribute_tuples, type, key.c_str());
      (*attributes)[name] = DataArray{static_cast<int>(per), !is_real(type), std::move(values)};
    }
  }
  if (!have_dataset) fail_input("{}: no DATASET", path.string());

  const double scale = length_unit == "m" ? units::m : length_unit == "mm" ? units::mm : -1;
  if (scale < 0)
    fail_input("{}: FieldData length_unit is '{}', expected 'mm' or 'm'", path.string(),
               length_unit);
  SurfaceMesh out;
  const auto n_points = static_cast<Eigen::Index>(points.size() / 3);
  out.points.resize(3, n_points);
  for (Eigen::Index i = 0; i < n_points; ++i)
    for (int k = 0; k < 3; ++k) {
      const double v = points[static_cast<std::size_t>(3 * i + k)];
      if (!std::isfinite(v))
        fail_input("{}: point {} has coordinate {}, expected finite coordinates", path.string(), i,
                   v);
      out.points(k, i) = v * scale;
    }
  auto id = [&](double v, std::size_t cell) {
    if (!(v >= 0 && v < static_cast<double>(n_points)) || v != std::floor(v))
      fail_input("{}: cell {} refers to point {}, but there are {} points", path.string(), cell, v,
                 n_points);
    return static_cast<int>(v);
  };
  std::vector<std::size_t> source_cell;
  const auto& cells = grid ? grid_cells.cells : polys.cells;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const auto& cell = cells[k];
    if (grid && (cell_types.size() != cells.size() || cell_types[k] != 5 || cell.size() != 3))
      fail_input("{}: cell {} is not a triangle (VTK type 5), expected triangles", path.string(),
                 k);
    if (cell.size() < 3)
      fail_input("{}: polygon {} has {} vertices", path.string(), k, cell.size());
    for (std::size_t j = 1; j + 1 < cell.size(); ++j) {
      out.triangles.push_back({id(cell[0], k), id(cell[j], k), id(cell[j + 1], k)});
      source_cell.push_back(grid ? k : other_cells + k);
    }
  }
  out.point_data = std::move(point_data);
  if (grid || other_cells == 0) {
    for (auto& [name, d] : cell_data) {
      DataArray t{d.components, d.integer, {}};
      t.values.reserve(source_cell.size() * static_cast<std::size_t>(d.components));
      for (std::size_t s : source_cell)
        for (int k = 0; k < d.components; ++k)
          t.values.push_back(
              d.values[s * static_cast<std::size_t>(d.components) + static_cast<std::size_t>(k)]);
      out.cell_data[name] = std::move(t);
    }
  }
  return out;
}

}  // namespace heart::io
