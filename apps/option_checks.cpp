#include "option_checks.hpp"

#include <cmath>
#include <string>

namespace trussplan::apps {

CLI::Validator output_path_check() {
  return CLI::Validator(
      [](std::string& path) -> std::string {
        return path.empty() ? "an empty name: give a path, or - for standard output" : "";
      },
      "PATH|-");
}

CLI::Validator seconds_check() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double seconds = 0.0;
        std::size_t pos = 0;
        try {
          seconds = std::stod(text, &pos);
        } catch (const std::exception&) {
          pos = 0;
        }
        if (pos == 0 || pos != text.size() || !std::isfinite(seconds))
          return text + " is not a number of seconds";
        if (seconds < 0) return text + " is negative: give seconds, 0 or more (0: no limit)";
        return "";
      },
      "SECONDS");
}

CLI::Validator count_check() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos ||
            text.size() > 9) {
          return text + " is not a count: give a whole number, 0 or more";
        }
        return "";
      },
      "N");
}

}  // namespace trussplan::apps
