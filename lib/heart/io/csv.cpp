#include "heart/io/csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "heart/core/error.h"
#include "heart/io/files.h"
#include "heart/io/input_limits.h"

namespace heart::io {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    auto b = cell.find_first_not_of(" \t\r");
    auto e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

bool Table::has(const std::string& name) const {
  for (const auto& n : names_)
    if (n == name) return true;
  return false;
}

std::size_t Table::index(const std::string& name) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return i;
  fail_input("{}: no column '{}' (columns are: {})", source_, name, fmt::join(names_, ","));
}

const std::vector<std::string>& Table::text(const std::string& name) const {
  return cells_[index(name)];
}

std::vector<double> Table::numbers(const std::string& name) const {
  return parse_numbers(name, false);
}

std::vector<double> Table::numbers_or_nan(const std::string& name) const {
  return parse_numbers(name, true);
}

std::vector<double> Table::parse_numbers(const std::string& name, bool empty_is_nan) const {
  const auto& col = cells_[index(name)];
  std::vector<double> out(col.size());
  for (std::size_t r = 0; r < col.size(); ++r) {
    const std::string& s = col[r];
    if (empty_is_nan && s.empty()) {
      out[r] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    double v = 0;
    auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v)) {
      const int line = r < line_numbers_.size() ? line_numbers_[r] : static_cast<int>(r) + 2;
      fail_input("{}:{}: column '{}': '{}' is not a finite number", source_, line, name, s);
    }
    out[r] = v;
  }
  return out;
}

void Table::add(const std::string& name, const std::vector<double>& values, int digits) {
  std::vector<std::string> cells;
  cells.reserve(values.size());
  for (double v : values) cells.push_back(format_number(v, digits));
  add_text(name, std::move(cells));
}

void Table::add_text(const std::string& name, std::vector<std::string> values) {
  if (!names_.empty() && values.size() != rows())
    fail_runtime("column '{}' has {} rows, the table {}", name, values.size(), rows());
  names_.push_back(name);
  cells_.push_back(std::move(values));
}

void Table::set_columns(std::vector<std::string> names) {
  names_ = std::move(names);
  cells_.assign(names_.size(), {});
}

void Table::add_row(const std::vector<std::string>& cells) {
  if (cells.size() != names_.size())
    fail_runtime("row of {} cells for a table of {} columns", cells.size(), names_.size());
  for (std::size_t i = 0; i < cells.size(); ++i) cells_[i].push_back(cells[i]);
}

Table quantity_table(const std::vector<std::pair<std::string, double>>& rows, int digits) {
  Table t;
  std::vector<std::string> names, values;
  for (const auto& [n, v] : rows) names.push_back(n), values.push_back(format_number(v, digits));
  t.add_text("quantity", names);
  t.add_text("value", values);
  return t;
}

std::string format_number(double v, int digits) {
  return fmt::format("{:.{}g}", v, digits);
}

Table read_csv(const std::filesystem::path& path) {
  std::ifstream in = open_input(path);
  check_text_size(path);
  Table table(path.string());
  std::string line;
  int lineno = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
    // Counted before the cells are made: a row of ten million commas is refused unsplit.
    const auto n_cells = static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
    if (!header)
      check_count(path, "the header's column count", static_cast<double>(n_cells),
                  input_limits().columns, "columns");
    else if (n_cells != table.columns().size())
      fail_input("{}:{}: {} cells, expected {} as in the header", path.string(), lineno, n_cells,
                 table.columns().size());
    auto cells = split(line);
    if (!header) {
      for (const auto& c : cells)
        if (c.empty()) fail_input("{}:{}: empty column name in the header", path.string(), lineno);
      table.set_columns(cells);
      header = true;
      continue;
    }
    if (cells.size() != table.columns().size())
      fail_input("{}:{}: {} cells, expected {} as in the header", path.string(), lineno,
                 cells.size(), table.columns().size());
    table.add_row(cells);
    table.line_numbers_.push_back(lineno);
  }
  if (!header) fail_input("{}: empty file, expected a CSV header", path.string());
  return table;
}

void write_csv(const std::filesystem::path& path, const Table& table) {
  std::ofstream out = open_output(path);
  out << fmt::format("{}\n", fmt::join(table.columns(), ","));
  for (std::size_t r = 0; r < table.rows(); ++r) {
    for (std::size_t c = 0; c < table.columns().size(); ++c)
      out << (c ? "," : "") << table.text(table.columns()[c])[r];
    out << '\n';
  }
  close_output(out, path);
}

}  // namespace heart::io
