// How `trussplan plan` plans an assembly, shared with the Python module: the engine `--method`
// names (auto's choice), the optimum and, beside it, the greedy preference it is compared with,
// and the plan file's text.
#pragma once

#include <optional>
#include <string>

#include "trussplan/core/structure.hpp"
#include "trussplan/costs/cost_expression.hpp"
#include "trussplan/costs/cost_model.hpp"
#include "trussplan/io/plan_file.hpp"
#include "trussplan/search/planner.hpp"

namespace trussplan::apps {

/// "auto", "dp", "astar" or "greedy" (UsageError naming `option` otherwise). Auto is A* where its
/// bounds are informative (rotation, translation, time and their sums), DP otherwise (energy or
/// stability in the objective), but only where DP's
/// alive graph fits: trusses of one state word (the NASA truss: 239,958 alive states); past
/// that (the 3-ring: some 10^8) A*, which at a budget stop still has a plan and a bound. Both
/// are exact; docs/performance.md has the measurements behind the choice.
PlanMethod choose_plan_method(const std::string& option, const std::string& name,
                              const CostWeights& weights, const Structure& structure);

struct AssemblyPlanRun {
  PlanResult result;
  /// The greedy preference, beside a proven optimum only (and only when its run finished).
  std::optional<PlanResult> greedy;
};

/// The plan of `options` (dead ends recognised lazily), and greedy's beside an optimum.
AssemblyPlanRun plan_with_greedy_comparison(const Structure& structure, const CostEvaluator& costs,
                                            const PlanOptions& options);

/// `budget` with its deadline moved earlier by what the plan's report will take after the
/// search (it analyses the stability of every step: 0.9 s on the 10-ring), at most by half the
/// time left, so that `--time-limit S` returns within S.
Budget reserve_for_report(const Structure& structure, const CostEvaluator& costs,
                          const Budget& budget);

/// The plan file (docs/plan-format.md) as written: io::plan_json indented by 2, a final newline;
/// from `replay` where the caller has the plan replayed already.
std::string plan_file_text(const Structure& structure, const CostEvaluator& costs,
                           const CostWeights& weights, const PlanResult& result,
                           const PlanResult* greedy = nullptr);
std::string plan_file_text(const Structure& structure, const CostEvaluator& costs,
                           const CostWeights& weights, const PlanResult& result,
                           const PlanResult* greedy, const io::PlanReplay& replay);

}  // namespace trussplan::apps
