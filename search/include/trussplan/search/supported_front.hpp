// The supported points of the Pareto front of two objectives, for trusses whose whole front the
// bi-objective DP (pareto.hpp) cannot hold: each point is the proven optimum of a weighted sum of
// the two, found by a single-objective engine, by dichotomic search. Between two points P and Q
// of the front (P cheaper in the first objective), the weights normal to the segment PQ,
// (P.second - Q.second, Q.first - P.first), either find a plan strictly below the segment's line,
// a new point to search either side of, or prove that no plan lies below it: the segment is an
// edge of the front's lower convex hull. The ends are each objective's optimum alone, each then
// refined by a solve that weighs the other objective a little (an objective alone has many
// optimal plans, and the one a solve keeps may be dear in the other objective).
//
// What this proves: every point found with both weights positive is Pareto-optimal; an end is,
// once the edge beside it is proven (a plan as cheap in its objective and cheaper in the other
// would lie below that edge). Every proven edge, and every weighted solve's proven lower bound,
// is a cut: no plan lies below its line. The unsupported points of the front (above the hull,
// between two supported ones) are not searched for; a user sees where they may lie, between the
// cuts and the points found.
//
// Anytime: the ends take a quarter and then a third of the time, the refinements a third and
// then a half of what is left, and each segment's solve an equal share of the time left among
// the solves waiting (breadth first along the front); a solve that stops leaves its plan (a
// point, not proven Pareto-optimal) and its bound (a cut), and the segment it was searching
// stays open. A caller that has an end already (a row of `compare`) answers its solve at once.
#pragma once

#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "trussplan/costs/cost_expression.hpp"
#include "trussplan/search/budget.hpp"
#include "trussplan/search/planner.hpp"

namespace trussplan {

struct SupportedFrontOptions {
  CostWeights first;
  CostWeights second;
  /// The whole front's budget; every solve gets a share of its time.
  Budget budget;
};

/// A plan of the front: its two objectives. `pareto_optimal`: proven so (see above); otherwise a
/// plan of a stopped solve that no other plan found dominates.
struct SupportedPoint {
  double first = 0.0;
  double second = 0.0;
  bool pareto_optimal = false;
  std::vector<PlannedTask> tasks;
};

/// A proven half-plane: no complete plan has weight_first * first + weight_second * second below
/// `bound`. `tight`: the bound is reached (a proven hull edge or an end's optimum).
struct FrontCut {
  double weight_first = 0.0;
  double weight_second = 0.0;
  double bound = 0.0;
  bool tight = false;
};

struct SupportedFront {
  /// Complete: every supported point found and every edge between them proven. Otherwise the
  /// budget that stopped a solve (Interrupted ends the search at once).
  RunStatus run_status = RunStatus::Complete;
  /// No complete plan exists (the first solve proved it).
  bool infeasible = false;
  /// The plans found that no other found dominates, by increasing first objective.
  std::vector<SupportedPoint> points;
  std::vector<FrontCut> cuts;
  int solves = 0;
  double seconds = 0.0;
};

/// Solves min (weights) over every complete plan within `budget`: a single-objective engine
/// (plan_assembly), or a cached answer.
using WeightedSolver = std::function<PlanResult(const CostWeights& weights, const Budget& budget)>;
/// The two objectives of a complete plan, recomputed from its tasks.
using FrontObjectives =
    std::function<std::pair<double, double>(const std::vector<PlannedTask>& tasks)>;

SupportedFront supported_front(const WeightedSolver& solve, const FrontObjectives& objectives,
                               const SupportedFrontOptions& options);

/// w1 * a + w2 * b term by term, its expression "w1*(a) + w2*(b)" for plan files.
CostWeights weighted_sum(double w1, const CostWeights& a, double w2, const CostWeights& b);

}  // namespace trussplan
