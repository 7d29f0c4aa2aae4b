// Plans that take pieces off: the full disassembly of a truss, the repair of one faulty strut,
// and the completion of a partial structure (escaping a dead end first when it is one).
//
// One engine serves all three. Its nodes are (state, pose of the last task, phase): in the
// removing phase a task takes a piece off (the reverse of a feasible installation in the state it
// leaves, rules of docs/model.md section 5), in the installing phase it puts one on. The
// plan switches phase once, where the job says: a repair when no installed piece holds the
// faulty strut (and pays for its replacement there), a resumption when the state can be completed
// again. A* finds the cheapest plan: the installing phase uses the admissible bounds of
// heuristics.hpp, the removing phase bounds by zero, so the result is exact. Costs are those of
// assembly (docs/model.md section 7): a removal pays the motion to it with the structure
// present before it turning, the time of the struts it takes off and the stability of what it
// leaves; a task with none before it pays nothing.
//
// The fixture piece holds the truss on the turntable: it comes off only as the last piece (when
// the job takes everything off), an assembly from the empty state starts with it, and its nodes
// are the fixed ones of every stability analysis.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "trussplan/costs/cost_model.hpp"
#include "trussplan/search/budget.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/planner.hpp"

namespace trussplan {

template <int W>
class RestructurePlanner {
 public:
  /// `backward` must be the complete backward enumeration of `rules`; both must outlive this.
  RestructurePlanner(const RuleTables<W>& rules, const LayeredStates<W>& backward,
                     const CostEvaluator& costs, const CostWeights& weights);
  /// The same with dead ends recognised lazily (completion_oracle.hpp), for trusses whose
  /// completable states do not fit; `rules` must outlive this.
  RestructurePlanner(const RuleTables<W>& rules, const CostEvaluator& costs,
                     const CostWeights& weights);
  ~RestructurePlanner();
  RestructurePlanner(const RestructurePlanner&) = delete;
  RestructurePlanner& operator=(const RestructurePlanner&) = delete;

  /// The fixture when none is named: the piece nearest the turntable axis (its cell's distance;
  /// ties to the lower piece id) from which the complete truss can be assembled, so that every
  /// job is possible with it; kNone when the truss cannot be assembled at all.
  PieceId default_fixture() const;
  /// Whether `piece` can be the first piece of a complete assembly (a fixture a disassembly can
  /// end with).
  bool can_start_assembly(PieceId piece) const;

  /// The cheapest removal of every piece, the fixture last.
  PlanResult disassemble(PieceId fixture, const Budget& budget);
  /// The cheapest repair of `strut`: removals until no installed piece holds it, its
  /// replacement, installs back to the complete truss (when the fixture holds the strut, all
  /// comes off and the rebuild starts from the fixture).
  PlanResult repair(StrutId strut, PieceId fixture, const Budget& budget);
  /// The cheapest way to take everything off, replace `strut` and build the truss again (from
  /// the fixture): what a repair saves against.
  PlanResult teardown_and_rebuild(StrutId strut, PieceId fixture, const Budget& budget);
  /// The cheapest completion of the state `installed` (pieces in an installable order), after
  /// `previous` (the robot's last task, or none); when the state is a dead end, the plan first
  /// removes the cheapest set of pieces that makes it completable. Infeasible when no removals
  /// lead to a completable state.
  PlanResult resume(const std::vector<PieceId>& installed, std::optional<PlannedTask> previous,
                    PieceId fixture, const Budget& budget);

  /// The cheapest completion of `installed` (pieces in an installable order) after the task
  /// `previous` by installations alone: what the advisor's cost-to-go is past one state word.
  /// Infeasible when `installed` cannot be completed.
  PlanResult complete(const std::vector<PieceId>& installed, const PlannedTask& previous,
                      PieceId fixture, const Budget& budget);
  /// Whether `installed` can still be completed by installations alone.
  bool completable(const std::vector<PieceId>& installed) const;

  /// The jobs above, as the search's bound tells them apart (a repair whose fixture holds the
  /// strut is a teardown and rebuild).
  enum class Job : std::uint8_t { Disassemble, Repair, TeardownAndRebuild, Resume };
  /// The admissible bound the search puts on the rest of `job`'s plan at a node of its removing
  /// phase: the pieces `installed` (in an installable order) after the task `last`, `strut` a
  /// repair's faulty strut. What bounds_test holds below the optimum of every such node.
  double removal_bound(Job job, const std::vector<PieceId>& installed, const PlannedTask& last,
                       StrutId strut = kNone) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

#define TRUSSPLAN_DECLARE_RESTRUCTURE(W) extern template class RestructurePlanner<W>;
TRUSSPLAN_FOR_EACH_WORD_COUNT(TRUSSPLAN_DECLARE_RESTRUCTURE)
#undef TRUSSPLAN_DECLARE_RESTRUCTURE

}  // namespace trussplan
