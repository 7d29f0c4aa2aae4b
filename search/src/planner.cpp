#include "trussplan/search/planner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "best_first_search.hpp"
#include "budget_poll.hpp"
#include "cost_to_go.hpp"
#include "first_piece_orbits.hpp"
#include "layered_closure.hpp"  // run_on_threads
#include "node_symmetry.hpp"
#include "plan_improvement.hpp"
#include "successor_frontier.hpp"
#include "trussplan/search/heuristics.hpp"
#include "trussplan/search/reference_rules.hpp"
#include "trussplan/search/state_graph.hpp"

namespace trussplan {

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::Optimal:
      return "optimal";
    case PlanStatus::Infeasible:
      return "infeasible";
    case PlanStatus::Feasible:
      return "feasible";
    case PlanStatus::DeadEnd:
      return "dead end";
    case PlanStatus::Incomplete:
      return "incomplete";
    case PlanStatus::Partial:
      return "partial";
  }
  return "?";
}

const char* to_string(PlanMethod method) {
  switch (method) {
    case PlanMethod::DynamicProgramming:
      return "dp";
    case PlanMethod::AStar:
      return "astar";
    case PlanMethod::Greedy:
      return "greedy";
  }
  return "?";
}

const char* to_string(TaskAction action) {
  return action == TaskAction::Install ? "install" : "remove";
}

const char* to_string(PlanKind kind) {
  switch (kind) {
    case PlanKind::Assembly:
      return "assembly";
    case PlanKind::Disassembly:
      return "disassembly";
    case PlanKind::Repair:
      return "repair";
    case PlanKind::Resume:
      return "resume";
  }
  return "?";
}

PieceId PlanScenario::fixture_of(const std::vector<PlannedTask>& tasks) const {
  if (fixture != kNone) return fixture;
  if (tasks.empty()) return kNone;
  if (kind == PlanKind::Assembly) return tasks.front().piece;
  if (kind == PlanKind::Disassembly) return tasks.back().piece;
  return kNone;
}

int PlanScenario::removals_before_install(const std::vector<PlannedTask>& tasks) {
  int k = 0;
  while (k < static_cast<int>(tasks.size()) &&
         tasks[static_cast<std::size_t>(k)].action == TaskAction::Remove)
    ++k;
  return k;
}

namespace {

/// The stability of what stands after each of `tasks` (0 where the task pays nothing, being
/// first, or nothing stands), analysed in parallel: each thread replays the whole plan (a table
/// update a task) and analyses every threads-th step, so that the large late structures are
/// shared out. The analyses were 26 s of an 18-ring plan's report.
std::vector<double> step_deflections(const Structure& structure, const CostEvaluator& costs,
                                     const std::vector<PlannedTask>& tasks,
                                     const PlanScenario& scenario, const std::vector<NodeId>& fixed,
                                     std::uint64_t* stability_analyses) {
  std::vector<double> deflection(tasks.size(), 0.0);
  const std::size_t threads = report_threads(tasks.size());
  std::atomic<std::uint64_t> analysed{0};
  detail::run_on_threads(static_cast<int>(threads), [&](int thread) {
    AssemblyReplay replay(structure);
    for (PieceId p : scenario.start)
      replay.install(p);
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      const PlannedTask& t = tasks[k];
      if (t.action == TaskAction::Install) {
        replay.install(t.piece);
      } else {
        replay.remove(t.piece);
      }
      const bool pays = k > 0 || scenario.previous.has_value();
      if (k % threads != static_cast<std::size_t>(thread) || !pays || replay.empty()) continue;
      deflection[k] = costs.stability(replay.present_struts(), fixed).cost();
      analysed.fetch_add(1, std::memory_order_relaxed);
    }
  });
  if (stability_analyses != nullptr) *stability_analyses += analysed.load();
  return deflection;
}

}  // namespace

std::size_t report_threads(std::size_t tasks) {
  const std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
  return std::clamp<std::size_t>(tasks / 64, 1, cores);
}

std::vector<CostVector> task_cost_breakdown(const Structure& structure, const CostEvaluator& costs,
                                            const std::vector<PlannedTask>& tasks,
                                            const PlanScenario& scenario,
                                            std::uint64_t* stability_analyses) {
  std::vector<CostVector> out(tasks.size(), CostVector{});
  if (tasks.empty()) return out;
  AssemblyReplay replay(structure);
  for (PieceId p : scenario.start)
    replay.install(p);
  const PieceId fixture = scenario.fixture_of(tasks);
  static const std::vector<NodeId> kNoNodes;
  const std::vector<NodeId>& fixed = fixture == kNone ? kNoNodes : structure.piece(fixture).nodes;
  const std::vector<double> deflection =
      step_deflections(structure, costs, tasks, scenario, fixed, stability_analyses);
  std::optional<PlannedTask> before = scenario.previous;
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const PlannedTask& t = tasks[k];
    const double inertia = costs.structure_inertia(replay.present_struts());
    int moved = 0;
    if (t.action == TaskAction::Install) {
      moved = static_cast<int>(replay.struts_added_by(t.piece).size());
      replay.install(t.piece);
    } else {
      replay.remove(t.piece);
      moved = static_cast<int>(replay.struts_added_by(t.piece).size());
    }
    if (before) {
      // Nothing left standing cannot deflect (step_deflections leaves it 0).
      out[k] = costs.task_costs({structure.piece(before->piece).cell, before->direction},
                                {structure.piece(t.piece).cell, t.direction}, moved, inertia,
                                deflection[k]);
    }
    before = t;
  }
  return out;
}

CostVector replacement_costs(const CostEvaluator& costs, const PlanScenario& scenario) {
  CostVector v{};
  if (scenario.kind == PlanKind::Repair) v[index_of(CostTerm::Time)] = costs.install_time(2);
  return v;
}

namespace {

using namespace detail;

// ---------------------------------------------------------------------------------------------
// Budgets: every engine polls them every kPollInterval units of work (budget_poll.hpp). After a
// stop the engines still complete a plan greedily (below) for the upper bound; that extra work is
// capped by kCompletionSeconds (best_first_search.hpp) so that a stopped run reports by its
// deadline.

/// Dives after this many expansions also run a beam of kBeamWidth plans (planner dives); from an
/// eighth of them a narrower one, kBeamWidth / 8 plans, doubling with the expansions.
constexpr std::uint64_t kBeamAfter = std::uint64_t{1} << 16;
constexpr std::size_t kBeamWidth = 64;

/// The width of the beam a dive runs after `expansions` expansions; 0 for none.
std::size_t beam_width(std::uint64_t expansions) {
  std::size_t width = kBeamWidth;
  for (std::uint64_t at = kBeamAfter; at > expansions && width > 0; at /= 2)
    width /= 2;
  return width >= kBeamWidth / 8 ? width : 0;
}

/// What the completion oracle holds while an engine runs, with the backward enumeration behind it
/// (both are kept to the end).
template <int W>
std::size_t oracle_bytes(const CompletionOracle<W>& oracle) {
  std::size_t bytes = oracle.memory_bytes();
  if (const LayeredStates<W>* backward = oracle.backward()) {
    for (const auto& layer : backward->layers)
      bytes += layer.capacity() * sizeof(Bits<W>);
  }
  return bytes;
}

// ---------------------------------------------------------------------------------------------
// Greedy completion: the cheapest next task, but only into states `completable` accepts (states
// from which the truss can still be completed), so it never walks into a dead end; it can fail
// only where the facility's travel limits leave no reachable pose. This is how a stopped engine
// turns what it has into a feasible plan: its cost is an upper bound on the optimum.

/// The greedy preference (docs/model.md section 8): the cheapest next task from `s` after a task at
/// `pose` (not the empty state) into a state `accept` takes, with `fixture` the first piece; rule
/// -1 when there is none. Ties go to the first found, so the choice is deterministic. `accept` is
/// asked in order of cost, only until one state passes: with the lazy oracle each answer can be a
/// search.
template <int W>
struct GreedyStep {
  double cost = kInfinity;
  double rank = kInfinity;  // cost plus the look-ahead's bound on the rest
  int rule = -1;
  int slot = -1;
  Bits<W> next{};
};

/// The greedy preference looks no further than the next task.
struct NoLookahead {
  template <typename State>
  double operator()(const State&, int, int, const std::vector<std::uint64_t>&) const {
    return 0.0;
  }
};

/// A dive's preference: the next task's cost plus the admissible bound on the rest after it.
template <int W>
struct BoundLookahead {
  const RemainingCostBound<W>& bound;
  TaskCostModel<W>& model;
  double operator()(const Bits<W>& next, int pose, int rule,
                    const std::vector<std::uint64_t>& present) const {
    return bound.lower_bound(next, pose, model.inertia(next), model.missing_after(present, rule));
  }
};

template <int W, typename Accept, typename Lookahead = NoLookahead>
GreedyStep<W> cheapest_next_task(const RuleTables<W>& rules, TaskCostModel<W>& model,
                                 const SuccessorFrontier<W>& successors, int pose, PieceId fixture,
                                 const Accept& accept, const Lookahead& lookahead = {}) {
  const Bits<W>& s = successors.state();
  const double inertia = model.inertia(s);
  const std::vector<std::uint64_t> present = model.present(s);
  std::vector<GreedyStep<W>> candidates;  // each successor at its best reachable direction
  successors.for_each_successor([&](int rule_index, const Bits<W>& next, unsigned dirs) {
    const TaskRule<W>& r = rules.rule(rule_index);
    const double paid =
        model.install(model.struts_added(present, rule_index)) + model.stability(next, fixture);
    GreedyStep<W> best;
    for (int d = 0; d < r.direction_count; ++d) {
      if (!(dirs & (1u << d))) continue;
      const int q = model.pose_of(rule_index, d);
      if (!model.reachable(q)) continue;
      const double c = paid + model.motion(pose, q, inertia);
      const double rank = c + lookahead(next, q, rule_index, present);
      if (rank < best.rank) best = {c, rank, rule_index, d, next};
    }
    if (best.rule >= 0) candidates.push_back(best);
  });
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const GreedyStep<W>& a, const GreedyStep<W>& b) { return a.rank < b.rank; });
  for (const GreedyStep<W>& c : candidates) {
    if (accept(c.next)) return c;
  }
  return {};
}

/// Appends to `tasks` the greedy completion from state `s` after a task at `pose` (not the empty
/// state), with `fixture` the first piece (it matters only to the stability term); returns its
/// cost, +infinity when it found no way on or was still short of the goal at `give_up`.
template <int W, typename Completable, typename Lookahead = NoLookahead>
double complete_greedily(
    const RuleTables<W>& rules, TaskCostModel<W>& model, const Completable& completable,
    const Bits<W>& s, int pose, PieceId fixture, std::vector<PlannedTask>& tasks,
    const Lookahead& lookahead = {},
    std::chrono::steady_clock::time_point give_up = std::chrono::steady_clock::time_point::max()) {
  double total = 0.0;
  SuccessorFrontier<W> successors(rules, s);
  while (successors.state() != rules.complete_state()) {
    if (std::chrono::steady_clock::now() > give_up) return kInfinity;
    const GreedyStep<W> pick =
        cheapest_next_task(rules, model, successors, pose, fixture, completable, lookahead);
    if (pick.rule < 0) return kInfinity;
    tasks.push_back(planned_task(rules.rule(pick.rule), pick.slot));
    total += pick.cost;
    pose = model.pose_of(pick.rule, pick.slot);
    successors.install(pick.rule, pick.next);
  }
  return total;
}

/// The best greedy completion from the empty state over the first pieces `firsts` and each of
/// their reachable first directions (the first task pays nothing). Gives up trying further first
/// tasks once `until` has passed (the first one is always tried), and a completion still short
/// of the goal at `give_up`.
template <int W, typename Completable, typename Lookahead = NoLookahead>
Completion complete_from_empty(
    const RuleTables<W>& rules, TaskCostModel<W>& model, const Completable& completable,
    const std::vector<PieceId>& firsts, std::chrono::steady_clock::time_point until,
    const Lookahead& lookahead = {},
    std::chrono::steady_clock::time_point give_up = std::chrono::steady_clock::time_point::max()) {
  Completion best;
  bool tried = false;
  for (PieceId first : firsts) {
    for (int r = 0; r < static_cast<int>(rules.rules().size()); ++r) {
      const TaskRule<W>& rule = rules.rule(r);
      if (rule.piece != first || !rule.required.none() || rule.role == TaskRole::SecondHalf) {
        continue;
      }
      if (!completable(rule.adds)) continue;
      for (int d = 0; d < rule.direction_count; ++d) {
        const int q = model.pose_of(r, d);
        if (!model.reachable(q)) continue;
        if (tried && std::chrono::steady_clock::now() > until) return best;
        tried = true;
        std::vector<PlannedTask> tasks = {planned_task(rule, d)};
        const double cost = complete_greedily(rules, model, completable, rule.adds, q, first, tasks,
                                              lookahead, give_up);
        if (cost < best.cost) best = {std::move(tasks), cost};
      }
    }
  }
  return best;
}

/// The first pieces an engine tries: the one asked for; with stability, where the first piece is
/// the fixture, one per orbit of the symmetries that keep the cost (first_piece_orbits.hpp);
/// otherwise every one.
template <int W>
std::vector<PieceId> planned_first_pieces(const RuleTables<W>& rules, const TaskCostModel<W>& model,
                                          const PlanOptions& options) {
  std::vector<PieceId> firsts = first_pieces(rules, options);
  if (options.first_piece || !options.weights.uses(CostTerm::Stability)) return firsts;
  return FirstPieceOrbits<W>(rules, {&model}, firsts).representatives();
}

/// A lower bound on the optimum from the empty state: the first task pays nothing, so the optimum
/// is at least the least admissible bound on the rest after any allowed first task.
template <int W>
double lower_bound_from_empty(const RuleTables<W>& rules, const CostEvaluator& costs,
                              TaskCostModel<W>& model, const PlanOptions& options) {
  const RemainingCostBound<W> heuristic(rules, costs, options.weights, options.threads);
  const std::vector<std::uint64_t> none = model.present(Bits<W>{});
  double bound = kInfinity;
  for (PieceId first : first_pieces(rules, options)) {
    for (int r = 0; r < static_cast<int>(rules.rules().size()); ++r) {
      const TaskRule<W>& rule = rules.rule(r);
      if (rule.piece != first || !rule.required.none() || rule.role == TaskRole::SecondHalf) {
        continue;
      }
      const double inertia = model.inertia(rule.adds);
      const int missing = model.missing_after(none, r);
      for (int d = 0; d < rule.direction_count; ++d) {
        const int q = model.pose_of(r, d);
        if (!model.reachable(q)) continue;
        bound = std::min(bound, heuristic.lower_bound(rule.adds, q, inertia, missing));
      }
    }
  }
  return bound == kInfinity ? 0.0 : bound;
}

/// What a stopped engine's last completions may spend: kCompletionSeconds from now, whatever
/// stopped it (an interrupt included), so that the oracle answers them exactly again; within
/// the resident-memory cap of the stopped run.
template <int W>
std::chrono::steady_clock::time_point start_completions(CompletionOracle<W>& oracle,
                                                        const Budget& stopped) {
  const Budget completing = completion_budget(stopped);
  oracle.set_budget(completing);
  return *completing.deadline;
}

/// How long a stopped A* improves its best plan (plan_improvement.hpp): half the completions'
/// time, and a share of a time limit on top (its reorders took 0.35 s on the 3-ring's plans under
/// energy and 1.3 s on the 4-ring's), reserved before the completions so the limit still holds.
constexpr double kImprovementShare = 0.02;
constexpr double kMostImprovementSeconds = 5.0;
double improvement_seconds(const Budget& caller, std::chrono::steady_clock::time_point start) {
  double share = 0.0;
  if (caller.deadline) {
    const double limit = std::chrono::duration<double>(*caller.deadline - start).count();
    share = std::clamp(kImprovementShare * limit, 0.0, kMostImprovementSeconds);
  }
  return kCompletionSeconds / 2 + share;
}

/// Fills in an Incomplete result from the best plan found (`plan`, possibly none) and the proven
/// lower bound.
void finish_incomplete(PlanResult& result, Completion plan, double lower_bound) {
  result.status = PlanStatus::Incomplete;
  result.tasks = std::move(plan.tasks);
  result.objective = result.upper_bound = plan.cost;
  if (result.objective == kInfinity) result.tasks.clear();
  result.lower_bound = std::min(lower_bound, result.upper_bound);
}

// ---------------------------------------------------------------------------------------------
// Dynamic programming over the alive graph: the cost-to-go table (cost_to_go.hpp), then the
// cheapest first task (it pays nothing) and the argmins forward from it.

template <int W>
struct DpOutcome {
  double value = kInfinity;
  std::vector<PlannedTask> tasks;
  std::uint64_t values = 0;
  std::size_t bytes = 0;  // the peak counted against the budget
};

/// `held_bytes`: what the caller holds besides the graph (the backward enumeration).
template <int W>
DpOutcome<W> dp_on_graph(const RuleTables<W>& rules, const AliveGraph<W>& g,
                         TaskCostModel<W>& model, PieceId first, const Budget& budget,
                         std::size_t held_bytes, int threads, RunStatus& run_status) {
  using Candidate = typename CostToGoTable<W>::Candidate;
  DpOutcome<W> out;
  if (!g.feasible()) return out;
  CostToGoTable<W> table(rules, g, model, first);
  run_status = table.build(budget, held_bytes, threads);
  out.values = table.values_computed();
  out.bytes = table.bytes();
  if (run_status != RunStatus::Complete) return out;
  std::vector<Candidate> candidates;
  table.gather(g.source(), true, candidates);
  const Candidate* best = nullptr;
  for (const Candidate& c : candidates) {
    if (best == nullptr || c.rest < best->rest) best = &c;
  }
  if (best == nullptr) return out;
  out.value = best->rest;
  Candidate step = *best;
  while (true) {
    out.tasks.push_back(planned_task(rules.rule(step.rule), step.slot));
    if (step.target == g.goal()) break;
    table.gather(step.target, false, candidates);
    const double inertia = model.inertia(g.state(step.target));
    const Candidate* pick = nullptr;
    double pick_value = kInfinity;
    for (const Candidate& c : candidates) {
      const double v = model.motion(step.pose, c.pose, inertia) + c.rest;
      if (v < pick_value) {
        pick_value = v;
        pick = &c;
      }
    }
    step = *pick;
  }
  return out;
}

template <int W>
PlanResult plan_dp(const RuleTables<W>& rules, CompletionOracle<W>& oracle,
                   const CostEvaluator& costs, const PlanOptions& options) {
  PlanResult result;
  result.method = "dp";
  TaskCostModel<W> model(rules, costs, options.weights);
  // The stability term depends on the first piece (the fixture): then one DP per first piece.
  std::vector<std::optional<PieceId>> runs;
  if (options.weights.uses(CostTerm::Stability) && !options.first_piece) {
    for (PieceId p : planned_first_pieces(rules, model, options))
      runs.push_back(p);
  } else {
    runs.push_back(options.first_piece);
  }
  double best = kInfinity;
  Completion partial;  // on a budget stop: the best plan found
  for (const auto& first : runs) {
    const AliveGraph<W> g =
        AliveGraph<W>::build(rules, oracle, first, options.budget, model.memo_bytes());
    const std::size_t held = oracle_bytes(oracle);
    result.stats.alive_states = std::max<std::uint64_t>(result.stats.alive_states, g.size());
    RunStatus status = g.status();
    // Without stability the fixture never matters; with it, `first` is set.
    const PieceId fixture = first.value_or(kNone);
    DpOutcome<W> o;
    if (status == RunStatus::Complete)
      o = dp_on_graph(rules, g, model, fixture == kNone ? 0 : fixture, options.budget, held,
                      options.threads, status);
    result.stats.states_expanded += o.values;
    result.stats.memory_bytes = std::max(result.stats.memory_bytes, std::max(o.bytes, held));
    if (status != RunStatus::Complete) {
      result.run_status = status;
      // The plans of the first pieces done so far, or a greedy completion.
      partial = {result.tasks, best};
      const auto until = start_completions(oracle, options.budget);
      const auto completable = [&oracle](const Bits<W>& s) { return oracle.can_complete(s); };
      Completion c = complete_from_empty(
          rules, model, completable,
          first ? std::vector<PieceId>{*first} : first_pieces(rules, options), until);
      if (c.cost < partial.cost) partial = std::move(c);
      partial = PlanImprover<W>(rules, model).improve(partial, until);
      break;
    }
    if (o.value < best) {
      best = o.value;
      result.tasks = o.tasks;
    }
  }
  result.stats.stability_analyses = model.analyses();
  result.stats.memory_bytes += model.memo_bytes();  // the memo outlives each run
  if (result.run_status != RunStatus::Complete) {
    finish_incomplete(result, std::move(partial),
                      lower_bound_from_empty(rules, costs, model, options));
    return result;
  }
  result.status = best < kInfinity ? PlanStatus::Optimal : PlanStatus::Infeasible;
  result.objective = result.lower_bound = result.upper_bound = best;
  return result;
}

// ---------------------------------------------------------------------------------------------
// A*: nodes (state, pose of the last task, first piece when stability counts), successors only
// into states that may still be completed, heuristic from heuristics.hpp, on the shared engine
// (best_first_search.hpp).

/// The symmetries A* folds its nodes by: those that keep the weighted terms, unless the options
/// say not to or the stability term counts (its nodes carry the first piece, which a fold would
/// have to map too; the first pieces' orbits serve it instead).
template <int W>
std::vector<Symmetry> folded_symmetries(const RuleTables<W>& rules, const TaskCostModel<W>& model,
                                        const PlanOptions& options) {
  if (!options.fold_symmetries || options.weights.uses(CostTerm::Stability))
    return {vertical_symmetries(rules.structure()).front()};  // the identity
  return cost_keeping_symmetries(rules, {&model});
}

/// The assembly side of the search: a node's successors, the goal, dives.
template <int W>
class AssemblySearch {
 public:
  using State = Bits<W>;
  using Search = BestFirstSearch<W>;
  using Node = typename Search::Node;
  using Id = typename Search::Id;

  AssemblySearch(const RuleTables<W>& rules, CompletionOracle<W>& oracle, TaskCostModel<W>& model,
                 const RemainingCostBound<W>& heuristic, const PlanOptions& options, Search& search)
      : rules_(rules),
        oracle_(oracle),
        model_(model),
        heuristic_(heuristic),
        options_(options),
        search_(search),
        symmetry_(rules, folded_symmetries(rules, model, options)),
        fixture_matters_(options.weights.uses(CostTerm::Stability)),
        firsts_(planned_first_pieces(rules, model, options)),
        first_allowed_(rules.structure().pieces().size(), 0) {
    for (const PieceId p : firsts_)
      first_allowed_[static_cast<std::size_t>(p)] = 1;
  }

  bool is_goal(const Node&, const State& s) const { return s == rules_.complete_state(); }
  std::size_t memory_bytes() const { return oracle_bytes(oracle_) + model_.memo_bytes(); }
  RunStatus status() const { return oracle_.status(); }

  void expand(Id id, const Node& node, const State& s) {
    const bool first_task = s.none();
    const double inertia = first_task ? 0.0 : model_.inertia(s);
    const std::vector<std::uint64_t> present = model_.present(s);
    oracle_.prepare(s, successors_of_);
    symmetry_.images(s, images_);
    rules_.for_each_successor(s, [&](int rule_index, const State& next, unsigned dirs) {
      const TaskRule<W>& r = rules_.rule(rule_index);
      if (first_task && !first_allowed_[static_cast<std::size_t>(r.piece)]) return;
      if (!oracle_.may_complete_after(successors_of_, next, rule_index)) return;
      const std::int32_t first = fixture_matters_ ? (first_task ? r.piece : node.tag) : -1;
      const double paid = first_task ? 0.0
                                     : model_.install(model_.struts_added(present, rule_index)) +
                                           model_.stability(next, first);
      const int missing = model_.missing_after(present, rule_index);
      const double next_inertia = model_.inertia(next);
      // Filed as the least image of (next, pose); h is taken on the node as reached, which the
      // symmetry maps onto the filed one at the same cost to go.
      const auto least = symmetry_.successor(images_, rule_index);
      const auto file = [&](const State&, int q) {
        const auto [pose, frame] = symmetry_.pose(least.symmetries, q);
        return Filed<W>{least.state, pose, frame};
      };
      offer_task(
          search_, model_, r, rule_index, id, node, next, dirs, paid, inertia, first, next.count(),
          [&](int q) { return heuristic_.lower_bound(next, q, next_inertia, missing); }, file);
    });
  }

  /// The node's path completed greedily, each step the least cost plus bound on the rest (until:
  /// from the empty state, the time after which no further first task is tried), and by a beam
  /// that stops, with no plan, at `until` or the search's deadline, whichever is later.
  Completion dive(Id id, std::chrono::steady_clock::time_point until = {}) {
    const Node& node = search_.node(id);
    const BoundLookahead<W> lookahead{heuristic_, model_};
    // Both rankings, the better kept: with the bound's look-ahead the dives found the rotation
    // optima; adding the plain cheapest next task cut the 3-ring's translation plan after 20 s
    // from 46.2 to 38.2 m, where the bound is weak. Dives are few (after 1, 2, 4, ... expansions).
    // The plain one goes first: without a plan in hand a dive runs to its end whatever the time,
    // and the look-ahead asks the bound of every candidate step, seconds a dive on a large truss
    // (the 10-ring under translation: 8 s, against a time limit of 2). With the plain plan in
    // hand the look-ahead gives up at the deadline.
    const auto give_up_with = [&](double plain) {
      return plain < kInfinity ? search_.dive_ends(until) : search_.dive_gives_up(until);
    };
    if (node.pose < 0) {
      const auto from_empty = [&](const auto& ranking, auto give_up) {
        Completion c;
        test_then_prove(
            [&](bool tested) {
              return accepting(tested, [&](const auto& accept) {
                c = complete_from_empty(rules_, model_, accept, firsts_, until, ranking, give_up);
                return c.cost;
              });
            },
            give_up);
        return c;
      };
      Completion plain = from_empty(NoLookahead{}, search_.dive_gives_up(until));
      Completion ahead = from_empty(lookahead, give_up_with(plain.cost));
      return ahead.cost <= plain.cost ? ahead : plain;
    }
    // The completions are found in the node's frame and mapped to the real one.
    const RealPath path = real_path(id);
    const PieceId fixture =
        node.tag >= 0 ? node.tag
                      : symmetry_.image(symmetry_.inverse(path.frame), path.tasks.front()).piece;
    const auto from_node = [&](std::vector<PlannedTask>& rest, const auto& ranking, auto give_up) {
      return test_then_prove(
          [&](bool tested) {
            return accepting(tested, [&](const auto& accept) {
              rest.clear();
              return complete_greedily(rules_, model_, accept, search_.state(id), node.pose,
                                       fixture, rest, ranking, give_up);
            });
          },
          give_up);
    };
    std::vector<PlannedTask> ahead_rest;
    std::vector<PlannedTask> plain_rest;
    const double plain = from_node(plain_rest, NoLookahead{}, search_.dive_gives_up(until));
    const double ahead = from_node(ahead_rest, lookahead, give_up_with(plain));
    Completion best = plain < ahead ? completed(symmetry_, path, node.g + plain, plain_rest)
                                    : completed(symmetry_, path, node.g + ahead, ahead_rest);
    // A long search's greedy dives stray where the bound is weak (the 3-ring under translation
    // after 20 s: greedy dives 30-35 m, beams of 16 plans 28.9 m and of 64, 25.8 m); its dives
    // are rare enough to afford a beam.
    if (const std::size_t width = beam_width(search_.expansions()); width > 0) {
      Completion beam = beam_dive(id, path, fixture, width, search_.dive_ends(until));
      if (beam.cost < best.cost) best = std::move(beam);
    }
    return best;
  }

  /// `dive(accept)` with `accept` the completion oracle's answer, tested or proven.
  template <typename Dive>
  double accepting(bool tested, Dive&& dive) {
    if (tested) return dive([this](const State& s) { return oracle_.may_complete(s); });
    return dive([this](const State& s) { return oracle_.can_complete(s); });
  }

  /// The node's path completed by a beam of `width` partial plans, task by task (every plan
  /// in a beam has done as many tasks), each ranked by its cost plus the bound on the rest and
  /// kept only if its state can still be completed; `path` is the real path to the node. None if
  /// it is still short of the goal at `until` (BestFirstSearch::dive_ends).
  Completion beam_dive(Id id, const RealPath& path, PieceId fixture, std::size_t width,
                       std::chrono::steady_clock::time_point until) {
    struct Entry {
      State state;
      int pose;
      double g;
      std::int32_t parent;  // in the layer before
      std::int32_t rule;
      int slot;
    };
    struct Candidate {
      double rank;
      Entry entry;
    };
    const Node& node = search_.node(id);
    std::vector<std::vector<Entry>> layers{
        {Entry{search_.state(id), node.pose, node.g, -1, -1, -1}}};
    std::vector<Candidate> candidates;
    while (layers.back().front().state != rules_.complete_state()) {
      if (std::chrono::steady_clock::now() > until) return {};
      const std::vector<Entry>& layer = layers.back();
      candidates.clear();
      for (std::size_t k = 0; k < layer.size(); ++k) {
        const Entry& e = layer[k];
        const double inertia = model_.inertia(e.state);
        const std::vector<std::uint64_t> present = model_.present(e.state);
        rules_.for_each_successor(e.state, [&](int rule_index, const State& next, unsigned dirs) {
          const TaskRule<W>& r = rules_.rule(rule_index);
          const double paid = model_.install(model_.struts_added(present, rule_index)) +
                              model_.stability(next, fixture);
          const int missing = model_.missing_after(present, rule_index);
          const double next_inertia = model_.inertia(next);
          for (int d = 0; d < r.direction_count; ++d) {
            const int q = model_.pose_of(rule_index, d);
            if (!(dirs & (1u << d)) || !model_.reachable(q)) continue;
            const double g = e.g + paid + model_.motion(e.pose, q, inertia);
            const double rank = g + heuristic_.lower_bound(next, q, next_inertia, missing);
            candidates.push_back(
                {rank, Entry{next, q, g, static_cast<std::int32_t>(k), rule_index, d}});
          }
        });
      }
      std::stable_sort(candidates.begin(), candidates.end(),
                       [](const Candidate& a, const Candidate& b) { return a.rank < b.rank; });
      std::vector<Entry> kept;
      for (const Candidate& c : candidates) {
        if (kept.size() == width) break;
        const bool seen = std::any_of(kept.begin(), kept.end(), [&](const Entry& e) {
          return e.pose == c.entry.pose && e.state == c.entry.state;
        });
        if (seen || c.rank == kInfinity || !oracle_.can_complete(c.entry.state)) continue;
        kept.push_back(c.entry);
      }
      if (kept.empty()) return {};
      layers.push_back(std::move(kept));
    }
    const std::vector<Entry>& last = layers.back();
    std::size_t at = static_cast<std::size_t>(
        std::min_element(last.begin(), last.end(),
                         [](const Entry& a, const Entry& b) { return a.g < b.g; }) -
        last.begin());
    const double cost = last[at].g;
    std::vector<PlannedTask> rest;
    for (std::size_t l = layers.size() - 1; l > 0; --l) {
      const Entry& e = layers[l][at];
      rest.push_back(planned_task(rules_.rule(e.rule), e.slot));
      at = static_cast<std::size_t>(e.parent);
    }
    std::reverse(rest.begin(), rest.end());
    return completed(symmetry_, path, cost, rest);
  }

  RealPath real_path(Id id) const {
    return detail::real_path(search_, symmetry_, id, [this](const Node& n) {
      return std::optional<PlannedTask>(planned_task(rules_.rule(n.rule), n.slot));
    });
  }
  std::vector<PlannedTask> tasks_to(Id id) const { return real_path(id).tasks; }

 private:
  const RuleTables<W>& rules_;
  CompletionOracle<W>& oracle_;
  TaskCostModel<W>& model_;
  const RemainingCostBound<W>& heuristic_;
  const PlanOptions& options_;
  Search& search_;
  NodeSymmetry<W> symmetry_;
  typename NodeSymmetry<W>::Images images_;  // the expanded state's
  bool fixture_matters_;
  std::vector<PieceId> firsts_;
  std::vector<char> first_allowed_;                      // by piece
  typename CompletionOracle<W>::Context successors_of_;  // the expanded state's, for the oracle
};

template <int W>
PlanResult plan_astar(const RuleTables<W>& rules, CompletionOracle<W>& oracle,
                      const CostEvaluator& costs, const PlanOptions& options,
                      double improvement_seconds) {
  PlanResult result;
  result.method = "astar";
  const auto infeasible = [&result] {
    result.status = PlanStatus::Infeasible;
    result.objective = result.lower_bound = result.upper_bound = kInfinity;
    return result;
  };
  if (!oracle.lazy() && !oracle.can_complete(Bits<W>{})) return infeasible();
  TaskCostModel<W> model(rules, costs, options.weights);
  const RemainingCostBound<W> heuristic(rules, costs, options.weights, options.threads);
  // Sized from the completable states up front where they are known: growing (rehashing,
  // first-touch page faults) was a third of the search time on the NASA truss.
  BestFirstSearch<W> search(StateCodec<W>(rules),
                            oracle.backward() != nullptr ? oracle.known_completable() : 1 << 16,
                            successor_bound(rules), options.budget);
  AssemblySearch<W> assembly(rules, oracle, model, heuristic, options, search);
  search.offer(Bits<W>{}, -1, -1, 0.0, {}, 0, [] { return 0.0; });
  std::uint64_t first_dive = 1;
  if (oracle.lazy()) {
    // Without the backward set, proving the empty state completable is a search through a
    // whole assembly (8 s of the 18-ring's first plan), and the root's dive (the first node
    // offered, id 0) is a plan, which proves it too. So the root is dived first, and the proof
    // asked only when that dive found none.
    Completion root = assembly.dive(0);
    if (!(root.cost < kInfinity) && !oracle.can_complete(Bits<W>{})) return infeasible();
    search.offer_plan(std::move(root));
    first_dive = 2;
  }
  const auto outcome = search.run(assembly, options.budget, first_dive);
  result.stats.states_expanded = search.expansions();
  result.stats.states_generated = search.generated();
  result.stats.memory_bytes = search.memory_bytes() + assembly.memory_bytes();
  if (outcome.run_status != RunStatus::Complete) {
    // The best plan so far: the incumbent improved, or a dive from one of the best open nodes.
    // The improvement has the first half of the completions' time: a dive on a large truss can
    // run to their end.
    result.run_status = outcome.run_status;
    const double improving =
        outcome.run_status == RunStatus::Interrupted ? kCompletionSeconds / 2 : improvement_seconds;
    search.offer_plan(
        PlanImprover<W>(rules, model)
            .improve(search.incumbent(), std::chrono::steady_clock::now() + seconds(improving)));
    const auto until = start_completions(oracle, options.budget);
    search.complete_best_open(until, [&](auto id) { return assembly.dive(id, until); });
    result.stats.stability_analyses = model.analyses();
    finish_incomplete(result, std::move(search.incumbent()), outcome.lower_bound);
    return result;
  }
  result.stats.stability_analyses = model.analyses();
  if (outcome.goal >= 0) {
    result.tasks = assembly.tasks_to(outcome.goal);
  } else if (search.incumbent().cost < kInfinity) {
    result.tasks = std::move(search.incumbent().tasks);
  } else {
    result.status = PlanStatus::Infeasible;
    result.objective = result.lower_bound = result.upper_bound = kInfinity;
    return result;
  }
  result.status = PlanStatus::Optimal;
  result.objective = result.lower_bound = result.upper_bound = outcome.lower_bound;
  return result;
}

// ---------------------------------------------------------------------------------------------
// Greedy: the interactive planner's preference (docs/model.md section 8), the cheapest next
// feasible task, no look-ahead. With the first piece free, every first piece is tried and the best
// complete run kept.

template <int W>
PlanResult plan_greedy(const RuleTables<W>& rules, CompletionOracle<W>& oracle,
                       const CostEvaluator& costs, const PlanOptions& options) {
  using State = Bits<W>;
  PlanResult result;
  result.method = "greedy";
  result.status = PlanStatus::DeadEnd;
  TaskCostModel<W> model(rules, costs, options.weights);
  double best = kInfinity;
  int longest = -1;
  for (PieceId first : first_pieces(rules, options)) {
    if (result.run_status != RunStatus::Complete) break;
    std::vector<PlannedTask> tasks;
    State s{};
    int pose = -1;
    double total = 0.0;
    int dead_after = -1;
    // The first task: the first piece, from its first direction the facility reaches (it pays
    // nothing); a piece with none cannot start a plan.
    for (int r = 0; r < static_cast<int>(rules.rules().size()) && pose < 0; ++r) {
      const TaskRule<W>& rule = rules.rule(r);
      if (rule.piece != first || rule.role == TaskRole::SecondHalf) continue;
      for (int d = 0; d < rule.direction_count; ++d) {
        if (!model.reachable(model.pose_of(r, d))) continue;
        tasks.push_back(planned_task(rule, d));
        pose = model.pose_of(r, d);
        s = rule.adds;
        break;
      }
    }
    if (pose < 0) continue;
    if (!oracle.can_complete(s)) dead_after = 1;
    SuccessorFrontier<W> successors(rules, s);
    while (successors.state() != rules.complete_state()) {
      // A step can pay one stability analysis per successor: poll every step.
      if ((result.run_status = budget_status(
               options.budget, oracle_bytes(oracle) + model.memo_bytes(), oracle.status())) !=
          RunStatus::Complete) {
        break;
      }
      const GreedyStep<W> pick = cheapest_next_task(rules, model, successors, pose, first,
                                                    [](const Bits<W>&) { return true; });
      if (pick.rule < 0) break;
      tasks.push_back(planned_task(rules.rule(pick.rule), pick.slot));
      total += pick.cost;
      pose = model.pose_of(pick.rule, pick.slot);
      successors.install(pick.rule, pick.next);
      if (dead_after < 0 && !oracle.can_complete(successors.state()))
        dead_after = static_cast<int>(tasks.size());
    }
    if (result.run_status != RunStatus::Complete) break;
    const bool complete = successors.state() == rules.complete_state();
    if (complete && total < best) {
      best = total;
      result.tasks = tasks;
      result.status = PlanStatus::Feasible;
      result.dead_end_after = -1;
    } else if (!complete && best == kInfinity && static_cast<int>(tasks.size()) > longest) {
      longest = static_cast<int>(tasks.size());
      result.tasks = tasks;
      result.dead_end_after = dead_after;
    }
  }
  result.stats.stability_analyses = model.analyses();
  result.stats.memory_bytes = oracle_bytes(oracle) + model.memo_bytes();
  if (result.run_status != RunStatus::Complete) {
    // The best complete run so far, if any; greedy proves no lower bound.
    finish_incomplete(result, best < kInfinity ? Completion{result.tasks, best} : Completion{},
                      0.0);
    result.dead_end_after = -1;
    return result;
  }
  result.objective = result.upper_bound = best;
  result.lower_bound = 0.0;
  // No first piece could be placed at all (the facility reaches none of their poses): a proof.
  if (longest < 0 && best == kInfinity) {
    result.status = PlanStatus::Infeasible;
    result.lower_bound = kInfinity;
  }
  return result;
}

}  // namespace

template <int W>
PlanResult plan_assembly(const RuleTables<W>& rules, CompletionOracle<W>& oracle,
                         const CostEvaluator& costs, const PlanOptions& caller_options) {
  const auto start = std::chrono::steady_clock::now();
  // The engines stop kCompletionSeconds before the caller's deadline, so that the completions
  // after a stop end by it, not after it; A* also the time it improves its best plan in.
  PlanOptions options = caller_options;
  options.budget = searching_budget(caller_options.budget, start);
  const double improving = improvement_seconds(caller_options.budget, start);
  if (options.method == PlanMethod::AStar && options.budget.deadline)
    options.budget.deadline = std::max(start, *options.budget.deadline - seconds(improving));
  oracle.set_budget(options.budget);
  PlanResult result;
  switch (options.method) {
    case PlanMethod::DynamicProgramming:
      result = plan_dp(rules, oracle, costs, options);
      break;
    case PlanMethod::AStar:
      result = plan_astar(rules, oracle, costs, options, improving);
      break;
    case PlanMethod::Greedy:
      result = plan_greedy(rules, oracle, costs, options);
      break;
  }
  result.objective = reported_cost(result.objective);
  result.lower_bound = reported_cost(result.lower_bound);
  result.upper_bound = reported_cost(result.upper_bound);
  if (options.first_piece) result.scenario.first_piece = *options.first_piece;
  result.stats.seconds = seconds_since(start);
  return result;
}

template <int W>
PlanResult plan_assembly(const RuleTables<W>& rules, const LayeredStates<W>& backward,
                         const CostEvaluator& costs, const PlanOptions& options) {
  CompletionOracle<W> oracle(rules, backward);
  return plan_assembly(rules, oracle, costs, options);
}

#define TRUSSPLAN_INSTANTIATE(W)                                                      \
  template PlanResult plan_assembly<W>(const RuleTables<W>&, CompletionOracle<W>&,    \
                                       const CostEvaluator&, const PlanOptions&);     \
  template PlanResult plan_assembly<W>(const RuleTables<W>&, const LayeredStates<W>&, \
                                       const CostEvaluator&, const PlanOptions&);
TRUSSPLAN_FOR_EACH_WORD_COUNT(TRUSSPLAN_INSTANTIATE)
#undef TRUSSPLAN_INSTANTIATE

}  // namespace trussplan
