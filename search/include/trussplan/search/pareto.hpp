// The exact Pareto front of two cost terms over every complete assembly plan, by bi-objective
// dynamic programming on the alive state graph.
//
// A label is a pair (cost of the first term, cost of the second) of the rest of an assembly from
// a node (state, pose of the task that led into it); each node keeps its non-dominated labels,
// computed from its successors' in reverse topological order, each with a pointer to the
// successor label it extends, so that the plan behind every point is read off forward. The first
// task pays nothing, as in the single-term engines (planner.hpp). With the stability term and the
// first piece free, the fixture depends on the first piece: one pass per first piece, fronts
// merged.
//
// Two labels whose costs agree to a relative 1e-9 are the same point (sums of the same terms in
// another order differ in the last bits); of two such plans the engine keeps one.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "trussplan/costs/cost_model.hpp"
#include "trussplan/search/budget.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/planner.hpp"

namespace trussplan {

/// One point of the front: the totals of the two terms, and a plan that achieves both.
struct ParetoPoint {
  double first = 0.0;
  double second = 0.0;
  std::vector<PlannedTask> tasks;
};

/// The deflection of each alive state, by id, of each first piece's alive graph: what one pass
/// analysed, kept for later passes over the same truss and oracle (compare's rows: the graphs, and
/// so their ids, are the same each time).
struct DeflectionsByFixture {
  std::map<PieceId, std::vector<double>> by_fixture;
  std::size_t memory_bytes() const;
};

struct ParetoOptions {
  CostTerm first_term = CostTerm::Rotation;
  CostTerm second_term = CostTerm::Translation;
  /// Weighted sums as the two objectives instead of the terms alone, when set (both).
  std::optional<CostWeights> first_weights;
  std::optional<CostWeights> second_weights;
  /// Keep only the lexicographic minimum (least first objective, then least second among those):
  /// the front's first point, at the cost of a single-objective DP (one label per node).
  /// Lexicographic order is compatible with sums, so the DP is exact for it as for the front.
  bool lexicographic = false;
  std::optional<PieceId> first_piece;
  /// Worker threads for the stability analyses (the front does not depend on the count).
  int threads = 1;
  /// Where to find and keep the stability analyses of earlier passes (none: analyse afresh).
  DeflectionsByFixture* deflections = nullptr;
  Budget budget;
  ProgressObserver* progress = nullptr;
};

struct ParetoStatistics {
  std::uint64_t alive_states = 0;  // the largest alive graph the engine worked on
  std::uint64_t nodes = 0;         // (state, entry pose) nodes given a label set
  std::uint64_t labels = 0;        // labels kept over all nodes
  std::uint64_t max_labels = 0;    // the most labels one node kept
  std::uint64_t stability_analyses = 0;
  double seconds = 0.0;
  std::size_t memory_bytes = 0;  // peak of the engine's own data, as checked against the budget
};

struct ParetoResult {
  /// Complete, or the budget that stopped the run: then `points` is empty (the front is known only
  /// once the pass reaches the empty state) and `feasible` says nothing.
  RunStatus run_status = RunStatus::Complete;
  bool feasible = false;
  /// Non-dominated points by increasing first term (so strictly decreasing second term).
  std::vector<ParetoPoint> points;
  ParetoStatistics stats;
};

/// The front of `options.first_term` against `options.second_term` (two different terms; or of
/// the two weighted sums).
/// `backward` is the complete backward enumeration of `rules`.
template <int W>
ParetoResult pareto_front(const RuleTables<W>& rules, const LayeredStates<W>& backward,
                          const CostEvaluator& costs, const ParetoOptions& options);

/// The indices of the non-dominated (first, second) pairs under the 1e-9 relative tolerance above,
/// by increasing first term (one index of each group of near-equal points). Infinite pairs are
/// never kept. The engine's own filter; tests use it on brute-force sets.
std::vector<std::size_t> non_dominated(const std::vector<std::pair<double, double>>& points);

}  // namespace trussplan
