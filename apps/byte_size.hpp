// Memory sizes as the command and the Python module take and print them: "512M", "8G", "1.5GiB".
#pragma once

#include <cstddef>
#include <string>

namespace trussplan::apps {

/// "8G", "512MB", "1.5GiB", "100000" -> bytes (binary units, any case); throws UsageError naming
/// the option on anything else.
std::size_t parse_byte_size(const std::string& option, const std::string& text);
std::string format_bytes(std::size_t bytes);

}  // namespace trussplan::apps
