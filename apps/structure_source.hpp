// Where a subcommand gets its structure: a truss FILE or one of the shape generators. Every
// subcommand that works on a structure takes these same options through StructureSource.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "trussplan/core/structure.hpp"

namespace trussplan::apps {

class StructureSource {
 public:
  enum class Accepts { kFileOrGenerator, kGeneratorOnly };

  /// Adds the positional FILE (unless kGeneratorOnly) and --hexagon N, --parallelogram WxL,
  /// --triangle N and --large-face top|bottom to `command`; at most one source may be given.
  /// This object must outlive the parsing of `command`.
  void add_options(CLI::App& command, Accepts accepts = Accepts::kFileOrGenerator);

  /// Reads or generates the structure. Throws io::InputError for a bad file, UsageError when no
  /// source was given or the generator refuses the size.
  Structure load() const;

 private:
  Accepts accepts_ = Accepts::kFileOrGenerator;
  std::string file_;
  int hexagon_rings_ = 0;
  std::string parallelogram_size_;
  int triangle_side_ = 0;
  std::string large_face_ = "top";  // checked by CLI11 to be "top" or "bottom"
  CLI::Option* file_option_ = nullptr;
  CLI::Option* hexagon_option_ = nullptr;
  CLI::Option* parallelogram_option_ = nullptr;
  CLI::Option* triangle_option_ = nullptr;
};

}  // namespace trussplan::apps
