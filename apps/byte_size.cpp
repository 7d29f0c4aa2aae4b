#include "byte_size.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <exception>

#include "usage_error.hpp"

namespace trussplan::apps {

std::size_t parse_byte_size(const std::string& option, const std::string& text) {
  const std::string expected = option + " " + text + ": ";
  std::size_t pos = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &pos);
  } catch (const std::exception&) {
    pos = 0;
  }
  if (pos == 0 || !std::isfinite(value)) {
    throw UsageError(expected + "not a size: expected a number with K, M, G or T, such as 512M");
  }
  // K, M, G, T with or without B or iB, any case: all binary (M = MB = MiB = 2^20 bytes), as
  // memory is sold and counted.
  std::string suffix = text.substr(pos);
  for (char& c : suffix)
    c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (suffix.ends_with("IB")) {
    suffix.resize(suffix.size() - 2);
  } else if (suffix.size() == 2 && suffix.back() == 'B') {
    suffix.pop_back();
  }
  double scale = 1.0;
  if (suffix == "K")
    scale = 0x1p10;
  else if (suffix == "M")
    scale = 0x1p20;
  else if (suffix == "G")
    scale = 0x1p30;
  else if (suffix == "T")
    scale = 0x1p40;
  else if (!suffix.empty() && suffix != "B")
    throw UsageError(expected + "unknown unit \"" + text.substr(pos) +
                     "\": use K, M, G or T (also KB, KiB, ...: all binary, M = 2^20 bytes)");
  if (!(value > 0.0)) throw UsageError(expected + "the size must be more than 0");
  // Past this no machine has the memory, and the byte count no longer fits the engines' counters.
  constexpr double kLargest = 0x1p60;
  if (value * scale > kLargest) {
    throw UsageError(expected + "too large: at most 1048576T (2^60 bytes)");
  }
  return static_cast<std::size_t>(value * scale);
}

std::string format_bytes(std::size_t bytes) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return buffer;
}

}  // namespace trussplan::apps
