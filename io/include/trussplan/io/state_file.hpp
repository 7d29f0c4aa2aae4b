// State files (docs/state-format.md): a partial structure, as the pieces installed in it, for
// `trussplan resume`.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "trussplan/core/structure.hpp"

namespace trussplan::io {

inline constexpr std::string_view kStateFormatName = "trussplan-state";
inline constexpr int kStateFormatVersion = 1;

/// The pieces a state file lists, in its order, checked against `structure`: every label names a
/// piece of it, none twice. Throws InputError naming the file, the item ("installed[2]") and the
/// problem. Whether the pieces form a state is the planner's question.
std::vector<PieceId> read_state_file(const std::filesystem::path& file, const Structure& structure);
std::vector<PieceId> read_state_string(std::string_view text, const std::string& source,
                                       const Structure& structure);
/// A state file's text for `pieces`.
std::string state_file_text(const Structure& structure, const std::vector<PieceId>& pieces);

}  // namespace trussplan::io
