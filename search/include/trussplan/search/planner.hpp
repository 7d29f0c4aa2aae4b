// Minimum-cost assembly plans: dynamic programming, A* and the greedy preference (docs/model.md
// section 8).
//
// A task's cost depends on the pose of the task before it (docs/model.md section 7), so
// the engines search over (state, pose of the last task), never over states alone. The first
// task pays nothing. With the stability term the first piece matters too (its nodes are the
// fixture), so the engines then also carry the first piece.
//
// Every engine returns a PlanResult with a status: Optimal (proven), Infeasible (proven: no
// complete assembly exists), Feasible (a complete plan with no optimality claim: greedy),
// DeadEnd (greedy walked into a state from which the truss cannot be completed) or Incomplete
// (a budget stopped the search: the best bounds are reported). Partial is an assembly saved
// part-way by the interactive planner: its tasks are valid, but it need not reach the complete
// truss.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "trussplan/costs/cost_model.hpp"
#include "trussplan/search/budget.hpp"
#include "trussplan/search/completion_oracle.hpp"
#include "trussplan/search/enumerate.hpp"

namespace trussplan {

enum class PlanStatus : std::uint8_t {
  Optimal,
  Infeasible,
  Feasible,
  DeadEnd,
  Incomplete,
  Partial
};
const char* to_string(PlanStatus status);

/// A task installs a piece, or takes one off: the reverse of installing it in the state the
/// removal leaves (the same role and approach direction as that installation).
enum class TaskAction : std::uint8_t { Install, Remove };
const char* to_string(TaskAction action);

/// One task of a plan: what it does to which piece, how (its role) and from where.
struct PlannedTask {
  PieceId piece = kNone;
  TaskRole role = TaskRole::Tetrahedron;
  Hour direction;
  TaskAction action = TaskAction::Install;
};

/// What a plan is for. Assembly: from the empty state to the complete truss, installs only.
/// Disassembly: from the complete truss to the empty state, removals only. Repair: removals
/// until no installed piece holds the faulty strut, its replacement, then installs back to the
/// complete truss. Resume: from a partial state (removals first when it is a dead end) to the
/// complete truss.
enum class PlanKind : std::uint8_t { Assembly, Disassembly, Repair, Resume };
const char* to_string(PlanKind kind);

/// Where a plan starts and what holds the truss. An assembly plan's fixture is its first piece;
/// every other plan names the piece clamped to the fixture: it is never removed (a disassembly
/// removes it last), and its nodes are the fixed ones of the stability analysis.
struct PlanScenario {
  PlanKind kind = PlanKind::Assembly;
  std::vector<PieceId> start;           // installed before the first task (in an order that
                                        // installs them: a first half before its second)
  std::optional<PlannedTask> previous;  // the task done just before the plan (resuming a plan
                                        // part-way): the first task pays the motion from it
  PieceId fixture = kNone;
  StrutId replaced_strut = kNone;  // repair: replaced after the last removal
  PieceId first_piece = kNone;     // an assembly made to start with this piece (plan --first)
  /// The fixture piece of `tasks` under this scenario (kNone when there is none).
  PieceId fixture_of(const std::vector<PlannedTask>& tasks) const;
  /// Number of leading removal tasks (the repair replaces its strut after them).
  static int removals_before_install(const std::vector<PlannedTask>& tasks);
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
  PlanScenario scenario;
  PlanStatistics stats;
};

enum class PlanMethod : std::uint8_t { DynamicProgramming, AStar, Greedy };
const char* to_string(PlanMethod method);
/// The method for one cost term alone, as `plan`'s auto picks it where DP's alive graph fits:
/// A* where its bounds are informative (rotation, translation, time), DP otherwise.
inline PlanMethod single_term_method(CostTerm term) {
  return term == CostTerm::Energy || term == CostTerm::Stability ? PlanMethod::DynamicProgramming
                                                                 : PlanMethod::AStar;
}

struct PlanOptions {
  PlanMethod method = PlanMethod::AStar;
  CostWeights weights;
  std::optional<PieceId> first_piece;
  Budget budget;
  ProgressObserver* progress = nullptr;
  /// Worker threads for the stability analyses of DP (the values do not depend on the count).
  int threads = 1;
  /// A*: one node per orbit of the truss's symmetries that keep the cost (false: every node; the
  /// optimum is the same, tests compare the two). Not with the stability term.
  bool fold_symmetries = true;
};

/// Plans with `options.method`. Every engine recognises dead ends by asking `oracle`, exact
/// whether it is lazy or holds the backward enumeration; DP also builds the alive graph through
/// it, so on a lazy oracle DP is for trusses whose alive graph fits.
template <int W>
PlanResult plan_assembly(const RuleTables<W>& rules, CompletionOracle<W>& oracle,
                         const CostEvaluator& costs, const PlanOptions& options);
/// The same with the oracle of `backward`, a complete backward enumeration of `rules`.
template <int W>
PlanResult plan_assembly(const RuleTables<W>& rules, const LayeredStates<W>& backward,
                         const CostEvaluator& costs, const PlanOptions& options);

/// The threads task_cost_breakdown analyses a plan of `tasks` tasks on: the cores, or fewer for
/// a short plan (one below 128 tasks).
std::size_t report_threads(std::size_t tasks);

/// The per-term costs of every task of `tasks` (a task with none before it pays nothing),
/// recomputed from the plan alone with AssemblyReplay: what plan output and the checker report.
/// A removal pays like an installation: the motion to it with the structure present before it
/// turning, the time of the struts it takes off, and the stability of what it leaves.
std::vector<CostVector> task_cost_breakdown(const Structure& structure, const CostEvaluator& costs,
                                            const std::vector<PlannedTask>& tasks,
                                            const PlanScenario& scenario = {},
                                            std::uint64_t* stability_analyses = nullptr);

/// The cost of a repair's strut replacement (taking the faulty strut out and a new one in, with
/// the robot where the last removal left it): two struts' install time; zero for other plans.
CostVector replacement_costs(const CostEvaluator& costs, const PlanScenario& scenario);

}  // namespace trussplan

namespace trussplan {

/// The first task of `tasks` (1-based step) that breaks a production rule or the scenario (a
/// removal of a piece that is not installed or whose reinstallation the rules forbid, the
/// fixture taken off, the faulty strut still held when it is replaced), or that the plan ends
/// short of its goal (step = tasks + 1); replayed with AssemblyReplay, independently of the
/// engines. A bad scenario (start pieces that do not form a state) is step 0.
struct PlanViolation {
  int step = 0;
  std::string problem;
};
std::optional<PlanViolation> find_violation(const Structure& structure,
                                            const std::vector<PlannedTask>& tasks,
                                            const PlanScenario& scenario = {});

}  // namespace trussplan
