#include "heart/io/vtk_xml.h"

#include <expat.h>
#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/files.h"
#include "heart/io/input_limits.h"

namespace heart::io {
namespace fs = std::filesystem;

namespace {

// ------------------------------------------------------------------------ the XML tree
struct Element {
  std::string name;
  std::map<std::string, std::string> attrs;
  std::string text;  // character data, kept for data arrays only
  std::vector<std::unique_ptr<Element>> children;
  Element* parent = nullptr;
  int line = 0;

  const std::string* attr(const std::string& key) const {
    auto it = attrs.find(key);
    return it == attrs.end() ? nullptr : &it->second;
  }
  std::vector<const Element*> all(const std::string& child) const {
    std::vector<const Element*> out;
    for (const auto& c : children)
      if (c->name == child) out.push_back(c.get());
    return out;
  }
  const Element* first(const std::string& child) const {
    for (const auto& c : children)
      if (c->name == child) return c.get();
    return nullptr;
  }
};

struct TreeBuilder {
  std::unique_ptr<Element> root;
  Element* at = nullptr;
  XML_Parser parser = nullptr;
  int depth = 0;
  bool too_deep = false;
};

bool keeps_text(const std::string& name) {
  return name == "DataArray" || name == "Array";
}

void XMLCALL on_start(void* user, const XML_Char* name, const XML_Char** attrs) {
  auto* b = static_cast<TreeBuilder*>(user);
  if (++b->depth > 64) {  // VTK files nest six deep
    b->too_deep = true;
    XML_StopParser(b->parser, XML_FALSE);
    return;
  }
  auto e = std::make_unique<Element>();
  e->name = name;
  e->line = static_cast<int>(XML_GetCurrentLineNumber(b->parser));
  for (int i = 0; attrs[i]; i += 2) e->attrs[attrs[i]] = attrs[i + 1];
  e->parent = b->at;
  Element* raw = e.get();
  if (b->at)
    b->at->children.push_back(std::move(e));
  else
    b->root = std::move(e);
  b->at = raw;
}

void XMLCALL on_end(void* user, const XML_Char*) {
  auto* b = static_cast<TreeBuilder*>(user);
  --b->depth;
  if (b->at) b->at = b->at->parent;
}

void XMLCALL on_text(void* user, const XML_Char* s, int len) {
  auto* b = static_cast<TreeBuilder*>(user);
  if (b->at && keeps_text(b->at->name)) b->at->text.append(s, static_cast<std::size_t>(len));
}

std::unique_ptr<Element> parse_xml(const std::string& xml, const fs::path& path) {
  TreeBuilder b;
  std::unique_ptr<XML_ParserStruct, void (*)(XML_Parser)> parser(XML_ParserCreate(nullptr),
                                                                 XML_ParserFree);
  if (!parser) fail_runtime("{}: cannot create an XML parser", path.string());
  if (xml.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    fail_input("{}: {} bytes of XML, more than one read takes (2 GB)", path.string(), xml.size());
  b.parser = parser.get();
  XML_SetUserData(parser.get(), &b);
  XML_SetElementHandler(parser.get(), on_start, on_end);
  XML_SetCharacterDataHandler(parser.get(), on_text);
  if (XML_Parse(parser.get(), xml.data(), static_cast<int>(xml.size()), XML_TRUE) ==
      XML_STATUS_ERROR) {
    if (b.too_deep) fail_input("{}: XML nested deeper than 64 elements", path.string());
    fail_input("{}:{}: not well-formed XML: {}", path.string(),
               XML_GetCurrentLineNumber(parser.get()),
               XML_ErrorString(XML_GetErrorCode(parser.get())));
  }
  if (!b.root) fail_input("{}: no XML element", path.string());
  return std::move(b.root);
}

// ------------------------------------------------------------------------ bytes of arrays
// The bytes of one array's data, as a stream: raw (appended) or base64 (inline binary, or
// appended base64) decoded four characters at a time, so that VTK's separately padded header
// and data streams decode as one.
class ByteSource {
 public:
  ByteSource(std::string_view data, bool base64) : data_(data), base64_(base64) {}

  // The bytes left, at most (base64: three per four characters).
  double left() const {
    const double rest = static_cast<double>(data_.size() - pos_);
    return base64_ ? rest * 3 / 4 + static_cast<double>(pending_.size()) : rest;
  }

  // n more bytes, or fewer if the data ends.
  std::string take(std::size_t n) {
    if (!base64_) {
      const std::size_t k = std::min(n, data_.size() - pos_);
      std::string out(data_.substr(pos_, k));
      pos_ += k;
      return out;
    }
    std::string out;
    while (out.size() < n) {
      if (pending_.empty() && !decode_group()) break;
      const std::size_t k = std::min(n - out.size(), pending_.size());
      out.append(pending_, 0, k);
      pending_.erase(0, k);
    }
    return out;
  }

 private:
  static int value(char c) {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return c == '=' ? 64 : -1;
  }
  bool decode_group() {
    int v[4], k = 0;
    while (k < 4 && pos_ < data_.size()) {
      const int x = value(data_[pos_++]);
      if (x >= 0) v[k++] = x;
    }
    if (k < 4) return false;
    const unsigned bits = (unsigned(v[0] & 63) << 18) | (unsigned(v[1] & 63) << 12) |
                          (unsigned(v[2] & 63) << 6) | unsigned(v[3] & 63);
    pending_ += static_cast<char>((bits >> 16) & 0xff);
    if (v[2] != 64) pending_ += static_cast<char>((bits >> 8) & 0xff);
    if (v[3] != 64) pending_ += static_cast<char>(bits & 0xff);
    return true;
  }

  std::string_view data_;
  bool base64_;
  std::size_t pos_ = 0;
  std::string pending_;
};

int type_bytes(const std::string& type) {
  if (type == "Int8" || type == "UInt8" || type == "String") return 1;
  if (type == "Int16" || type == "UInt16") return 2;
  if (type == "Int32" || type == "UInt32" || type == "Float32") return 4;
  if (type == "Int64" || type == "UInt64" || type == "Float64") return 8;
  return 0;
}

struct FileInfo {
  fs::path path;
  bool big_endian = false;
  std::size_t header_word = 4;
  bool compressed = false;
  std::string_view appended;  // the appended data after its '_'
  bool appended_base64 = false;
};

std::uint64_t word_of(const std::string& raw, std::size_t at, std::size_t size, bool big) {
  std::uint64_t v = 0;
  for (std::size_t b = 0; b < size; ++b)
    v = (v << 8) | static_cast<unsigned char>(raw[at + (big ? b : size - 1 - b)]);
  return v;
}

// The array's bytes through VTK's header: exactly `expected` bytes (or, for strings, whatever
// the header says up to `expected`), each size checked against what carries it first.
std::string read_blocks(ByteSource& src, const FileInfo& f, const std::string& name,
                        double expected, bool exact) {
  const std::size_t w = f.header_word;
  auto fail_short = [&] {
    fail_input("{}: data array '{}' ends before its header says", f.path.string(), name);
  };
  if (!f.compressed) {
    const std::string head = src.take(w);
    if (head.size() < w) fail_short();
    const auto n = static_cast<double>(word_of(head, 0, w, f.big_endian));
    if ((exact && n != expected) || n > expected)
      fail_input("{}: data array '{}' holds {:.0f} bytes, expected {}{:.0f}", f.path.string(), name,
                 n, exact ? "" : "at most ", expected);
    if (n > src.left())
      fail_input("{}: data array '{}' claims {:.0f} bytes, {:.0f} follow", f.path.string(), name, n,
                 src.left());
    std::string out = src.take(static_cast<std::size_t>(n));
    if (out.size() < n) fail_short();
    return out;
  }
  const std::string head = src.take(3 * w);
  if (head.size() < 3 * w) fail_short();
  const auto blocks = static_cast<double>(word_of(head, 0, w, f.big_endian));
  const auto block = static_cast<double>(word_of(head, w, w, f.big_endian));
  const auto last = static_cast<double>(word_of(head, 2 * w, w, f.big_endian));
  if (blocks * static_cast<double>(w) > src.left())
    fail_input("{}: data array '{}' claims {:.0f} compressed blocks, {:.0f} bytes follow",
               f.path.string(), name, blocks, src.left());
  const double total = blocks > 0 ? (blocks - 1) * block + (last > 0 ? last : block) : 0;
  if (last > block || (exact && total != expected) || total > expected)
    fail_input("{}: data array '{}' inflates to {:.0f} bytes, expected {}{:.0f}", f.path.string(),
               name, total, exact ? "" : "at most ", expected);
  const auto n_blocks = static_cast<std::size_t>(blocks);
  const std::string sizes = src.take(n_blocks * w);
  if (sizes.size() < n_blocks * w) fail_short();
  std::string out;
  out.reserve(static_cast<std::size_t>(total));
  for (std::size_t b = 0; b < n_blocks; ++b) {
    const auto packed = static_cast<double>(word_of(sizes, b * w, w, f.big_endian));
    const double size = b + 1 == n_blocks && last > 0 ? last : block;
    if (packed > src.left())
      fail_input("{}: data array '{}': block {} claims {:.0f} bytes, {:.0f} follow",
                 f.path.string(), name, b, packed, src.left());
    check_inflation(f.path, fmt::format("block {} of data array '{}'", b, name), size, packed);
    const std::string in = src.take(static_cast<std::size_t>(packed));
    std::string chunk(static_cast<std::size_t>(size), '\0');
    uLongf len = chunk.size();
    if (uncompress(reinterpret_cast<Bytef*>(chunk.data()), &len,
                   reinterpret_cast<const Bytef*>(in.data()), in.size()) != Z_OK ||
        len != chunk.size())
      fail_input("{}: data array '{}': block {} is not the zlib data of {:.0f} bytes",
                 f.path.string(), name, b, size);
    out += chunk;
  }
  return out;
}

// The values of `bytes`, stored as `type` in the file's byte order.
template <class T>
void decode_as(const std::string& bytes, bool big, std::vector<double>& out) {
  out.resize(bytes.size() / sizeof(T));
  for (std::size_t i = 0; i < out.size(); ++i) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, bytes.data() + i * sizeof(T), sizeof(T));
    if (big) std::reverse(b, b + sizeof(T));
    T v;
    std::memcpy(&v, b, sizeof(T));
    out[i] = static_cast<double>(v);
  }
}

void decode_values(const std::string& bytes, const std::string& type, bool big,
                   std::vector<double>& out) {
  if (type == "Int8") return decode_as<std::int8_t>(bytes, big, out);
  if (type == "UInt8" || type == "String") return decode_as<std::uint8_t>(bytes, big, out);
  if (type == "Int16") return decode_as<std::int16_t>(bytes, big, out);
  if (type == "UInt16") return decode_as<std::uint16_t>(bytes, big, out);
  if (type == "Int32") return decode_as<std::int32_t>(bytes, big, out);
  if (type == "UInt32") return decode_as<std::uint32_t>(bytes, big, out);
  if (type == "Int64") return decode_as<std::int64_t>(bytes, big, out);
  if (type == "UInt64") return decode_as<std::uint64_t>(bytes, big, out);
  if (type == "Float32") return decode_as<float>(bytes, big, out);
  decode_as<double>(bytes, big, out);
}

// ------------------------------------------------------------------------ data arrays
struct Array {
  std::string name, type;
  int components = 1;
  std::vector<double> values;
};

double count_attr(const Element& e, const char* key, const fs::path& path, double fallback) {
  const std::string* v = e.attr(key);
  if (!v) {
    if (fallback >= 0) return fallback;
    fail_input("{}:{}: <{}> has no {}", path.string(), e.line, e.name, key);
  }
  double x = -1;
  auto [ptr, ec] = std::from_chars(v->data(), v->data() + v->size(), x);
  if (ec != std::errc() || ptr != v->data() + v->size())
    fail_input("{}:{}: {}=\"{}\" is not a number", path.string(), e.line, key, *v);
  return x;
}

// The values (or, for a String array, the bytes) of `e`, holding `tuples` tuples.
Array read_array(const Element& e, double tuples, const FileInfo& f) {
  const auto& limits = input_limits();
  Array a;
  a.name = e.attr("Name") ? *e.attr("Name") : "";
  a.type = e.attr("type") ? *e.attr("type") : "";
  if (type_bytes(a.type) == 0)
    fail_input(
        "{}:{}: data array '{}' has type '{}', expected Int8 ... UInt64, Float32, Float64 "
        "or String",
        f.path.string(), e.line, a.name, a.type);
  const double comps = count_attr(e, "NumberOfComponents", f.path, 1);
  check_count(f.path, fmt::format("data array '{}': NumberOfComponents", a.name), comps,
              limits.components, "components");
  if (comps < 1) fail_input("{}: data array '{}' has no components", f.path.string(), a.name);
  a.components = static_cast<int>(comps);
  const bool strings = a.type == "String";
  // Strings: any number of bytes up to 1 MB (they are names and units); numbers: exactly.
  const double expected = strings ? 1 << 20 : tuples * comps * type_bytes(a.type);
  const std::string format = e.attr("format") ? *e.attr("format") : "ascii";
  std::string bytes;
  if (format == "ascii") {
    const std::string& t = e.text;
    const char* p = t.data();
    const char* end = t.data() + t.size();
    const double want = strings ? -1 : tuples * comps;
    if (want > static_cast<double>(t.size() + 1) / 2)
      fail_input("{}:{}: data array '{}' needs {:.0f} values, its text holds fewer",
                 f.path.string(), e.line, a.name, want);
    for (;;) {
      while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
      if (p == end) break;
      double v = 0;
      auto [q, ec] = std::from_chars(p, end, v);
      if (ec != std::errc() || q == p)
        fail_input("{}:{}: data array '{}': '{}' is not a number", f.path.string(), e.line, a.name,
                   std::string(p, std::min<std::ptrdiff_t>(end - p, 20)));
      a.values.push_back(v);
      p = q;
      if (strings ? a.values.size() > expected : static_cast<double>(a.values.size()) > want) break;
    }
    if (!strings && static_cast<double>(a.values.size()) != want)
      fail_input("{}:{}: data array '{}' holds {} values, expected {:.0f}", f.path.string(), e.line,
                 a.name, a.values.size(), want);
    return a;
  }
  if (format == "binary") {
    ByteSource src(e.text, true);
    bytes = read_blocks(src, f, a.name, expected, !strings);
  } else if (format == "appended") {
    const double offset = count_attr(e, "offset", f.path, -1);
    if (!(offset >= 0) || offset > static_cast<double>(f.appended.size()))
      fail_input("{}:{}: data array '{}' at offset {}, outside the appended data of {} bytes",
                 f.path.string(), e.line, a.name, offset, f.appended.size());
    ByteSource src(f.appended.substr(static_cast<std::size_t>(offset)), f.appended_base64);
    bytes = read_blocks(src, f, a.name, expected, !strings);
  } else {
    fail_input("{}:{}: data array '{}' has format '{}', expected ascii, binary or appended",
               f.path.string(), e.line, a.name, format);
  }
  decode_values(bytes, a.type, f.big_endian, a.values);
  return a;
}

std::string first_string(const Array& a) {
  std::string s;
  for (double v : a.values) {
    if (v == 0) break;
    s += static_cast<char>(static_cast<int>(v));
  }
  return s;
}

void read_attributes(const Element* data, double tuples, const FileInfo& f, ArrayMap& out) {
  if (!data) return;
  for (const Element* e : data->all("DataArray")) {
    Array a = read_array(*e, tuples, f);
    if (a.type == "String" || a.name.empty()) continue;
    const bool integer = a.type != "Float32" && a.type != "Float64";
    out[a.name] = DataArray{a.components, integer, std::move(a.values)};
  }
}

XmlCells read_cells(const Element* e, double n, const FileInfo& f, const char* what) {
  XmlCells c;
  if (!e) {
    if (n > 0)
      fail_input("{}: {} {} claimed without a <{}> element", f.path.string(), n, what, what);
    return c;
  }
  const Element *conn = nullptr, *offs = nullptr;
  for (const Element* a : e->all("DataArray")) {
    const std::string* name = a->attr("Name");
    if (name && *name == "connectivity") conn = a;
    if (name && *name == "offsets") offs = a;
  }
  if (!conn || !offs)
    fail_input("{}: <{}> needs connectivity and offsets arrays", f.path.string(), what);
  c.offsets = read_array(*offs, n, f).values;
  double ids = 0;
  for (std::size_t k = 0; k < c.offsets.size(); ++k) {
    const double o = c.offsets[k];
    if (!(o >= ids) || o != std::floor(o) || o > 8 * input_limits().cells)
      fail_input("{}: <{}> offset {} is {}, expected a count no smaller than {}", f.path.string(),
                 what, k, o, ids);
    ids = o;
  }
  c.connectivity = read_array(*conn, ids, f).values;
  return c;
}

}  // namespace

XmlPiece read_vtk_xml(const fs::path& path, const std::string& type) {
  const auto& limits = input_limits();
  std::ifstream in = open_input(path, true);
  check_text_size(path);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

  FileInfo f;
  f.path = path;
  std::string xml = file;
  const std::size_t appended = file.find("<AppendedData");
  if (appended != std::string::npos) {
    const std::size_t close = file.find('>', appended);
    const std::size_t mark = close == std::string::npos ? close : file.find('_', close);
    if (mark == std::string::npos)
      fail_input("{}: <AppendedData> without the '_' that starts its data", path.string());
    const std::string tag = file.substr(appended, close - appended);
    f.appended_base64 = tag.find("base64") != std::string::npos;
    std::string_view rest(file);
    rest = rest.substr(mark + 1);
    // The data end where the element closes (base64) or where the file does (raw: the closing
    // tags after the data are harmless past any array's end).
    if (f.appended_base64) rest = rest.substr(0, rest.find('<'));
    f.appended = rest;
    xml = file.substr(0, appended) + "</VTKFile>";
  }
  // f.appended points into `file`, which lives to the end of this function.
  const auto root = parse_xml(xml, path);
  if (root->name != "VTKFile")
    fail_input("{}: the root element is <{}>, expected <VTKFile>", path.string(), root->name);
  const std::string file_type = root->attr("type") ? *root->attr("type") : "";
  if (file_type != type)
    fail_input("{}: a VTK file of type '{}', expected {}", path.string(), file_type, type);
  f.big_endian = root->attr("byte_order") && *root->attr("byte_order") == "BigEndian";
  const std::string header = root->attr("header_type") ? *root->attr("header_type") : "UInt32";
  if (header != "UInt32" && header != "UInt64")
    fail_input("{}: header_type '{}', expected UInt32 or UInt64", path.string(), header);
  f.header_word = header == "UInt64" ? 8 : 4;
  if (const std::string* c = root->attr("compressor")) {
    if (*c != "vtkZLibDataCompressor")
      fail_input(
          "{}: compressor '{}' is not read, expected vtkZLibDataCompressor or none "
          "(save the file again with zlib)",
          path.string(), *c);
    f.compressed = true;
  }
  const Element* data = root->first(type);
  if (!data) fail_input("{}: no <{}> element", path.string(), type);
  const auto pieces = data->all("Piece");
  if (pieces.size() != 1)
    fail_input("{}: {} pieces, expected one (merge the pieces first)", path.string(),
               pieces.size());
  const Element& piece = *pieces.front();

  XmlPiece out;
  out.type = type;
  out.length_scale = units::mm;
  for (const Element* fd : {data->first("FieldData"), piece.first("FieldData")}) {
    if (!fd) continue;
    for (const Element* e : fd->all("Array")) {
      const double tuples = count_attr(*e, "NumberOfTuples", path, 1);
      check_count(path, "a field array's NumberOfTuples", tuples, limits.cells, "cells");
      const Array a = read_array(*e, tuples, f);
      if (a.name != "length_unit") continue;
      const std::string unit = first_string(a);
      if (unit == "m")
        out.length_scale = units::m;
      else if (unit != "mm")
        fail_input("{}: FieldData length_unit is '{}', expected 'mm' or 'm'", path.string(), unit);
    }
  }

  const double n_points = count_attr(piece, "NumberOfPoints", path, -1);
  check_count(path, "NumberOfPoints", n_points, limits.points, "points");
  const Element* points = piece.first("Points");
  if (n_points > 0) {
    const Element* pa = points ? points->first("DataArray") : nullptr;
    if (!pa)
      fail_input("{}: NumberOfPoints is {} but there is no <Points> array", path.string(),
                 n_points);
    Array p = read_array(*pa, n_points, f);
    if (p.components != 3)
      fail_input("{}: the points have {} components, expected 3", path.string(), p.components);
    out.points = std::move(p.values);
  }
  double n_cells = 0;
  if (type == "UnstructuredGrid") {
    n_cells = count_attr(piece, "NumberOfCells", path, -1);
    check_count(path, "NumberOfCells", n_cells, limits.cells, "cells");
    const Element* cells = piece.first("Cells");
    out.cells = read_cells(cells, n_cells, f, "Cells");
    if (n_cells > 0) {
      const Element* types = nullptr;
      for (const Element* a : cells->all("DataArray"))
        if (a->attr("Name") && *a->attr("Name") == "types") types = a;
      if (!types) fail_input("{}: <Cells> has no types array", path.string());
      out.types = read_array(*types, n_cells, f).values;
    }
  } else {
    const char* kinds[] = {"Verts", "Lines", "Strips", "Polys"};
    XmlCells* into[] = {&out.verts, &out.lines, &out.strips, &out.polys};
    for (int k = 0; k < 4; ++k) {
      const double n = count_attr(piece, (std::string("NumberOf") + kinds[k]).c_str(), path, 0);
      check_count(path, fmt::format("NumberOf{}", kinds[k]), n, limits.cells, "cells");
      *into[k] = read_cells(piece.first(kinds[k]), n, f, kinds[k]);
      n_cells += n;
    }
  }
  read_attributes(piece.first("PointData"), n_points, f, out.point_data);
  read_attributes(piece.first("CellData"), n_cells, f, out.cell_data);
  for (std::size_t i = 0; i < out.points.size(); ++i)
    if (!std::isfinite(out.points[i]))
      fail_input("{}: point {} has coordinate {}, expected finite coordinates", path.string(),
                 i / 3, out.points[i]);
  return out;
}

}  // namespace heart::io
