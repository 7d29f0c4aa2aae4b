// `trussplan generate`: writes a generated shape as a truss file.
#include <memory>
#include <utility>
#include <vector>

#include "output_file.hpp"
#include "structure_source.hpp"
#include "subcommands.hpp"
#include "trussplan/io/truss_file.hpp"

namespace trussplan::apps {
namespace {

struct GenerateOptions {
  StructureSource source;
  std::string output;
  std::string name;
  std::string notes;
  CLI::Option* name_option = nullptr;
  CLI::Option* notes_option = nullptr;
};

/// `s` under another name and notes: a Structure never changes, so it is rebuilt from its parts.
Structure renamed(const Structure& s, std::string name, std::string notes) {
  StructureOptions options;
  options.name = std::move(name);
  options.notes = std::move(notes);
  options.geometry = s.geometry();
  if (!s.has_all_lattice_struts()) {
    std::vector<std::pair<Cell, Cell>> struts;
    for (const Strut& st : s.struts()) {
      struts.emplace_back(s.node(st.a).cell, s.node(st.b).cell);
    }
    options.struts = std::move(struts);
  }
  if (s.turntable_origin_given()) {
    options.turntable_origin = s.turntable_origin();
    options.turntable_origin_cell = s.turntable_origin_cell();
  }
  return Structure::build(std::vector<Node>(s.nodes().begin(), s.nodes().end()),
                          std::move(options));
}

ExitCode run_generate(const GenerateOptions& options) {
  Structure structure = options.source.load();
  if (options.name_option->count() > 0 || options.notes_option->count() > 0) {
    structure =
        renamed(structure, options.name_option->count() > 0 ? options.name : structure.name(),
                options.notes_option->count() > 0 ? options.notes : structure.notes());
  }
  write_output(options.output, io::write_truss_json(structure));
  return ExitCode::kSuccess;
}

}  // namespace

Subcommand add_generate_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("generate", "Write a generated shape as a truss file");
  auto options = std::make_shared<GenerateOptions>();
  options->source.add_options(*command, StructureSource::Accepts::kGeneratorOnly);
  command->add_option("-o,--output", options->output, "Truss file to write (-: stdout)")
      ->type_name("FILE")
      ->check(output_path_check())
      ->required();
  options->name_option =
      command->add_option("--name", options->name, "Name to store (default: the shape's name)");
  options->notes_option = command->add_option("--notes", options->notes, "Notes to store");
  return {command, [options] { return run_generate(*options); }};
}

}  // namespace trussplan::apps
