#include "trussplan/io/errors.hpp"

#include <utility>

namespace trussplan::io {
namespace {

std::string input_message(const std::string& source, const std::string& item,
                          const std::string& problem) {
  return single_line(item.empty() ? source + ": " + problem
                                  : source + ": " + item + ": " + problem);
}

}  // namespace

std::string single_line(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  }
  return out;
}

InputError::InputError(std::string source, std::string item, std::string problem)
    : std::runtime_error(input_message(source, item, problem)),
      source_(std::move(source)),
      item_(std::move(item)),
      problem_(std::move(problem)) {}

OutputError::OutputError(const std::filesystem::path& file, std::string_view reason)
    : std::runtime_error(single_line(file.string() + ": cannot write: " + std::string(reason))) {}

}  // namespace trussplan::io
