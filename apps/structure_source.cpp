#include "structure_source.hpp"

#include <charconv>
#include <utility>

#include "subcommands.hpp"
#include "trussplan/io/truss_file.hpp"

namespace trussplan::apps {
namespace {

/// True when all of [first, last) is one integer, stored in `value`.
bool parse_whole_int(const char* first, const char* last, int& value) {
  const auto [end, error] = std::from_chars(first, last, value);
  return error == std::errc() && end == last;
}

/// "3x5" -> {3, 5}.
std::pair<int, int> parse_width_by_length(const std::string& text) {
  const auto x = text.find('x');
  int width = 0;
  int length = 0;
  const char* begin = text.data();
  if (x == std::string::npos || !parse_whole_int(begin, begin + x, width) ||
      !parse_whole_int(begin + x + 1, begin + text.size(), length)) {
    throw UsageError("--parallelogram " + text +
                     ": expected WIDTHxLENGTH, two integers such as 3x3");
  }
  return {width, length};
}

}  // namespace

void StructureSource::add_options(CLI::App& command, Accepts accepts) {
  accepts_ = accepts;
  const std::string group = "Structure (give one)";
  if (accepts == Accepts::kFileOrGenerator) {
    file_option_ = command.add_option("FILE", file_, "Truss file (JSON, see docs/truss-format.md)")
                       ->group(group);
  }
  hexagon_option_ =
      command.add_option("--hexagon", hexagon_rings_, "Hexagon of N rings (2: the NASA truss)")
          ->type_name("N")
          ->group(group);
  parallelogram_option_ = command
                              .add_option("--parallelogram", parallelogram_size_,
                                          "Parallelogram of W x L large-face nodes")
                              ->type_name("WxL")
                              ->group(group);
  triangle_option_ =
      command.add_option("--triangle", triangle_side_, "Triangle with N large-face nodes a side")
          ->type_name("N")
          ->group(group);
  CLI::Option* large_face =
      command.add_option("--large-face", large_face_, "Layer of a generated shape's large face")
          ->check(CLI::IsMember({"top", "bottom"}))
          ->capture_default_str()
          ->group(group);
  std::vector<CLI::Option*> sources = {hexagon_option_, parallelogram_option_, triangle_option_};
  if (file_option_ != nullptr) {
    sources.push_back(file_option_);
    large_face->excludes(file_option_);
  }
  for (std::size_t a = 0; a < sources.size(); ++a) {
    for (std::size_t b = a + 1; b < sources.size(); ++b) {
      sources[a]->excludes(sources[b]);
    }
  }
}

Structure StructureSource::load() const {
  if (file_option_ != nullptr && file_option_->count() > 0) return io::read_truss_file(file_);
  // The generators name their own bounds in ModelError; here that is a usage problem.
  auto generated = [](const std::string& given, auto&& generate) {
    try {
      return generate();
    } catch (const ModelError& e) {
      throw UsageError(given + ": " + e.problem());
    }
  };
  const LargeFace large_face = large_face_ == "bottom" ? LargeFace::Bottom : LargeFace::Top;
  if (hexagon_option_->count() > 0) {
    return generated("--hexagon " + std::to_string(hexagon_rings_),
                     [&] { return generate::hexagon(hexagon_rings_, large_face); });
  }
  if (parallelogram_option_->count() > 0) {
    // Captured as a whole: clang 14 cannot capture a structured binding in a lambda.
    const auto size = parse_width_by_length(parallelogram_size_);
    return generated("--parallelogram " + parallelogram_size_, [&] {
      return generate::parallelogram(std::get<0>(size), std::get<1>(size), large_face);
    });
  }
  if (triangle_option_->count() > 0) {
    return generated("--triangle " + std::to_string(triangle_side_),
                     [&] { return generate::triangle(triangle_side_, large_face); });
  }
  throw UsageError(
      std::string(accepts_ == Accepts::kFileOrGenerator ? "give a truss FILE or one" : "give one") +
      " of --hexagon N, --parallelogram WxL, --triangle N");
}

}  // namespace trussplan::apps
