// Where a subcommand writes its files: a path (written atomically), or "-" for standard output,
// the same for every option that names a file to write.
#pragma once

#include <string>
#include <string_view>
#include "option_checks.hpp"

namespace trussplan::apps {

/// "-": the option asks for standard output instead of a file.
inline bool is_stdout(const std::string& file) {
  return file == "-";
}

/// Writes `contents` to `file` atomically (io::write_file_atomically), or to stdout for "-".
void write_output(const std::string& file, std::string_view contents);

}  // namespace trussplan::apps
