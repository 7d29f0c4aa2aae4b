#include "plan_run.hpp"

#include "trussplan/io/plan_file.hpp"
#include "trussplan/search/completion_oracle.hpp"
#include "usage_error.hpp"

namespace trussplan::apps {

PlanMethod choose_plan_method(const std::string& option, const std::string& name,
                              const CostWeights& weights, const Structure& s) {
  if (name == "dp") return PlanMethod::DynamicProgramming;
  if (name == "astar") return PlanMethod::AStar;
  if (name == "greedy") return PlanMethod::Greedy;
  if (name != "auto") {
    throw UsageError(option + " " + name + ": expected auto, dp, astar or greedy");
  }
  const bool informed = !weights.uses(CostTerm::Energy) && !weights.uses(CostTerm::Stability);
  const bool alive_graph_fits = StateLayout(s).word_count() == 1;
  return informed || !alive_graph_fits ? PlanMethod::AStar : PlanMethod::DynamicProgramming;
}

AssemblyPlanRun plan_with_greedy_comparison(const Structure& s, const CostEvaluator& costs,
                                            const PlanOptions& options) {
  return dispatch_word_count(StateLayout(s).word_count(), [&](auto words) {
    constexpr int W = decltype(words)::value;
    const RuleTables<W> rules(s);
    // Dead ends are recognised lazily (completion_oracle.hpp): faster than enumerating every
    // completable state even where they fit, and the only way where they do not.
    CompletionOracle<W> oracle(rules);
    AssemblyPlanRun run{plan_assembly(rules, oracle, costs, options), std::nullopt};
    if (options.method != PlanMethod::Greedy && run.result.status == PlanStatus::Optimal) {
      PlanOptions greedy_options = options;
      greedy_options.method = PlanMethod::Greedy;
      run.greedy = plan_assembly(rules, oracle, costs, greedy_options);
      // The optimum is complete; a comparison the budget cut short is left out, not reported
      // half done.
      if (run.greedy->run_status != RunStatus::Complete) run.greedy.reset();
    }
    return run;
  });
}

std::string plan_file_text(const Structure& s, const CostEvaluator& costs,
                           const CostWeights& weights, const PlanResult& result,
                           const PlanResult* greedy) {
  return io::plan_json(s, costs, weights, result, greedy).dump(2) + "\n";
}

}  // namespace trussplan::apps
