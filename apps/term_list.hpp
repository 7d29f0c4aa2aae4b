// Lists of cost terms on the command line: "rotation,translation", "all".
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "subcommands.hpp"
#include "trussplan/costs/cost_term.hpp"

namespace trussplan::apps {

/// "rotation,time" -> {Rotation, Time}; "all" -> the five terms. Throws UsageError naming
/// `option` for an unknown, repeated or missing name.
inline std::vector<CostTerm> parse_term_list(const std::string& option, const std::string& text) {
  if (text == "all") return {kAllCostTerms.begin(), kAllCostTerms.end()};
  std::vector<CostTerm> terms;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string name = text.substr(at, comma - at);
    const std::optional<CostTerm> term = cost_term_from_string(name);
    if (!term) {
      throw UsageError(option + " " + text + ": \"" + name +
                       "\" is not a cost term (rotation, translation, time, energy, stability)");
    }
    if (std::find(terms.begin(), terms.end(), *term) != terms.end()) {
      throw UsageError(option + " " + text + ": \"" + name + "\" is listed twice");
    }
    terms.push_back(*term);
    at = comma + 1;
  }
  return terms;
}

}  // namespace trussplan::apps
