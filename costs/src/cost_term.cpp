#include "trussplan/costs/cost_term.hpp"

namespace trussplan {

const char* to_string(CostTerm term) {
  switch (term) {
    case CostTerm::Rotation:
      return "rotation";
    case CostTerm::Translation:
      return "translation";
    case CostTerm::Time:
      return "time";
    case CostTerm::Energy:
      return "energy";
    case CostTerm::Stability:
      return "stability";
  }
  return "?";
}

const char* unit_of(CostTerm term) {
  switch (term) {
    case CostTerm::Rotation:
      return "deg";
    case CostTerm::Translation:
      return "m";
    case CostTerm::Time:
      return "s";
    case CostTerm::Energy:
      return "J";
    case CostTerm::Stability:
      return "m";
  }
  return "?";
}

std::optional<CostTerm> cost_term_from_string(std::string_view name) {
  for (const CostTerm term : kAllCostTerms) {
    if (name == to_string(term)) return term;
  }
  return std::nullopt;
}

}  // namespace trussplan
