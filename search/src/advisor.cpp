#include "trussplan/search/advisor.hpp"

#include <algorithm>
#include <map>
#include <memory>
#include <tuple>

#include "cost_to_go.hpp"
#include "first_piece_orbits.hpp"
#include "trussplan/search/state_graph.hpp"

namespace trussplan {

using namespace detail;

template <int W>
struct TaskAdvisor<W>::Impl {
  using State = Bits<W>;

  /// An alive graph and its cost-to-go table (for one first piece when stability counts).
  struct Table {
    AliveGraph<W> graph;
    std::unique_ptr<CostToGoTable<W>> values;
  };

  /// Where a valid sequence of tasks leaves the robot and the truss.
  struct Position {
    State state{};
    int pose = -1;          // of the last task; -1 before the first
    PieceId first = kNone;  // the first piece (the fixture), kNone before the first task
  };

  Impl(const RuleTables<W>& r, const LayeredStates<W>& b, const CostEvaluator& c,
       const CostWeights& w, int thread_count)
      : rules(r),
        backward(b),
        weights(w),
        threads(thread_count),
        model(r, c, weights),
        completable(r, b) {
    if (weights.uses(CostTerm::Stability))
      orbits.emplace(rules, std::initializer_list<const TaskCostModel<W>*>{&model},
                     first_pieces(rules, PlanOptions{}));
    for (const auto& layer : backward.layers)
      held_bytes += layer.capacity() * sizeof(State);
    held_bytes += completable.memory_bytes();
  }

  const RuleTables<W>& rules;
  const LayeredStates<W>& backward;
  const CostWeights weights;  // the model refers to this copy
  int threads;
  TaskCostModel<W> model;
  // With stability: the first pieces' orbits, so that the first menu needs one table per orbit.
  std::optional<FirstPieceOrbits<W>> orbits;
  CompletionOracle<W> completable;  // from the backward set: every table's graph is built on it
  std::size_t held_bytes = 0;
  // The table of the first piece in use (kNone: one table for every first piece, when stability
  // does not count). With stability only one is kept: a table per first piece of a truss the
  // size of NASA's would not fit in memory together.
  PieceId table_key = kNone;
  std::optional<Table> table;
  // With stability: the cost-to-go of each first task (rule, direction slot), kept when its
  // first piece's table is dropped, so that the empty state's menu is built once.
  std::map<std::pair<int, int>, double> first_task_values;

  /// The table whose values hold after first piece `first`, built on first use.
  Table& table_for(PieceId first, const Budget& budget) {
    const PieceId key = weights.uses(CostTerm::Stability) ? first : kNone;
    if (table && table_key == key) return *table;
    if (table && table_key != kNone) model.forget_stability(table_key);
    table.reset();
    std::optional<PieceId> restriction;
    if (key != kNone) restriction = key;
    // The cost-to-go table refers to the graph: give the graph its final place first.
    table.emplace(
        Table{AliveGraph<W>::build(rules, completable, restriction, budget, held_bytes), nullptr});
    if (table->graph.status() != RunStatus::Complete) {
      const RunStatus status = table->graph.status();
      table.reset();
      throw AdvisorStopped(status);
    }
    table_key = key;
    table->values =
        std::make_unique<CostToGoTable<W>>(rules, table->graph, model, key == kNone ? first : key);
    const RunStatus status = table->values->build(budget, held_bytes, threads);
    if (status != RunStatus::Complete) {
      table.reset();
      if (key != kNone) model.forget_stability(key);
      throw AdvisorStopped(status);
    }
    return *table;
  }

  /// The cost-to-go after the first task (`rule`, `slot`) into `next`. With stability, the value
  /// of its image under the symmetry that takes its piece to its orbit's representative
  /// (first_piece_orbits.hpp says why they are equal).
  double first_task_value(int rule, int slot, int pose, const State& next, const Budget& budget) {
    const PieceId piece = rules.rule(rule).piece;
    if (!orbits) return value_after(piece, next, pose, budget);
    const auto key = std::make_pair(rule, slot);
    const auto found = first_task_values.find(key);
    if (found != first_task_values.end()) return found->second;
    const StateSymmetry<W>& g = orbits->to_representative(piece);
    const double value = value_after(orbits->representative(piece), g.image(next),
                                     TaskCostModel<W>::pose_image(g.map(), pose), budget);
    first_task_values.emplace(key, value);
    return value;
  }

  /// V(next, pose) with `first` the first piece; +inf when `next` is no alive state.
  double value_after(PieceId first, const State& next, int pose, const Budget& budget) {
    if (!completable.can_complete(next)) return kInfinity;
    Table& t = table_for(first, budget);
    const typename AliveGraph<W>::Id id = t.graph.find(next);
    return id == AliveGraph<W>::kAbsent ? kInfinity : t.values->value(id, pose);
  }

  /// The rule that installs `piece` in `s` (its role follows from the state), -1 when none.
  int rule_for(const State& s, PieceId piece) const {
    for (int k = 0; k < static_cast<int>(rules.rules().size()); ++k) {
      const TaskRule<W>& r = rules.rule(k);
      if (r.piece == piece && (s & r.unit_mask) == r.required) return k;
    }
    return -1;
  }

  /// The tasks of `done` with their roles as the state gives them, and where they lead; nullopt
  /// (with `why`) at the first task the rules or the facility forbid.
  std::optional<Position> replay(const std::vector<PlannedTask>& done,
                                 std::optional<PlanViolation>* why) const {
    std::vector<PlannedTask> normalised = done;
    Position at;
    for (std::size_t k = 0; k < done.size(); ++k) {
      const PlannedTask& task = done[k];
      const int step = static_cast<int>(k) + 1;
      const int r = task.action == TaskAction::Install ? rule_for(at.state, task.piece) : -1;
      if (r < 0) {
        // The replay explains what is wrong.
        if (why != nullptr) *why = trussplan::find_violation(rules.structure(), normalised);
        if (why != nullptr && (!*why || (*why)->step > step)) {
          *why = PlanViolation{step, task.action == TaskAction::Install
                                         ? "the piece cannot be installed in this state"
                                         : "the advisor plans installations only"};
        }
        return std::nullopt;
      }
      const TaskRule<W>& rule = rules.rule(r);
      normalised[k].role = rule.role;
      int slot = -1;
      for (int d = 0; d < rule.direction_count; ++d) {
        if (rule.directions[static_cast<std::size_t>(d)] == task.direction) slot = d;
      }
      const unsigned feasible = rules.feasible_directions(at.state, rule);
      if (slot < 0 || !(feasible & (1u << slot))) {
        if (why != nullptr) {
          *why = trussplan::find_violation(rules.structure(), normalised);
          if (!*why || (*why)->step > step) {
            *why = PlanViolation{step, "the piece cannot be approached from this direction"};
          }
        }
        return std::nullopt;
      }
      const int pose = model.pose_of(r, slot);
      if (!model.reachable(pose)) {
        if (why != nullptr) *why = PlanViolation{step, "the facility cannot reach the task's pose"};
        return std::nullopt;
      }
      if (k == 0) at.first = task.piece;
      at.state |= rule.adds;
      at.pose = pose;
    }
    return at;
  }

  Position position(const std::vector<PlannedTask>& done) const {
    std::optional<PlanViolation> why;
    const std::optional<Position> at = replay(done, &why);
    if (!at) {
      throw std::invalid_argument("step " + std::to_string(why->step) + ": " + why->problem);
    }
    return *at;
  }

  std::vector<TaskOption> options(const std::vector<PlannedTask>& done, const Budget& budget) {
    const Position at = position(done);
    std::vector<TaskOption> out;
    if (at.state == rules.complete_state()) return out;
    const bool first_task = done.empty();
    struct Successor {
      int rule;
      State next;
      unsigned directions;
    };
    std::vector<Successor> successors;
    rules.for_each_successor(at.state, [&](int rule, const State& next, unsigned dirs) {
      successors.push_back({rule, next, dirs});
    });
    if (first_task && orbits) {
      // The first tasks' values come from their orbit representative's table, and one table is
      // kept at a time: an orbit's tasks one after another build each table once.
      std::stable_sort(successors.begin(), successors.end(),
                       [&](const Successor& a, const Successor& b) {
                         return orbits->representative(rules.rule(a.rule).piece) <
                                orbits->representative(rules.rule(b.rule).piece);
                       });
    }
    const double inertia = model.inertia(at.state);
    const std::vector<std::uint64_t> present = model.present(at.state);
    for (const Successor& s : successors) {
      const TaskRule<W>& rule = rules.rule(s.rule);
      const PieceId first = first_task ? rule.piece : at.first;
      const double paid = first_task ? 0.0
                                     : model.install(model.struts_added(present, s.rule)) +
                                           model.stability(s.next, first);
      for (int d = 0; d < rule.direction_count; ++d) {
        if (!(s.directions & (1u << d))) continue;
        const int q = model.pose_of(s.rule, d);
        if (!model.reachable(q)) continue;
        TaskOption option;
        option.task = planned_task(rule, d);
        option.immediate = first_task ? 0.0 : model.motion(at.pose, q, inertia) + paid;
        // A dead end needs no table (value_after looks at the completable states first): a
        // table for each first piece of an empty state would be wasted on the lone tetrahedra.
        option.cost_to_go = first_task ? first_task_value(s.rule, d, q, s.next, budget)
                                       : value_after(first, s.next, q, budget);
        option.dead_end = !(option.cost_to_go < kInfinity);
        out.push_back(option);
      }
    }
    std::sort(out.begin(), out.end(), [](const TaskOption& a, const TaskOption& b) {
      const auto key = [](const TaskOption& o) {
        return std::make_tuple(o.dead_end, o.dead_end ? 0.0 : o.total(), o.immediate, o.task.piece,
                               o.task.direction.index());
      };
      return key(a) < key(b);
    });
    // Ranked with the engines' mechanism charge (the fewest mechanisms first), shown as +infinity.
    for (TaskOption& option : out) {
      option.immediate = reported_cost(option.immediate);
      option.cost_to_go = reported_cost(option.cost_to_go);
    }
    return out;
  }
};

template <int W>
TaskAdvisor<W>::TaskAdvisor(const RuleTables<W>& rules, const LayeredStates<W>& backward,
                            const CostEvaluator& costs, const CostWeights& weights, int threads)
    : impl_(std::make_unique<Impl>(rules, backward, costs, weights, threads)) {}

template <int W>
TaskAdvisor<W>::~TaskAdvisor() = default;

template <int W>
std::optional<PlanViolation> TaskAdvisor<W>::find_violation(
    const std::vector<PlannedTask>& done) const {
  std::optional<PlanViolation> why;
  if (impl_->replay(done, &why)) return std::nullopt;
  return why;
}

template <int W>
bool TaskAdvisor<W>::complete(const std::vector<PlannedTask>& done) const {
  return impl_->position(done).state == impl_->rules.complete_state();
}

template <int W>
bool TaskAdvisor<W>::completable(const std::vector<PlannedTask>& done) const {
  return impl_->completable.can_complete(impl_->position(done).state);
}

template <int W>
std::vector<TaskOption> TaskAdvisor<W>::options(const std::vector<PlannedTask>& done,
                                                const Budget& budget) {
  return impl_->options(done, budget);
}

template <int W>
double TaskAdvisor<W>::cost_to_go(const std::vector<PlannedTask>& done, const Budget& budget) {
  if (complete(done)) return 0.0;
  const std::vector<TaskOption> ranked = options(done, budget);
  return ranked.empty() ? kInfinity : ranked.front().total();
}

template <int W>
std::vector<PlannedTask> TaskAdvisor<W>::optimal_completion(const std::vector<PlannedTask>& done,
                                                            const Budget& budget) {
  std::vector<PlannedTask> sequence = done;
  while (!complete(sequence)) {
    const std::vector<TaskOption> ranked = options(sequence, budget);
    if (ranked.empty() || ranked.front().dead_end) return {};
    sequence.push_back(ranked.front().task);
  }
  return {sequence.begin() + static_cast<std::ptrdiff_t>(done.size()), sequence.end()};
}

#define TRUSSPLAN_INSTANTIATE(W) template class TaskAdvisor<W>;
TRUSSPLAN_FOR_EACH_WORD_COUNT(TRUSSPLAN_INSTANTIATE)
#undef TRUSSPLAN_INSTANTIATE

}  // namespace trussplan
