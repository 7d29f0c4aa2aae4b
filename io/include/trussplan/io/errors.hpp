// Errors of reading input and writing output, each a single line fit for `trussplan: error: ...`.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace trussplan::io {

/// `text` with every line break (and other control character) replaced by a space, so that an
/// error message is always exactly one line.
std::string single_line(std::string_view text);

/// A problem with an input file or text: what() is the one line "SOURCE: ITEM: PROBLEM" (or
/// "SOURCE: PROBLEM" when the problem concerns the whole file, as when it cannot be read).
class InputError : public std::runtime_error {
 public:
  InputError(std::string source, std::string item, std::string problem);
  const std::string& source() const { return source_; }
  const std::string& item() const { return item_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string source_;
  std::string item_;
  std::string problem_;
};

/// An output file that could not be written: what() is the one line "FILE: cannot write: REASON".
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::filesystem::path& file, std::string_view reason);
};

}  // namespace trussplan::io
