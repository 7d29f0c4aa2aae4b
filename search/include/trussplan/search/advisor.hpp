// Interactive planning (docs/model.md section 8), with what the cost of the next task alone
// cannot tell: for every feasible next task, its immediate cost, the exact optimal cost of
// completing the truss after it, and whether it leads into a dead end (the truss can no longer be
// completed).
//
// The cost-to-go comes from the dynamic programme of planner.hpp over (state, pose of the last
// task) on the alive graph, computed once and kept: V(S, p) is the optimum from state S with the
// robot at pose p, so every menu after the first is a table lookup. With the stability term the
// first piece is the fixture, so then one table per first piece, built when first asked for.
// Past one state word, where the alive graph does not fit, each value is a search instead: the
// searches of one menu share its budget's time, and a search the time stops gives the best
// completion it found and a proven lower bound on the optimum.
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include "trussplan/costs/cost_model.hpp"
#include "trussplan/search/budget.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/planner.hpp"

namespace trussplan {

/// One feasible next task and what choosing it costs (weighted by the advisor's cost weights).
struct TaskOption {
  PlannedTask task;
  /// The task's cost after the last task done: motion, install time, stability of the state it
  /// makes (zero for the first task of an assembly, which pays nothing).
  double immediate = 0.0;
  /// The optimal cost of completing the truss after this task; +inf when it is a dead end, or when
  /// every completion leaves a mechanism (dead_end tells the two apart). Where a search ran out
  /// of its share of the time (past one state word), the cost of the best completion it found
  /// (+inf if none).
  double cost_to_go = std::numeric_limits<double>::infinity();
  /// A proven lower bound on the optimal cost-to-go: equal to cost_to_go where that is proven.
  double cost_to_go_bound = std::numeric_limits<double>::infinity();
  bool dead_end = false;
  double total() const { return immediate + cost_to_go; }
  double total_bound() const { return immediate + cost_to_go_bound; }
  bool proven() const { return !(cost_to_go_bound < cost_to_go); }
};

/// The cost of completing a state: the best completion found and a proven lower bound on the
/// optimum (equal when proven).
struct CostToGoBounds {
  double best = std::numeric_limits<double>::infinity();
  double bound = std::numeric_limits<double>::infinity();
  bool proven() const { return !(bound < best); }
};

/// A completion of a state: an optimal one where `proven`, else the best found in the time.
struct AdvisedCompletion {
  std::vector<PlannedTask> tasks;
  bool proven = true;
};

/// A budget (time, memory, stop flag) ended the building of a cost-to-go table.
class AdvisorStopped : public std::runtime_error {
 public:
  explicit AdvisorStopped(RunStatus status)
      : std::runtime_error(std::string("the cost-to-go was not finished: ") + to_string(status)),
        status_(status) {}
  RunStatus status() const { return status_; }

 private:
  RunStatus status_;
};

/// Ranks next tasks for an assembly in progress. `done` is always a sequence of installations
/// from the empty state; methods other than `find_violation` require it to be valid (they throw
/// std::invalid_argument otherwise) and throw AdvisorStopped when `budget` stops a table.
template <int W>
class TaskAdvisor {
 public:
  /// `backward` must be the complete backward enumeration of `rules`; both, and `costs`, must
  /// outlive the advisor. The cost-to-go tables' stability analyses run on `threads` threads.
  TaskAdvisor(const RuleTables<W>& rules, const LayeredStates<W>& backward,
              const CostEvaluator& costs, const CostWeights& weights, int threads = 1);
  /// Without the backward enumeration, for trusses whose completable states do not fit (past
  /// one state word): each cost-to-go is an A* search of its own (a completion by installations
  /// alone on the lazy completion oracle, repair.hpp), kept once found; the first menu searches
  /// once per orbit of the truss's symmetries. The searches of one call share its budget's time
  /// equally (what one leaves goes to the rest), and one that runs out of its share gives its
  /// best completion and proven bound (TaskOption::proven false); a memory budget or interrupt
  /// that stops a search throws AdvisorStopped.
  TaskAdvisor(const RuleTables<W>& rules, const CostEvaluator& costs, const CostWeights& weights);
  ~TaskAdvisor();
  TaskAdvisor(const TaskAdvisor&) = delete;
  TaskAdvisor& operator=(const TaskAdvisor&) = delete;

  /// Past one word, where a menu's searches can take minutes, each menu reports them to
  /// `progress` (nullptr: none) as a phase of one unit a search.
  void set_progress(ProgressObserver* progress);

  /// The first task of `done` that is not a feasible installation after the ones before it.
  std::optional<PlanViolation> find_violation(const std::vector<PlannedTask>& done) const;
  /// Whether `done` installs the whole truss.
  bool complete(const std::vector<PlannedTask>& done) const;
  /// Whether the truss can still be completed after `done`.
  bool completable(const std::vector<PlannedTask>& done) const;

  /// Every feasible next task after `done` (each piece with each approach direction), best
  /// first: by immediate + cost-to-go, then by immediate cost (dead ends last, among themselves
  /// by immediate cost), then by piece id and direction. Empty when `done` is complete.
  std::vector<TaskOption> options(const std::vector<PlannedTask>& done, const Budget& budget = {});
  /// The optimal cost of completing the truss after `done`; +inf when it cannot be completed.
  /// Past one word, where a search ran out of time, the best completion's cost found.
  double cost_to_go(const std::vector<PlannedTask>& done, const Budget& budget = {});
  /// The same with the proven lower bound beside it: the least over the options.
  CostToGoBounds cost_to_go_bounds(const std::vector<PlannedTask>& done, const Budget& budget = {});
  /// The tasks of an optimal completion of `done` (empty when complete or a dead end); past one
  /// word a search stopped by the time throws AdvisorStopped, as best_completion does not.
  std::vector<PlannedTask> optimal_completion(const std::vector<PlannedTask>& done,
                                              const Budget& budget = {});
  /// An optimal completion of `done`, or past one word the best one a search found in the
  /// budget's time (`proven` false); empty when complete or a dead end.
  AdvisedCompletion best_completion(const std::vector<PlannedTask>& done,
                                    const Budget& budget = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

#define TRUSSPLAN_DECLARE_ADVISOR(W) extern template class TaskAdvisor<W>;
TRUSSPLAN_FOR_EACH_WORD_COUNT(TRUSSPLAN_DECLARE_ADVISOR)
#undef TRUSSPLAN_DECLARE_ADVISOR

}  // namespace trussplan
