#include "heart/io/gmsh_files.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <iterator>
#include <string>
#include <string_view>
#include <unordered_map>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/files.h"
#include "heart/io/input_limits.h"

namespace heart::io {
namespace fs = std::filesystem;

namespace {

// Whitespace-separated words of an ASCII .msh file, with the line of each for messages.
class Words {
 public:
  Words(std::string text, fs::path path) : buf_(std::move(text)), path_(std::move(path)) {}

  template <class... Args>
  [[noreturn]] void fail(fmt::format_string<Args...> f, Args&&... args) const {
    const auto line = 1 + std::count(buf_.begin(), buf_.begin() + start_, '\n');
    fail_input("{}: line {}: {}", path_.string(), line,
               fmt::format(f, std::forward<Args>(args)...));
  }

  bool at_end() {
    skip_space();
    return pos_ >= buf_.size();
  }

  std::string_view word(const char* what) {
    skip_space();
    start_ = pos_;
    if (pos_ >= buf_.size()) fail("the file ends where {} was expected", what);
    while (pos_ < buf_.size() && !std::isspace(static_cast<unsigned char>(buf_[pos_]))) ++pos_;
    return std::string_view(buf_).substr(start_, pos_ - start_);
  }

  void expect(const char* keyword) {
    const std::string_view w = word(keyword);
    if (w != keyword) fail("expected {}, found '{}'", keyword, w);
  }

  double number(const char* what) {
    const std::string_view w = word(what);
    double v = 0;
    const auto [ptr, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (ec != std::errc() || ptr != w.data() + w.size() || !std::isfinite(v))
      fail("{}: '{}' is not a number", what, w);
    return v;
  }

  long long integer(const char* what) {
    const std::string_view w = word(what);
    long long v = 0;
    const auto [ptr, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (ec != std::errc() || ptr != w.data() + w.size())
      fail("{}: '{}' is not a whole number", what, w);
    return v;
  }

  // A count the file claims: within the limit, and no more items than the bytes left can hold
  // at `bytes_each` (each item takes at least that many characters).
  std::size_t count(const char* what, double limit, std::string_view key, double bytes_each) {
    const auto n = static_cast<double>(integer(what));
    check_count(path_, what, n, limit, key);
    if (n * bytes_each > static_cast<double>(buf_.size() - pos_) + 1)
      fail("{} claims {:.0f}, more than the rest of the file holds", what, n);
    return static_cast<std::size_t>(n);
  }

  // Past the $End of a section the reader does not use ($PhysicalNames, $Periodic, ...).
  void skip_section(std::string_view name) {
    const std::string end = "$End" + std::string(name.substr(1));
    while (true) {
      const std::string_view w = word(end.c_str());
      if (w == end) return;
    }
  }

 private:
  void skip_space() {
    while (pos_ < buf_.size() && std::isspace(static_cast<unsigned char>(buf_[pos_]))) ++pos_;
  }

  std::string buf_;
  fs::path path_;
  std::size_t pos_ = 0, start_ = 0;
};

// Nodes of the element types the reader keeps or skips; -1 for the rest.
int nodes_of(long long type) {
  switch (type) {
    case 15:
      return 1;  // point
    case 1:
      return 2;  // line
    case 8:
      return 3;  // second-order line (on curves only: skipped)
    case 2:
      return 3;  // triangle
    case 4:
      return 4;  // tetrahedron
    default:
      return -1;
  }
}

const char* type_name(long long type) {
  switch (type) {
    case 3:
      return "quadrangle";
    case 5:
      return "hexahedron";
    case 6:
      return "prism";
    case 7:
      return "pyramid";
    case 9:
      return "second-order triangle";
    case 11:
      return "second-order tetrahedron";
    default:
      return "element";
  }
}

struct Reader {
  Words& in;
  bool v4;
  std::unordered_map<long long, int> node_index;  // node tag -> index into coords
  std::vector<Eigen::Vector3d> coords;
  std::unordered_map<long long, int> physical[4];  // 4.1: entity tag -> its first physical tag
  std::vector<std::array<long long, 4>> tets;
  std::vector<int> tet_tags;
  std::vector<std::array<long long, 3>> tris;
  std::vector<int> tri_tags;

  void entities() {
    std::size_t n[4];
    for (auto& k : n) k = in.count("the entity count", input_limits().cells, "cells", 8);
    for (int dim = 0; dim < 4; ++dim)
      for (std::size_t e = 0; e < n[dim]; ++e) {
        const long long tag = in.integer("an entity tag");
        for (int k = 0; k < (dim == 0 ? 3 : 6); ++k) in.number("an entity's bounding box");
        const std::size_t np = in.count("the physical tags", input_limits().cells, "cells", 2);
        for (std::size_t k = 0; k < np; ++k) {
          const long long p = in.integer("a physical tag");
          if (k == 0) physical[dim][tag] = static_cast<int>(p);
        }
        if (dim == 0) continue;
        const std::size_t nb = in.count("the bounding entities", input_limits().cells, "cells", 2);
        for (std::size_t k = 0; k < nb; ++k) in.integer("a bounding entity");
      }
    in.expect("$EndEntities");
  }

  // A 4.1 $Nodes or $Elements header: blocks, items, smallest and largest tag; the blocks.
  std::size_t section_header(const std::string& item, double limit, std::string_view key) {
    const std::size_t blocks = in.count(("the " + item + " blocks").c_str(), limit, key, 8);
    in.count(("the " + item + " count").c_str(), limit, key, 4);
    in.integer(("the smallest " + item + " tag").c_str());
    in.integer(("the largest " + item + " tag").c_str());
    return blocks;
  }

  void add_node(long long tag, const Eigen::Vector3d& x) {
    if (!node_index.emplace(tag, static_cast<int>(coords.size())).second)
      in.fail("node {} appears twice", tag);
    coords.push_back(x * units::mm);
  }

  Eigen::Vector3d point() {
    Eigen::Vector3d x;
    for (int k = 0; k < 3; ++k) x[k] = in.number("a node coordinate");
    return x;
  }

  void nodes() {
    const double limit = input_limits().points;
    if (!v4) {
      const std::size_t n = in.count("the node count", limit, "points", 8);
      for (std::size_t i = 0; i < n; ++i) {
        const long long tag = in.integer("a node tag");
        add_node(tag, point());
      }
    } else {
      const std::size_t blocks = section_header("node", limit, "points");
      for (std::size_t b = 0; b < blocks; ++b) {
        const long long dim = in.integer("a node block's dimension");
        in.integer("a node block's entity");
        const long long parametric = in.integer("a node block's parametric flag");
        const std::size_t n = in.count("a node block's nodes", limit, "points", 8);
        std::vector<long long> tags(n);
        for (auto& t : tags) t = in.integer("a node tag");
        for (std::size_t i = 0; i < n; ++i) {
          add_node(tags[i], point());
          if (parametric)
            for (long long k = 0; k < dim; ++k) in.number("a parametric coordinate");
        }
      }
    }
    in.expect("$EndNodes");
  }

  long long element_type() {
    const long long type = in.integer("an element type");
    if (nodes_of(type) < 0)
      in.fail(
          "element type {} ({}) is not read: heartcal takes linear tetrahedra and triangles "
          "(Mesh.ElementOrder = 1, no recombination)",
          type, type_name(type));
    return type;
  }

  void element(long long type, int tag) {
    const int nn = nodes_of(type);
    long long v[4] = {0, 0, 0, 0};
    for (int k = 0; k < nn; ++k) v[k] = in.integer("an element's node");
    if (type == 4) tets.push_back({v[0], v[1], v[2], v[3]}), tet_tags.push_back(tag);
    if (type == 2) tris.push_back({v[0], v[1], v[2]}), tri_tags.push_back(tag);
  }

  void elements() {
    const double limit = input_limits().cells;
    if (!v4) {
      const std::size_t n = in.count("the element count", limit, "cells", 8);
      for (std::size_t i = 0; i < n; ++i) {
        in.integer("an element tag");
        const long long type = element_type();
        const std::size_t nt = in.count("an element's tags", input_limits().cells, "cells", 2);
        int tag = 0;
        for (std::size_t k = 0; k < nt; ++k) {
          const long long t = in.integer("an element's tag");
          if (k == 0) tag = static_cast<int>(t);
        }
        element(type, tag);
      }
    } else {
      const std::size_t blocks = section_header("element", limit, "cells");
      for (std::size_t b = 0; b < blocks; ++b) {
        const long long dim = in.integer("an element block's dimension");
        const long long entity = in.integer("an element block's entity");
        const long long type = element_type();
        // A point element's line is its tag and one node: 4 characters at least.
        const std::size_t n = in.count("an element block's elements", limit, "cells", 4);
        if (dim < 0 || dim > 3) in.fail("an element block of dimension {}", dim);
        const auto p = physical[dim].find(entity);
        const int tag = p == physical[dim].end() ? 0 : p->second;
        for (std::size_t i = 0; i < n; ++i) {
          in.integer("an element tag");
          element(type, tag);
        }
      }
    }
    in.expect("$EndElements");
  }
};

}  // namespace

GmshMesh read_gmsh(const fs::path& path) {
  check_text_size(path);
  std::ifstream file = open_input(path, true);
  std::string text{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
  Words in(std::move(text), path);
  in.expect("$MeshFormat");
  const double version = in.number("the format version");
  const long long binary = in.integer("the file type");
  in.integer("the data size");
  if (binary != 0) in.fail("a binary .msh: write it in ASCII (gmsh -bin 0, the default)");
  if (!(version == 4.1 || (version >= 2 && version < 3)))
    in.fail("format {} is not read: write 4.1 or 2.2 (gmsh -format msh41 or msh22)", version);
  in.expect("$EndMeshFormat");
  Reader r{in, version > 3, {}, {}, {}, {}, {}, {}, {}};
  bool have_nodes = false, have_elements = false;
  while (!in.at_end()) {
    const std::string section(in.word("a section"));
    if (section == "$Entities" && r.v4) {
      r.entities();
    } else if (section == "$Nodes") {
      if (have_nodes) in.fail("a second $Nodes section");
      r.nodes();
      have_nodes = true;
    } else if (section == "$Elements") {
      if (have_elements) in.fail("a second $Elements section");
      r.elements();
      have_elements = true;
    } else if (section.size() > 1 && section[0] == '$') {
      in.skip_section(section);
    } else {
      in.fail("'{}' where a section ($Nodes, $Elements, ...) was expected", section);
    }
  }
  if (r.tets.empty()) fail_input("{}: no tetrahedra (mesh it in 3-D: gmsh -3)", path.string());

  // The nodes the tetrahedra use, in the file's order.
  const auto index_of = [&](long long tag, const char* what, std::size_t e) {
    const auto it = r.node_index.find(tag);
    if (it == r.node_index.end())
      fail_input("{}: {} {} uses node {}, which is not in $Nodes", path.string(), what, e + 1, tag);
    return it->second;
  };
  GmshMesh out;
  out.mesh.tets.resize(r.tets.size());
  std::vector<int> renumbered(r.coords.size(), -1);
  for (std::size_t c = 0; c < r.tets.size(); ++c)
    for (int k = 0; k < 4; ++k) {
      out.mesh.tets[c][k] = index_of(r.tets[c][k], "tetrahedron", c);
      renumbered[out.mesh.tets[c][k]] = 0;
    }
  int used = 0;
  for (int& k : renumbered)
    if (k == 0) k = used++;
  out.mesh.points.resize(3, used);
  for (std::size_t i = 0; i < r.coords.size(); ++i)
    if (renumbered[i] >= 0) out.mesh.points.col(renumbered[i]) = r.coords[i];
  for (auto& t : out.mesh.tets)
    for (int& v : t) v = renumbered[v];
  require_positive_tets(out.mesh, path.string(), "nodes in Gmsh's order (as it writes them)");
  out.mesh.cell_data["region"] = {1, true,
                                  std::vector<double>(r.tet_tags.begin(), r.tet_tags.end())};
  for (std::size_t f = 0; f < r.tris.size(); ++f) {
    Triangle t;
    for (int k = 0; k < 3; ++k) {
      t[k] = renumbered[index_of(r.tris[f][k], "triangle", f)];
      if (t[k] < 0)
        fail_input("{}: triangle {} has node {}, which no tetrahedron uses", path.string(), f + 1,
                   r.tris[f][k]);
    }
    out.triangles.push_back(t);
    out.triangle_tags.push_back(r.tri_tags[f]);
  }
  return out;
}

}  // namespace heart::io
