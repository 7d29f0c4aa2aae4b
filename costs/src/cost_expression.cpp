#include "trussplan/costs/cost_expression.hpp"

#include <charconv>
#include <cmath>
#include <string>

namespace trussplan {
namespace {

std::string term_list() {
  std::string list;
  for (const CostTerm term : kAllCostTerms) {
    if (!list.empty()) list += ", ";
    list += to_string(term);
  }
  return list;
}

std::string message(std::string_view text, std::size_t position, const std::string& problem) {
  std::string out = "cost expression \"" + std::string(text) + "\": at " +
                    std::to_string(position) + ": " + problem;
  // The text comes from the command line; keep the message on one line whatever it holds.
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  }
  return out;
}

bool is_name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool is_number_start(char c) {
  return (c >= '0' && c <= '9') || c == '.';
}
bool is_space(char c) {
  return c == ' ' || c == '\t';
}

/// A recursive-descent reader over the grammar in the header; positions are 0-based internally.
class ExpressionParser {
 public:
  explicit ExpressionParser(std::string_view text) : text_(text) {}

  CostWeights parse() {
    CostWeights result;
    skip_spaces();
    if (at_end()) fail(pos_, "expected a term (terms: " + term_list() + ")");
    parse_term(result.weights);
    skip_spaces();
    while (!at_end()) {
      if (text_[pos_] != '+') {
        fail(pos_, text_[pos_] == '-' ? "unexpected '-': weights cannot be negative, join terms "
                                        "with '+'"
                                      : "unexpected '" + std::string(1, text_[pos_]) +
                                            "', expected '+' or the end");
      }
      ++pos_;
      skip_spaces();
      if (at_end()) fail(pos_, "expected a term after '+'");
      parse_term(result.weights);
      skip_spaces();
    }
    bool any_positive = false;
    for (const double w : result.weights) {
      any_positive = any_positive || w > 0.0;
    }
    if (!any_positive) fail(0, "every weight is zero: the cost would make every plan optimal");
    const std::size_t first = text_.find_first_not_of(" \t");
    const std::size_t last = text_.find_last_not_of(" \t");
    result.expression = std::string(text_.substr(first, last - first + 1));
    return result;
  }

 private:
  void parse_term(CostVector& weights) {
    double weight = 1.0;
    if (text_[pos_] == '-') fail(pos_, "weights cannot be negative");
    if (is_number_start(text_[pos_])) {
      weight = parse_number();
      skip_spaces();
      if (at_end() || text_[pos_] != '*') {
        fail(pos_, "expected '*' between the weight and the term's name");
      }
      ++pos_;
      skip_spaces();
      if (!at_end() && text_[pos_] == '-') fail(pos_, "weights cannot be negative");
    }
    const std::size_t start = pos_;
    while (!at_end() && is_name_char(text_[pos_])) {
      ++pos_;
    }
    const std::string_view name = text_.substr(start, pos_ - start);
    if (name.empty()) {
      fail(start, at_end() ? "expected a term's name (terms: " + term_list() + ")"
                           : "unexpected '" + std::string(1, text_[start]) +
                                 "', expected a term's name (terms: " + term_list() + ")");
    }
    const std::optional<CostTerm> term = cost_term_from_string(name);
    if (!term) {
      fail(start, "unknown term \"" + std::string(name) + "\" (terms: " + term_list() + ")");
    }
    // A term named twice is summed: that is what the sum means.
    weights[index_of(*term)] += weight;
  }

  double parse_number() {
    const std::size_t start = pos_;
    while (!at_end() && (is_number_start(text_[pos_]) || text_[pos_] == 'e' || text_[pos_] == 'E' ||
                         ((text_[pos_] == '+' || text_[pos_] == '-') && pos_ > start &&
                          (text_[pos_ - 1] == 'e' || text_[pos_ - 1] == 'E')))) {
      ++pos_;
    }
    const std::string_view digits = text_.substr(start, pos_ - start);
    double value = 0.0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value,
                                              std::chars_format::general);
    if (error == std::errc::result_out_of_range) {
      fail(start, "weight " + std::string(digits) + " is not a finite number");
    }
    if (error != std::errc() || end != digits.data() + digits.size()) {
      fail(start, "\"" + std::string(digits) + "\" is not a number");
    }
    if (!std::isfinite(value)) fail(start, "weight " + std::string(digits) + " is not finite");
    return value;
  }

  void skip_spaces() {
    while (!at_end() && is_space(text_[pos_])) {
      ++pos_;
    }
  }
  bool at_end() const { return pos_ >= text_.size(); }
  [[noreturn]] void fail(std::size_t position, const std::string& problem) const {
    throw CostExpressionError(text_, position + 1, problem);
  }

  std::string_view text_;
  std::size_t pos_ = 0;
};

}  // namespace

CostExpressionError::CostExpressionError(std::string_view text, std::size_t position,
                                         const std::string& problem)
    : std::runtime_error(message(text, position, problem)),
      position_(position),
      problem_(problem) {}

double CostWeights::combine(const CostVector& values) const {
  double total = 0.0;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (weights[k] != 0.0) total += weights[k] * values[k];
  }
  return total;
}

CostWeights parse_cost_expression(std::string_view text) {
  return ExpressionParser(text).parse();
}

CostWeights single_term_weights(CostTerm term) {
  CostWeights weights;
  weights.weights[index_of(term)] = 1.0;
  weights.expression = to_string(term);
  return weights;
}

}  // namespace trussplan
