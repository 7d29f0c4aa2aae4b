// `trussplan disassemble`: the minimum-cost removal of every piece, the fixture last.
#include <iostream>
#include <memory>

#include "output_file.hpp"
#include "restructure_session.hpp"

namespace trussplan::apps {
namespace {

struct DisassembleOptions : RestructureOptions {};

ExitCode run_disassemble(const DisassembleOptions& options) {
  const Structure s = options.source.load();
  const CostWeights weights = options.cost.weights();
  const CostEvaluator costs(s, options.cost.facility());
  return with_restructure_session(options, s, costs, weights, kNone, [&](auto& session) {
    session.require_fixture_can_hold_the_truss();
    const PlanResult result = session.planner.disassemble(session.fixture, session.budget);
    emit_plan(s, costs, weights, result, nullptr, options.output, options.json);
    return exit_code_of(result);
  });
}

}  // namespace

Subcommand add_disassemble_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "disassemble", "The minimum-cost full disassembly, proven optimal (the fixture last)");
  auto options = std::make_shared<DisassembleOptions>();
  options->add_options(*command);
  command->add_option("-o,--output", options->output, "Write the plan file (JSON) here (-: stdout)")
      ->check(output_path_check());
  command->add_flag("--json", options->json, "Print the plan file to stdout instead of the table");
  return {command, [options] { return run_disassemble(*options); }};
}

}  // namespace trussplan::apps
