// Naming a piece on the command line: "CELL:PIECE", e.g. "1,1:P8", "0,0:T" or "2,0:Tv".
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "trussplan/core/structure.hpp"

namespace trussplan::apps {

/// Whether `text` is exactly a decimal integer (an empty text is not), stored in `value`.
bool parse_int(std::string_view text, int& value);

/// The piece `spec` names in `structure`; throws UsageError naming `option` and what the cell
/// holds when there is no such piece.
PieceId parse_piece_spec(const Structure& structure, const std::string& option,
                         const std::string& spec);

/// The pieces `specs` name, in their order; UsageError for a piece given twice.
std::vector<PieceId> parse_piece_specs(const Structure& structure, const std::string& option,
                                       const std::vector<std::string>& specs);

}  // namespace trussplan::apps
