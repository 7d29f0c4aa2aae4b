// `trussplan plan`: the minimum-cost assembly plan under a cost term or weighted sum, proven
// optimal (DP or A*), or greedy (docs/model.md section 8); a table on stdout, a plan file with -o.

#include <memory>

#include "output_file.hpp"
#include "piece_spec.hpp"
#include "plan_common.hpp"
#include "plan_run.hpp"
#include "run_control.hpp"
#include "structure_source.hpp"
#include "subcommands.hpp"

namespace trussplan::apps {
namespace {

struct PlanCommandOptions {
  StructureSource source;
  RunControl control;
  CostOptions cost;
  std::string method = "auto";
  std::string first;
  std::string output;
  bool json = false;
};

ExitCode run_plan(const PlanCommandOptions& options) {
  const Structure s = options.source.load();
  const CostWeights weights = options.cost.weights();
  const CostEvaluator costs(s, options.cost.facility());
  PlanOptions plan_options;
  plan_options.method = choose_plan_method("--method", options.method, weights, s);
  plan_options.weights = weights;
  if (!options.first.empty())
    plan_options.first_piece = parse_piece_spec(s, "--first", options.first);
  // The table and the plan file share one replay (emit_plan).
  plan_options.budget = reserve_for_report(s, costs, options.control.budget());
  plan_options.threads = options.control.threads();
  const std::unique_ptr<ProgressObserver> progress = options.control.progress();
  plan_options.progress = progress.get();
  const AssemblyPlanRun run = plan_with_greedy_comparison(s, costs, plan_options);
  emit_plan(s, costs, weights, run.result, run.greedy ? &*run.greedy : nullptr, options.output,
            options.json);
  return exit_code_of(run.result);
}

}  // namespace

Subcommand add_plan_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "plan", "The minimum-cost assembly plan, proven optimal (or the greedy preference)");
  auto options = std::make_shared<PlanCommandOptions>();
  options->source.add_options(*command);
  options->control.add_options(*command);
  options->cost.add_options(*command);
  command
      ->add_option("--method", options->method,
                   "auto (A* unless energy or stability is costed, then DP), dp, astar or greedy")
      ->check(CLI::IsMember({"auto", "dp", "astar", "greedy"}))
      ->capture_default_str();
  command->add_option("--first", options->first, "The first piece, CELL:PIECE (e.g. 1,1:P8)");
  command->add_option("-o,--output", options->output, "Write the plan file (JSON) here (-: stdout)")
      ->check(output_path_check());
  command->add_flag("--json", options->json, "Print the plan file to stdout instead of the table");
  return {command, [options] { return run_plan(*options); }};
}

}  // namespace trussplan::apps
