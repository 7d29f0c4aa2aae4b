// Fuzz target: the cost-expression parser (parse_cost_expression, the --cost option and a plan
// file's "cost"). Any text must either be refused with a CostExpressionError whose position lies
// within the text (or just after it), or give non-negative finite weights, at least one of them
// positive, that the expression it records parses back to. Anything else is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "trussplan/costs/cost_expression.hpp"

namespace {

[[noreturn]] void broken(const char* what) {
  std::fputs(what, stderr);
  std::fputc('\n', stderr);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  trussplan::CostWeights weights;
  try {
    weights = trussplan::parse_cost_expression(text);
  } catch (const trussplan::CostExpressionError& e) {
    if (e.position() < 1 || e.position() > text.size() + 1) broken("error position out of range");
    return 0;
  }
  bool positive = false;
  for (double w : weights.weights) {
    if (!std::isfinite(w) || w < 0.0) broken("a weight is negative or not finite");
    positive = positive || w > 0.0;
  }
  if (!positive) broken("every weight is zero");
  const trussplan::CostWeights again = trussplan::parse_cost_expression(weights.expression);
  if (again.weights != weights.weights) broken("the recorded expression parses differently");
  trussplan::CostVector values{};
  values.fill(1.0);
  if (!std::isfinite(weights.combine(values))) broken("the weighted sum of ones is not finite");
  return 0;
}
