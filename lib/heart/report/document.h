#pragma once
// A report as a list of blocks (headings, paragraphs, tables, figures), written once as
// Markdown (figures linked beside it) and once as a self-contained HTML page (figures embedded
// as base64 PNG), so that both say the same thing.
#include <filesystem>
#include <string>
#include <vector>

namespace heart::report {

class Document {
 public:
  void heading(int level, std::string text);
  void paragraph(std::string text);
  // header: the column names; rows of cells (already formatted).
  void table(std::vector<std::string> header, std::vector<std::vector<std::string>> rows);
  // A PNG at `png`, linked relative to the Markdown file's folder; `read_from` is where its
  // bytes are now (a temporary before the outputs are committed; empty: png itself).
  void figure(std::filesystem::path png, std::string caption, std::filesystem::path read_from = {});

  // relative_to: the folder the Markdown file is in (figures are linked relative to it).
  std::string markdown(const std::filesystem::path& relative_to) const;
  // title: the page's <title>; figures read and embedded.
  std::string html(const std::string& title) const;

 private:
  enum class Kind { heading, paragraph, table, figure };
  struct Block {
    Kind kind;
    int level = 0;
    std::string text;
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
    std::filesystem::path png, read_from;
  };
  std::vector<Block> blocks_;
};

// Base64 of a file's bytes (RuntimeError if it cannot be read).
std::string base64_file(const std::filesystem::path& path);

}  // namespace heart::report
