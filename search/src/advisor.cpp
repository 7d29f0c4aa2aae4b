#include "trussplan/search/advisor.hpp"

#include <algorithm>
#include <map>
#include <memory>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "cost_to_go.hpp"
#include "first_piece_orbits.hpp"
#include "trussplan/search/repair.hpp"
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

  /// `b` nullptr: no backward set (past one state word), each value from a search.
  Impl(const RuleTables<W>& r, const LayeredStates<W>* b, const CostEvaluator& c,
       const CostWeights& w, int thread_count)
      : rules(r),
        backward(b),
        costs(c),
        weights(w),
        threads(thread_count),
        model(r, c, weights),
        completable(b != nullptr ? CompletionOracle<W>(r, *b) : CompletionOracle<W>(r)) {
    // Past one word every first task's value is a search of its own: one per orbit.
    if (weights.uses(CostTerm::Stability) || b == nullptr)
      orbits.emplace(rules, std::initializer_list<const TaskCostModel<W>*>{&model},
                     first_pieces(rules, PlanOptions{}));
    if (b == nullptr) {
      searches = std::make_unique<RestructurePlanner<W>>(rules, c, weights);
      return;
    }
    for (const auto& layer : backward->layers)
      held_bytes += layer.capacity() * sizeof(State);
    held_bytes += completable.memory_bytes();
  }

  const RuleTables<W>& rules;
  const LayeredStates<W>* backward;
  const CostEvaluator& costs;
  const CostWeights weights;  // the model refers to this copy
  int threads;
  TaskCostModel<W> model;
  // Past one state word: V(S, p) by A* from (S, p) on the lazy oracle, each value kept.
  std::unique_ptr<RestructurePlanner<W>> searches;
  struct SearchedPair {
    State state;
    int pose;
    bool operator==(const SearchedPair&) const = default;
  };
  struct SearchedPairHash {
    std::size_t operator()(const SearchedPair& k) const {
      return k.state.hash() ^ (static_cast<std::uint64_t>(k.pose + 1) * 0x9e3779b97f4a7c15ULL);
    }
  };
  /// A searched value, and the deadline it was searched under (none: no time limit).
  struct SearchedValue {
    CostToGoBounds value;
    std::optional<std::chrono::steady_clock::time_point> deadline;
  };
  std::unordered_map<SearchedPair, SearchedValue, SearchedPairHash> searched;
  // Within options(), past one word: a first pass collects the searches the menu needs (so
  // that each gets its share of the time), then the second runs them, `searches_left` to go.
  std::optional<std::unordered_set<SearchedPair, SearchedPairHash>> counting;
  std::size_t searches_left = 0;
  std::size_t searches_total = 0;
  ProgressObserver* progress = nullptr;  // told of each menu's searches past one word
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
  std::map<std::pair<int, int>, CostToGoBounds> first_task_values;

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
  CostToGoBounds first_task_value(int rule, int slot, int pose, const State& next,
                                  const Budget& budget) {
    const PieceId piece = rules.rule(rule).piece;
    if (!orbits)
      return value_after(piece, next, pose, budget, {piece}, planned_task(rules.rule(rule), slot));
    const auto key = std::make_pair(rule, slot);
    const auto found = first_task_values.find(key);
    if (found != first_task_values.end()) return found->second;
    const StateSymmetry<W>& g = orbits->to_representative(piece);
    const PieceId image = orbits->representative(piece);
    const int image_pose = TaskCostModel<W>::pose_image(g.map(), pose);
    const TaskRule<W>& image_rule = rules.rule(rule_for(State{}, image));
    const PlannedTask image_task{image, image_rule.role, Hour::from_index(image_pose % 6)};
    const CostToGoBounds value =
        value_after(image, g.image(next), image_pose, budget, {image}, image_task);
    // An unproven value (past one word) is kept by searched_value, to be searched again.
    if (!counting && value.proven()) first_task_values.emplace(key, value);
    return value;
  }

  /// V(next, pose) with `first` the first piece; +inf when `next` is no alive state. `pieces`:
  /// those of `next` in an installable order, the last one installed by `last`, at `pose`.
  CostToGoBounds value_after(PieceId first, const State& next, int pose, const Budget& budget,
                             const std::vector<PieceId>& pieces, const PlannedTask& last) {
    if (!completable.can_complete(next)) return {};
    if (searches) return searched_value(first, next, pose, budget, pieces, last);
    Table& t = table_for(first, budget);
    const typename AliveGraph<W>::Id id = t.graph.find(next);
    if (id == AliveGraph<W>::kAbsent) return {};
    const double value = t.values->value(id, pose);
    return {value, value};
  }

  /// V(next, pose) past one word: the optimum of a completion by installations alone after
  /// the task `last`, searched once for each (state, pose) and kept; where the search's share
  /// of the time ran out, its best completion and proven bound. Such a value is searched again
  /// by a later answer (a budget with a later deadline: a menu come back to), and keeps the
  /// better of each; within one answer it is searched once.
  CostToGoBounds searched_value(PieceId first, const State& next, int pose, const Budget& budget,
                                const std::vector<PieceId>& pieces, const PlannedTask& last) {
    const SearchedPair key{next, pose};
    const auto found = searched.find(key);
    if (found != searched.end() && !searched_again(found->second, budget))
      return found->second.value;
    if (counting) {
      counting->insert(key);
      return {};
    }
    const PlanResult r = searches->complete(pieces, last, first, next_share(budget));
    CostToGoBounds value;
    if (r.status == PlanStatus::Incomplete) {
      if (r.run_status != RunStatus::OutOfTime) throw AdvisorStopped(r.run_status);
      value = {r.upper_bound, r.lower_bound};
    } else if (r.status == PlanStatus::Optimal) {
      value = {r.objective, r.objective};
    }
    if (found != searched.end()) {
      value.best = std::min(value.best, found->second.value.best);
      value.bound = std::max(value.bound, found->second.value.bound);
    }
    searched.insert_or_assign(key, SearchedValue{value, budget.deadline});
    if (progress != nullptr) progress->advance(searched_this_menu());
    return value;
  }

  /// Whether a kept value is searched again under `budget`: unproven, and `budget` is a later
  /// answer's.
  static bool searched_again(const SearchedValue& kept, const Budget& budget) {
    return !kept.value.proven() && budget.deadline &&
           (!kept.deadline || *budget.deadline > *kept.deadline);
  }

  /// How many of the current menu's searches are done (searches_left counts those to run).
  std::uint64_t searched_this_menu() const { return searches_total - searches_left; }

  /// The time of one of the `searches_left` searches still to run: an equal part of what is
  /// left of `budget`'s, so that what a search does not use goes to those after it.
  Budget next_share(const Budget& budget) {
    Budget share = budget;
    const std::size_t parts = std::max<std::size_t>(searches_left, 1);
    if (searches_left > 0) --searches_left;
    if (budget.deadline) {
      const auto now = std::chrono::steady_clock::now();
      if (*budget.deadline > now) share.deadline = now + (*budget.deadline - now) / parts;
    }
    return share;
  }

  /// The pieces `done` installs, in its order.
  static std::vector<PieceId> pieces_of(const std::vector<PlannedTask>& done) {
    std::vector<PieceId> pieces;
    for (const PlannedTask& t : done)
      pieces.push_back(t.piece);
    return pieces;
  }

  /// An optimal completion of `done` past one word: one search (A* from the empty state, or a
  /// completion by installations alone after the last task), not a search per menu.
  AdvisedCompletion searched_completion(const std::vector<PlannedTask>& done,
                                        const Budget& budget) {
    const Position at = position(done);
    if (at.state == rules.complete_state() || !completable.can_complete(at.state)) return {};
    if (progress != nullptr) progress->begin("completion", 0);
    PlanResult r;
    if (done.empty()) {
      PlanOptions options;
      options.weights = weights;
      options.budget = budget;
      r = plan_assembly(rules, completable, costs, options);
    } else {
      r = searches->complete(pieces_of(done), done.back(), done.front().piece, budget);
    }
    if (progress != nullptr) progress->end();
    if (r.status == PlanStatus::Incomplete) {
      if (r.run_status != RunStatus::OutOfTime || r.tasks.empty()) {
        throw AdvisorStopped(r.run_status);
      }
      return {r.tasks, false};
    }
    return {r.status == PlanStatus::Optimal ? r.tasks : std::vector<PlannedTask>{}, true};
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
    // Past one word a value's search starts from the pieces in an installable order.
    const std::vector<PieceId> pieces = searches ? pieces_of(done) : std::vector<PieceId>{};
    const auto pieces_after = [&](int rule) {
      std::vector<PieceId> out = pieces;
      if (searches) out.push_back(rules.rule(rule).piece);
      return out;
    };
    const auto evaluate = [&](std::vector<TaskOption>* ranked) {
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
          const CostToGoBounds value =
              first_task ? first_task_value(s.rule, d, q, s.next, budget)
                         : value_after(first, s.next, q, budget, pieces_after(s.rule), option.task);
          option.cost_to_go = value.best;
          option.cost_to_go_bound = value.bound;
          option.dead_end = !(option.cost_to_go_bound < kInfinity);
          if (ranked != nullptr) ranked->push_back(option);
        }
      }
    };
    if (searches) {
      // The searches still to run, counted first so that each gets an equal share of the time.
      counting.emplace();
      evaluate(nullptr);
      searches_left = counting->size();
      counting.reset();
    }
    const std::size_t searches_to_run = searches_total = searches_left;
    if (progress != nullptr && searches_to_run > 0) progress->begin("cost-to-go", searches_to_run);
    evaluate(&out);
    if (progress != nullptr && searches_to_run > 0) progress->end();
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
      option.cost_to_go_bound = reported_cost(option.cost_to_go_bound);
    }
    return out;
  }
};

template <int W>
TaskAdvisor<W>::TaskAdvisor(const RuleTables<W>& rules, const LayeredStates<W>& backward,
                            const CostEvaluator& costs, const CostWeights& weights, int threads)
    : impl_(std::make_unique<Impl>(rules, &backward, costs, weights, threads)) {}

template <int W>
TaskAdvisor<W>::TaskAdvisor(const RuleTables<W>& rules, const CostEvaluator& costs,
                            const CostWeights& weights)
    : impl_(std::make_unique<Impl>(rules, nullptr, costs, weights, 1)) {}

template <int W>
TaskAdvisor<W>::~TaskAdvisor() = default;

template <int W>
void TaskAdvisor<W>::set_progress(ProgressObserver* progress) {
  impl_->progress = progress;
}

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
CostToGoBounds TaskAdvisor<W>::cost_to_go_bounds(const std::vector<PlannedTask>& done,
                                                 const Budget& budget) {
  if (complete(done)) return {0.0, 0.0};
  CostToGoBounds least;
  for (const TaskOption& o : options(done, budget)) {
    least.best = std::min(least.best, o.total());
    least.bound = std::min(least.bound, o.total_bound());
  }
  return least;
}

template <int W>
std::vector<PlannedTask> TaskAdvisor<W>::optimal_completion(const std::vector<PlannedTask>& done,
                                                            const Budget& budget) {
  AdvisedCompletion c = best_completion(done, budget);
  if (!c.proven) throw AdvisorStopped(RunStatus::OutOfTime);
  return std::move(c.tasks);
}

template <int W>
AdvisedCompletion TaskAdvisor<W>::best_completion(const std::vector<PlannedTask>& done,
                                                  const Budget& budget) {
  if (impl_->searches) return impl_->searched_completion(done, budget);
  std::vector<PlannedTask> sequence = done;
  while (!complete(sequence)) {
    const std::vector<TaskOption> ranked = options(sequence, budget);
    if (ranked.empty() || ranked.front().dead_end) return {};
    sequence.push_back(ranked.front().task);
  }
  return {{sequence.begin() + static_cast<std::ptrdiff_t>(done.size()), sequence.end()}, true};
}

#define TRUSSPLAN_INSTANTIATE(W) template class TaskAdvisor<W>;
TRUSSPLAN_FOR_EACH_WORD_COUNT(TRUSSPLAN_INSTANTIATE)
#undef TRUSSPLAN_INSTANTIATE

}  // namespace trussplan
