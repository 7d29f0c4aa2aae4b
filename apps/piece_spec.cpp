#include "piece_spec.hpp"

#include <algorithm>
#include <charconv>

#include "usage_error.hpp"

namespace trussplan::apps {
namespace {

std::string what_cell_holds(const Structure& s, Cell c) {
  const UnitId u = s.unit_at(c);
  if (u == kNone) return "cell " + to_string(c) + " holds no unit";
  const Unit& unit = s.unit(u);
  if (unit.kind == UnitKind::Octahedron) {
    return "cell " + to_string(c) + " holds an octahedron: its pieces are P2 to P12";
  }
  return "cell " + to_string(c) + " holds " + unit_label(unit);
}

}  // namespace

bool parse_int(std::string_view text, int& value) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size();
}

PieceId parse_piece_spec(const Structure& s, const std::string& option, const std::string& spec) {
  const std::string where = option + " " + spec;
  std::string_view text = spec;
  if (!text.empty() && text.front() == '(') text.remove_prefix(1);
  const auto comma = text.find(',');
  const auto colon = text.find(':');
  if (comma == std::string_view::npos || colon == std::string_view::npos || colon < comma) {
    throw UsageError(where + ": expected CELL:PIECE, such as 1,1:P8 or 0,0:T");
  }
  std::string_view j_text = text.substr(comma + 1, colon - comma - 1);
  if (!j_text.empty() && j_text.back() == ')') j_text.remove_suffix(1);
  Cell c;
  if (!parse_int(text.substr(0, comma), c.i) || !parse_int(j_text, c.j)) {
    throw UsageError(where + ": the cell must be two integers i,j");
  }
  const std::string_view kind = text.substr(colon + 1);
  // draw --choose takes CELL:PIECE@HOUR; here an approach hour has no meaning.
  if (kind.find('@') != std::string_view::npos) {
    throw UsageError(where + ": \"" + std::string(kind.substr(kind.find('@'))) +
                     "\" is an approach hour, which " + option + " does not take: give CELL:PIECE");
  }
  const UnitId u = s.unit_at(c);
  if (u == kNone) throw UsageError(where + ": no such piece (" + what_cell_holds(s, c) + ")");
  const Unit& unit = s.unit(u);
  if (kind == "T" || kind == "T^" || kind == "Tv") {
    const bool matches = unit.is_tetrahedron() &&
                         (kind == "T" || (kind == "T^") == (unit.kind == UnitKind::TetrahedronUp));
    if (!matches) throw UsageError(where + ": no such piece (" + what_cell_holds(s, c) + ")");
    return s.piece_of(u);
  }
  int hour = 0;
  if (kind.size() >= 2 && kind.front() == 'P' && parse_int(kind.substr(1), hour) &&
      Hour::is_clock_value(hour) && unit.is_octahedral()) {
    const PieceId p = s.piece_of(u, Hour::from_clock(hour));
    if (p != kNone) return p;
  }
  throw UsageError(where + ": no such piece (" + what_cell_holds(s, c) + ")");
}

std::vector<PieceId> parse_piece_specs(const Structure& structure, const std::string& option,
                                       const std::vector<std::string>& specs) {
  std::vector<PieceId> pieces;
  for (const std::string& spec : specs) {
    const PieceId p = parse_piece_spec(structure, option, spec);
    if (std::find(pieces.begin(), pieces.end(), p) != pieces.end())
      throw UsageError(option + " " + spec + ": given twice");
    pieces.push_back(p);
  }
  return pieces;
}

}  // namespace trussplan::apps
