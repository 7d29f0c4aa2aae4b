#include "plan_run.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <vector>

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

Budget reserve_for_report(const Structure& s, const CostEvaluator& costs, const Budget& budget) {
  if (!budget.deadline || s.struts().empty() || s.pieces().empty()) return budget;
  // Each step's analysis is of part of the truss, timed here whole. A sparse factorisation of
  // these flat trusses grows about as the 1.5th power of their size, so a plan's growing
  // structures average 0.4 of the whole's (the 10-ring: 2.7 ms whole, 0.8 ms on average over
  // its plan's 1,141 steps).
  const auto started = std::chrono::steady_clock::now();
  (void)costs.stability(s.strut_ids(), s.pieces().front().nodes);
  const auto now = std::chrono::steady_clock::now();
  const auto one = now - started;
  const auto tasks = static_cast<std::size_t>(s.task_count());
  const auto threads = static_cast<std::int64_t>(report_threads(tasks));
  const auto wanted = one * static_cast<std::int64_t>(tasks) * 2 / 5 / threads;
  const auto left = *budget.deadline - now;
  Budget reserved = budget;
  if (left > std::chrono::steady_clock::duration::zero())
    *reserved.deadline -= std::min(wanted, left / 2);
  return reserved;
}

std::string plan_file_text(const Structure& s, const CostEvaluator& costs,
                           const CostWeights& weights, const PlanResult& result,
                           const PlanResult* greedy) {
  return plan_file_text(s, costs, weights, result, greedy, io::replay_plan(s, costs, result));
}

std::string plan_file_text(const Structure& s, const CostEvaluator& costs,
                           const CostWeights& weights, const PlanResult& result,
                           const PlanResult* greedy, const io::PlanReplay& replay) {
  return io::plan_json(s, costs, weights, result, greedy, replay).dump(2) + "\n";
}

}  // namespace trussplan::apps
