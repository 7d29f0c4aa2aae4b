// Minimum-cost assembly plans: dynamic programming, A* and the paper's greedy preference.
//
// A task's cost depends on the pose of the task before it (reference-scenario section 5), so
// the engines search over (state, pose of the last task), never over states alone. The first
// task pays nothing. With the stability term the first piece matters too (its nodes are the
// fixture), so the engines then also carry the first piece.
//
// Every engine returns a PlanResult with a status: Optimal (proven), Infeasible (proven: no
// complete assembly exists), Feasible (a complete plan with no optimality claim: greedy),
// DeadEnd (greedy walked into a state from which the truss cannot be completed) or Incomplete
// (a budget stopped the search: the best bounds are reported).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "trussplan/costs/cost_model.hpp"
#include "trussplan/search/budget.hpp"
#include "trussplan/search/enumerate.hpp"

namespace trussplan {

enum class PlanStatus : std::uint8_t { Optimal, Infeasible, Feasible, DeadEnd, Incomplete };
const char* to_string(PlanStatus status);

/// One task of a plan: which piece, how (its role) and from where.
struct PlannedTask {
  PieceId piece = kNone;
  TaskRole role = TaskRole::Tetrahedron;
  Hour direction;
};

struct PlanStatistics {
  std::uint64_t states_expanded = 0;   // search nodes expanded (DP: (state, pose) values)
  std::uint64_t states_generated = 0;  // search nodes generated
  std::uint64_t alive_states = 0;      // size of the alive graph the engine worked on, if any
  std::uint64_t stability_analyses = 0;
  double seconds = 0.0;
  std::size_t memory_bytes = 0;
};

struct PlanResult {
  PlanStatus status = PlanStatus::Infeasible;
  RunStatus run_status = RunStatus::Complete;
  std::string method;
  std::vector<PlannedTask> tasks;
  /// The objective of `tasks` (weighted sum), and the proven bounds on the optimum: equal when
  /// Optimal; lower <= upper when Incomplete (upper = +inf when no plan was found).
  double objective = 0.0;
  double lower_bound = 0.0;
  double upper_bound = 0.0;
  /// For DeadEnd: the number of tasks after which the state could no longer be completed.
  int dead_end_after = -1;
  PlanStatistics stats;
};

enum class PlanMethod : std::uint8_t { DynamicProgramming, AStar, Greedy };
const char* to_string(PlanMethod method);

struct PlanOptions {
  PlanMethod method = PlanMethod::AStar;
  CostWeights weights;
  std::optional<PieceId> first_piece;
  Budget budget;
  ProgressObserver* progress = nullptr;
};

/// Plans with `options.method`. `backward` is the complete backward enumeration of `rules`
/// (every engine uses it to recognise dead ends).
template <int W>
PlanResult plan_assembly(const RuleTables<W>& rules, const LayeredStates<W>& backward,
                         const CostEvaluator& costs, const PlanOptions& options);

/// The per-term costs of every task of `tasks` (the first task's are zero), recomputed from the
/// plan alone with AssemblyReplay: what plan output and the checker report.
std::vector<CostVector> task_cost_breakdown(const Structure& structure, const CostEvaluator& costs,
                                            const std::vector<PlannedTask>& tasks,
                                            std::uint64_t* stability_analyses = nullptr);

}  // namespace trussplan

namespace trussplan {

/// The first task of `tasks` (1-based step) that breaks a production rule, or that the plan
/// leaves the truss incomplete (step = tasks + 1); replayed with AssemblyReplay, independently of
/// the engines.
struct PlanViolation {
  int step = 0;
  std::string problem;
};
std::optional<PlanViolation> find_violation(const Structure& structure,
                                            const std::vector<PlannedTask>& tasks);

}  // namespace trussplan
