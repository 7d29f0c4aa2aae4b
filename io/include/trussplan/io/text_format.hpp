// Numbers, counts and lines as every command prints them for people (plan files keep full
// precision): six significant digits, grammatical counts, 80 columns.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

namespace trussplan::io {

/// Below this a printed cost or coordinate is the rounding noise of a sum or a rotation (5e-16 m
/// for a zero translation), never a real value: the smallest real ones, stability deflections,
/// are some 1e-6 m.
inline constexpr double kPrintedNoise = 1e-12;

/// Six significant digits ("240", "9.4641", "6.15387e-05"), noise as the zero it is, and
/// "+infinity" for an infinite value (a mechanism's stability, no plan's upper bound).
inline std::string format_quantity(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "+infinity" : "-infinity";
  if (std::abs(x) < kPrintedNoise) x = 0.0;
  return fmt::format("{:.6g}", x);
}

/// "1 task", "37 tasks"; `plural` for nouns that do not take an s ("analyses").
inline std::string counted(std::uint64_t n, std::string_view noun, std::string_view plural = {}) {
  if (n == 1) return fmt::format("1 {}", noun);
  if (plural.empty()) return fmt::format("{} {}s", n, noun);
  return fmt::format("{} {}", n, plural);
}

/// The line that names a step whose state is a mechanism: the plan stays valid, but the step's
/// stability, and any objective that weighs stability, is +infinity (docs/model.md section 7).
inline std::string mechanism_note(std::uint64_t step) {
  return fmt::format(
      "step {} leaves a mechanism: the struts on the turntable cannot hold their own weight "
      "(stability +infinity)\n",
      step);
}

/// The width every command's text keeps to: a terminal's default.
inline constexpr std::size_t kTextColumns = 80;

/// `text` with each line longer than `columns` broken at spaces, the rest of it indented by two
/// spaces. Columns, not bytes: a UTF-8 character ("°") is one column.
std::string wrap_long_lines(std::string_view text, std::size_t columns = kTextColumns);

}  // namespace trussplan::io
