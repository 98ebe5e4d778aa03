#pragma once
// CSV tables with a header row; units live in the column names (t_s, V_LV_mL, q_LV_mL_s).
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace heart::io {

class Table {
 public:
  Table() = default;
  explicit Table(std::string source) : source_(std::move(source)) {}

  const std::string& source() const { return source_; }
  const std::vector<std::string>& columns() const { return names_; }
  std::size_t rows() const { return names_.empty() ? 0 : cells_.front().size(); }
  bool has(const std::string& name) const;

  // The column as numbers; InputError naming the file, column and line when it is missing or
  // a cell is not a number.
  std::vector<double> numbers(const std::string& name) const;
  // The same, with NaN for empty cells (a failed run's observations).
  std::vector<double> numbers_or_nan(const std::string& name) const;
  const std::vector<std::string>& text(const std::string& name) const;

  // Appending columns: all columns must end up with the same length.
  void add(const std::string& name, const std::vector<double>& values, int digits = 10);
  void add_text(const std::string& name, std::vector<std::string> values);

  // Appending rows (for tables built row by row): one cell per column, in column order.
  void set_columns(std::vector<std::string> names);
  void add_row(const std::vector<std::string>& cells);

  friend Table read_csv(const std::filesystem::path& path);

 private:
  std::size_t index(const std::string& name) const;
  std::vector<double> parse_numbers(const std::string& name, bool empty_is_nan) const;

  std::string source_;
  std::vector<std::string> names_;
  std::vector<std::vector<std::string>> cells_;  // column-major
  std::vector<int> line_numbers_;                // file line of each row, for messages
};

// A two-column report, quantity,value (units in the quantity names), one row per pair.
Table quantity_table(const std::vector<std::pair<std::string, double>>& rows, int digits = 8);

Table read_csv(const std::filesystem::path& path);
void write_csv(const std::filesystem::path& path, const Table& table);

std::string format_number(double v, int digits = 10);

}  // namespace heart::io
