// `trussplan plan`: the minimum-cost assembly plan under a cost term or weighted sum, proven
// optimal (DP or A*), or greedy (docs/model.md section 8); a table on stdout, a plan file with -o.

#include <memory>

#include "output_file.hpp"
#include "piece_spec.hpp"
#include "plan_common.hpp"
#include "run_control.hpp"
#include "structure_source.hpp"
#include "subcommands.hpp"
#include "trussplan/search/planner.hpp"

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

/// A* where its bounds are informative (rotation and translation alone), DP otherwise, but only
/// where DP's alive graph fits: trusses of one state word (the NASA truss: 239,958 alive states);
/// past that (the 3-ring: some 10^8) A*, which at a budget stop still has a plan and a bound.
/// Both are exact; docs/performance.md has the measurements behind the choice.
PlanMethod choose_method(const std::string& name, const CostWeights& weights, const Structure& s) {
  if (name == "dp") return PlanMethod::DynamicProgramming;
  if (name == "astar") return PlanMethod::AStar;
  if (name == "greedy") return PlanMethod::Greedy;
  const bool motion_only = !weights.uses(CostTerm::Time) && !weights.uses(CostTerm::Energy) &&
                           !weights.uses(CostTerm::Stability);
  const bool alive_graph_fits = StateLayout(s).word_count() == 1;
  return motion_only || !alive_graph_fits ? PlanMethod::AStar : PlanMethod::DynamicProgramming;
}

ExitCode run_plan(const PlanCommandOptions& options) {
  const Structure s = options.source.load();
  const CostWeights weights = options.cost.weights();
  const CostEvaluator costs(s, options.cost.facility());
  PlanOptions plan_options;
  plan_options.method = choose_method(options.method, weights, s);
  plan_options.weights = weights;
  if (!options.first.empty())
    plan_options.first_piece = parse_piece_spec(s, "--first", options.first);
  plan_options.budget = options.control.budget();
  const std::unique_ptr<ProgressObserver> progress = options.control.progress();
  plan_options.progress = progress.get();

  return dispatch_word_count(StateLayout(s).word_count(), [&](auto words) {
    constexpr int W = decltype(words)::value;
    const RuleTables<W> rules(s);
    // Dead ends are recognised lazily (completion_oracle.hpp): faster than enumerating every
    // completable state even where they fit, and the only way where they do not.
    CompletionOracle<W> oracle(rules);
    const PlanResult result = plan_assembly(rules, oracle, costs, plan_options);
    std::optional<PlanResult> greedy;
    if (plan_options.method != PlanMethod::Greedy && result.status == PlanStatus::Optimal) {
      PlanOptions greedy_options = plan_options;
      greedy_options.method = PlanMethod::Greedy;
      greedy = plan_assembly(rules, oracle, costs, greedy_options);
      // The optimum is complete; a comparison the budget cut short is left out, not reported
      // half done.
      if (greedy->run_status != RunStatus::Complete) greedy.reset();
    }
    emit_plan(s, costs, weights, result, greedy ? &*greedy : nullptr, options.output, options.json);
    return exit_code_of(result);
  });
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
                   "auto (A* for rotation/translation, DP otherwise), dp, astar or greedy")
      ->check(CLI::IsMember({"auto", "dp", "astar", "greedy"}))
      ->capture_default_str();
  command->add_option("--first", options->first, "The first piece, CELL:PIECE (e.g. 1,1:P8)");
  command->add_option("-o,--output", options->output, "Write the plan file (JSON) here (-: stdout)")
      ->check(output_path_check());
  command->add_flag("--json", options->json, "Print the plan file to stdout instead of the table");
  return {command, [options] { return run_plan(*options); }};
}

}  // namespace trussplan::apps
