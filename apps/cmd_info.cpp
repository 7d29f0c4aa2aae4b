// `trussplan info`: what a truss consists of, as text or JSON.
#include <iostream>
#include <memory>

#include "structure_source.hpp"
#include "subcommands.hpp"
#include "trussplan/io/summary.hpp"

namespace trussplan::apps {
namespace {

struct InfoOptions {
  StructureSource source;
  bool json = false;
};

ExitCode run_info(const InfoOptions& options) {
  const Structure structure = options.source.load();
  if (options.json) {
    std::cout << io::summary_json(structure).dump(2) << '\n';
  } else {
    std::cout << io::summary_text(structure);
  }
  return ExitCode::kSuccess;
}

}  // namespace

Subcommand add_info_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "info", "Print a truss's nodes, struts, units by type, tasks, turntable origin and grid");
  auto options = std::make_shared<InfoOptions>();
  options->source.add_options(*command);
  command->add_flag("--json", options->json, "Print the same facts as JSON");
  return {command, [options] { return run_info(*options); }};
}

}  // namespace trussplan::apps
