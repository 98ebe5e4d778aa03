#include "heart/report/document.h"

#include <vtkBase64Utilities.h>

#include <fstream>
#include <iterator>
#include <sstream>

#include "heart/core/error.h"

namespace heart::report {
namespace {

std::string escape_html(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Markdown table cells may not hold '|'.
std::string cell_md(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

void Document::heading(int level, std::string text) {
  blocks_.push_back({Kind::heading, level, std::move(text), {}, {}, {}, {}});
}
void Document::paragraph(std::string text) {
  blocks_.push_back({Kind::paragraph, 0, std::move(text), {}, {}, {}, {}});
}
void Document::table(std::vector<std::string> header, std::vector<std::vector<std::string>> rows) {
  blocks_.push_back({Kind::table, 0, {}, std::move(header), std::move(rows), {}, {}});
}
void Document::figure(std::filesystem::path png, std::string caption,
                      std::filesystem::path read_from) {
  if (read_from.empty()) read_from = png;
  blocks_.push_back(
      {Kind::figure, 0, std::move(caption), {}, {}, std::move(png), std::move(read_from)});
}

std::string Document::markdown(const std::filesystem::path& relative_to) const {
  std::ostringstream out;
  for (const Block& b : blocks_) {
    switch (b.kind) {
      case Kind::heading:
        out << std::string(b.level, '#') << ' ' << b.text << "\n\n";
        break;
      case Kind::paragraph:
        out << b.text << "\n\n";
        break;
      case Kind::table: {
        out << '|';
        for (const auto& h : b.header) out << ' ' << cell_md(h) << " |";
        out << "\n|";
        for (std::size_t i = 0; i < b.header.size(); ++i) out << "---|";
        out << '\n';
        for (const auto& r : b.rows) {
          out << '|';
          for (const auto& c : r) out << ' ' << cell_md(c) << " |";
          out << '\n';
        }
        out << '\n';
        break;
      }
      case Kind::figure:
        out << "![" << b.text << "](" << std::filesystem::relative(b.png, relative_to).string()
            << ")\n\n*" << b.text << "*\n\n";
        break;
    }
  }
  return out.str();
}

std::string Document::html(const std::string& title) const {
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>"
      << escape_html(title)
      << "</title>\n<style>body{font-family:sans-serif;max-width:72em;margin:2em auto;"
         "line-height:1.4}table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid "
         "#bbb;padding:.2em .6em;text-align:right}th{background:#eee}td:first-child{text-align:"
         "left}img{max-width:100%}figcaption{font-style:italic}</style></head><body>\n";
  for (const Block& b : blocks_) {
    switch (b.kind) {
      case Kind::heading:
        out << "<h" << b.level << '>' << escape_html(b.text) << "</h" << b.level << ">\n";
        break;
      case Kind::paragraph:
        out << "<p>" << escape_html(b.text) << "</p>\n";
        break;
      case Kind::table: {
        out << "<table><tr>";
        for (const auto& h : b.header) out << "<th>" << escape_html(h) << "</th>";
        out << "</tr>\n";
        for (const auto& r : b.rows) {
          out << "<tr>";
          for (const auto& c : r) out << "<td>" << escape_html(c) << "</td>";
          out << "</tr>\n";
        }
        out << "</table>\n";
        break;
      }
      case Kind::figure:
        out << "<figure><img alt=\"" << escape_html(b.text) << "\" src=\"data:image/png;base64,"
            << base64_file(b.read_from) << "\"><figcaption>" << escape_html(b.text)
            << "</figcaption></figure>\n";
        break;
    }
  }
  out << "</body></html>\n";
  return out.str();
}

std::string base64_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail_runtime("{}: cannot read the figure", path.string());
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string out(bytes.size() / 3 * 4 + 8, '\0');
  const unsigned long n =
      vtkBase64Utilities::Encode(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(),
                                 reinterpret_cast<unsigned char*>(out.data()));
  out.resize(n);
  return out;
}

}  // namespace heart::report
