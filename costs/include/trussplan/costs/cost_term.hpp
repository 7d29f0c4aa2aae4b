// The five cost terms of docs/model.md section 7 and the vector that holds one value of each.
//
// Every engine (DP, A*, greedy, the plan checker, plan output) names terms through this one enum,
// so that a term spelt in a cost expression, printed in a plan and summed by a search is always the
// same quantity in the same unit.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace trussplan {

enum class CostTerm : std::uint8_t { Rotation, Translation, Time, Energy, Stability };
inline constexpr int kCostTermCount = 5;

/// All terms in enum order, for loops over a CostVector.
inline constexpr std::array<CostTerm, kCostTermCount> kAllCostTerms = {
    CostTerm::Rotation, CostTerm::Translation, CostTerm::Time, CostTerm::Energy,
    CostTerm::Stability};

/// "rotation", "translation", "time", "energy", "stability": the names cost expressions use.
const char* to_string(CostTerm term);
/// The unit each term is measured in: "deg", "m", "s", "J", "m".
const char* unit_of(CostTerm term);
/// The term named exactly (lower case) `name`; empty when there is none.
std::optional<CostTerm> cost_term_from_string(std::string_view name);

/// One value per term, indexed by static_cast<int>(CostTerm); see index_of.
using CostVector = std::array<double, kCostTermCount>;

constexpr std::size_t index_of(CostTerm term) {
  return static_cast<std::size_t>(term);
}

}  // namespace trussplan
