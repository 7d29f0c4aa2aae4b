// A text drawing of a structure on the rectangular grid (docs/model.md section 1): one row per
// line i (top to bottom), one column per column j (left to right), both labelled, each unit drawn at its
// cell by type and orientation. Cells without a unit are blank.
#pragma once

#include <functional>
#include <string>
#include <string_view>

#include "trussplan/core/structure.hpp"

namespace trussplan::io {

/// The drawing's symbol for a unit: "^" tetrahedron-up, "v" tetrahedron-down, "O" octahedron,
/// "P8" peripheral pentahedron with apex hour 8.
std::string unit_symbol(const Unit& unit);

/// One line explaining the symbols of unit_symbol.
inline constexpr std::string_view kGridLegend =
    "^ tetrahedron-up, v tetrahedron-down, O octahedron, Pm pentahedron with apex hour m";

struct GridDrawingOptions {
  /// The text drawn for each unit, in place of unit_symbol; callers use it to mark units
  /// (installed, highlighted, numbered by task, ...). Columns widen to fit the longest text.
  std::function<std::string(UnitId, const Unit&)> unit_text;
};

/// The drawing, one line per grid line i from the smallest to the largest line holding a unit,
/// headed by a line of column labels; every line ends with '\n'.
std::string draw_grid(const Structure& structure, const GridDrawingOptions& options = {});

}  // namespace trussplan::io
