#include "trussplan/io/grid_drawing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <vector>

namespace trussplan::io {

std::string unit_symbol(const Unit& unit) {
  switch (unit.kind) {
    case UnitKind::TetrahedronUp:
      return "^";
    case UnitKind::TetrahedronDown:
      return "v";
    case UnitKind::Octahedron:
      return "O";
    case UnitKind::Pentahedron:
      return "P" + to_string(unit.apex);
  }
  return "?";
}

std::string draw_grid(const Structure& s, const GridDrawingOptions& options) {
  if (s.units().empty()) return "";
  std::map<Cell, std::string> text_at;
  int min_i = s.units().front().cell.i;
  int max_i = min_i;
  int min_j = s.units().front().cell.j;
  int max_j = min_j;
  for (std::size_t k = 0; k < s.units().size(); ++k) {
    const Unit& u = s.units()[k];
    text_at[u.cell] =
        options.unit_text ? options.unit_text(static_cast<UnitId>(k), u) : unit_symbol(u);
    min_i = std::min(min_i, u.cell.i);
    max_i = std::max(max_i, u.cell.i);
    min_j = std::min(min_j, u.cell.j);
    max_j = std::max(max_j, u.cell.j);
  }
  // Every column gets the same width, so that cells of one column j line up across rows.
  std::size_t cell_width = std::max(std::to_string(min_j).size(), std::to_string(max_j).size());
  for (const auto& [cell, text] : text_at) {
    cell_width = std::max(cell_width, text.size());
  }
  const std::size_t label_width =
      std::max({std::size_t{3}, std::to_string(min_i).size(), std::to_string(max_i).size()});

  std::string out = fmt::format("{:>{}}", "i\\j", label_width);
  for (int j = min_j; j <= max_j; ++j) {
    out += fmt::format(" {:>{}}", j, cell_width);
  }
  out += '\n';
  for (int i = min_i; i <= max_i; ++i) {
    std::string line = fmt::format("{:>{}}", i, label_width);
    for (int j = min_j; j <= max_j; ++j) {
      const auto it = text_at.find({i, j});
      line += fmt::format(" {:>{}}", it == text_at.end() ? "" : it->second, cell_width);
    }
    line.erase(line.find_last_not_of(' ') + 1);
    out += line + '\n';
  }
  return out;
}

}  // namespace trussplan::io
