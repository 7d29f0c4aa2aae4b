#include "trussplan/io/text_format.hpp"

namespace trussplan::io {
namespace {

std::size_t columns_of(std::string_view text) {
  std::size_t columns = 0;
  for (unsigned char c : text)
    columns += (c & 0xC0) != 0x80 ? 1 : 0;  // UTF-8 continuation bytes take no column
  return columns;
}

void wrap_line(std::string_view line, std::size_t columns, std::string& out) {
  std::string current;
  bool line_started = false;  // a word is on `current` (an indent alone is not)
  std::size_t start = 0;
  while (start <= line.size()) {
    const std::size_t space = line.find(' ', start);
    const std::size_t end = space == std::string_view::npos ? line.size() : space;
    const std::string_view word = line.substr(start, end - start);
    if (line_started && columns_of(current) + 1 + columns_of(word) > columns) {
      out += current + "\n";
      current = "  ";
      line_started = false;
    }
    if (line_started) current += ' ';
    current += word;
    line_started = true;
    start = end + 1;
  }
  out += current;
}

}  // namespace

std::string wrap_long_lines(std::string_view text, std::size_t columns) {
  std::string out;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t newline = text.find('\n', start);
    const std::size_t end = newline == std::string_view::npos ? text.size() : newline;
    const std::string_view line = text.substr(start, end - start);
    if (columns_of(line) <= columns) {
      out += line;
    } else {
      wrap_line(line, columns, out);
    }
    if (newline != std::string_view::npos) out += '\n';
    start = end + 1;
  }
  return out;
}

}  // namespace trussplan::io
