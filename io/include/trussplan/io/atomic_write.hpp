// Every file the program writes goes through write_file_atomically, so that a reader (or a crash,
// or a full disk) never sees a half-written output: the old file stays until the new one is whole.
#pragma once

#include <filesystem>
#include <string_view>

namespace trussplan::io {

/// Writes `contents` to a new temporary file in the directory of `file`, flushes it to disk and
/// renames it over `file`. Throws OutputError naming `file` on any failure, after removing the
/// temporary file; `file` is then left as it was.
void write_file_atomically(const std::filesystem::path& file, std::string_view contents);

}  // namespace trussplan::io
