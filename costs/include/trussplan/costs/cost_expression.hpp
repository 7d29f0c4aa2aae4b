// Weighted sums of cost terms, as a user writes them on the command line: `--cost rotation`,
// `--cost "1*rotation+0.5*time"`, `--cost "2 * energy + stability"`.
//
// Grammar (spaces allowed between any two tokens):
//   expression := term ('+' term)*
//   term       := [weight '*'] name        name: rotation | translation | time | energy | stability
//   weight     := a finite, non-negative decimal number ("2", "0.5", ".5", "1e-3")
// A name listed more than once is summed: "rotation + 2*rotation" weighs rotation 3. That is what
// the sum means arithmetically, and refusing it would only make generated expressions harder to
// write. At least one weight must be positive: an all-zero cost would make every plan optimal.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

#include "trussplan/costs/cost_term.hpp"

namespace trussplan {

/// An expression that cannot be read: what() is the single line
/// `cost expression "TEXT": at N: PROBLEM`, N the 1-based character position of the problem.
class CostExpressionError : public std::runtime_error {
 public:
  CostExpressionError(std::string_view text, std::size_t position, const std::string& problem);
  /// 1-based character position in the expression.
  std::size_t position() const { return position_; }
  const std::string& problem() const { return problem_; }

 private:
  std::size_t position_;
  std::string problem_;
};

struct CostWeights {
  CostVector weights{};
  /// The expression as the user wrote it, surrounding spaces removed (for plan output).
  std::string expression;

  /// True when the term's weight is positive: a search need not compute the others.
  bool uses(CostTerm term) const { return weights[index_of(term)] > 0.0; }
  /// The weighted sum. Terms of weight zero are skipped, not multiplied, so that an infinite
  /// value of an unused term (a mechanism's stability) leaves the cost finite rather than NaN.
  double combine(const CostVector& values) const;
};

/// Parses `text` by the grammar above; throws CostExpressionError.
CostWeights parse_cost_expression(std::string_view text);

/// The weights of one term alone, weight 1 (expression = the term's name).
CostWeights single_term_weights(CostTerm term);

}  // namespace trussplan
