#include "trussplan/search/planner.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>
#include <unordered_map>

#include "cost_to_go.hpp"
#include "node_table.hpp"
#include "trussplan/search/heuristics.hpp"
#include "trussplan/search/reference_rules.hpp"
#include "trussplan/search/state_graph.hpp"
#include "trussplan/search/state_set.hpp"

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
      // Nothing left standing cannot deflect.
      double deflection = 0.0;
      if (!replay.empty()) {
        deflection = costs.stability(replay.present_struts(), fixed).cost();
        if (stability_analyses != nullptr) ++*stability_analyses;
      }
      out[k] = costs.task_costs({structure.piece(before->piece).cell, before->direction},
                                {structure.piece(t.piece).cell, t.direction}, moved, inertia,
                                deflection);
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

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// ---------------------------------------------------------------------------------------------
// Budgets: every engine polls them every kPollInterval units of work (cost_to_go.hpp). After a
// stop the engines still complete a plan greedily (below) for the upper bound; that extra work is
// capped by kCompletionSeconds so that a stopped run reports within a fraction of a second.

constexpr double kCompletionSeconds = 0.25;
// A* completes a plan from at most this many of its best open nodes.
constexpr std::size_t kCompletionNodes = 32;
// At most this many nodes are added by one expansion (every rule in each of six directions).
constexpr std::size_t kMaxSuccessorNodes = 1 << 16;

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

/// The budget's verdict, or the oracle's when one of its searches was stopped by it.
template <int W>
RunStatus engine_status(const Budget& budget, const CompletionOracle<W>& oracle,
                        std::size_t bytes) {
  const RunStatus own = budget_status(budget, bytes);
  return own != RunStatus::Complete ? own : oracle.status();
}

// ---------------------------------------------------------------------------------------------
// Greedy completion: the cheapest next task, but only into states `completable` accepts (states
// from which the truss can still be completed), so it never walks into a dead end; it can fail
// only where the facility's travel limits leave no reachable pose. This is how a stopped engine
// turns what it has into a feasible plan: its cost is an upper bound on the optimum.

struct Completion {
  std::vector<PlannedTask> tasks;
  double cost = kInfinity;
};

/// The paper's preference: the cheapest next task from `s` after a task at `pose` (not the empty
/// state) into a state `accept` takes, with `fixture` the first piece; rule -1 when there is none.
/// Ties go to the first found, so the choice is deterministic. `accept` is asked in order of
/// cost, only until one state passes: with the lazy oracle each answer can be a search.
template <int W>
struct GreedyStep {
  double cost = kInfinity;
  double rank = kInfinity;  // cost plus the look-ahead's bound on the rest
  int rule = -1;
  int slot = -1;
  Bits<W> next{};
};

/// The paper's preference looks no further than the next task.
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
                                 const Bits<W>& s, int pose, PieceId fixture, const Accept& accept,
                                 const Lookahead& lookahead = {}) {
  const double inertia = model.inertia(s);
  const std::vector<std::uint64_t> present = model.present(s);
  std::vector<GreedyStep<W>> candidates;  // each successor at its best reachable direction
  rules.for_each_successor(s, [&](int rule_index, const Bits<W>& next, unsigned dirs) {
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
/// cost, +infinity when it found no way on.
template <int W, typename Completable, typename Lookahead = NoLookahead>
double complete_greedily(const RuleTables<W>& rules, TaskCostModel<W>& model,
                         const Completable& completable, Bits<W> s, int pose, PieceId fixture,
                         std::vector<PlannedTask>& tasks, const Lookahead& lookahead = {}) {
  double total = 0.0;
  while (s != rules.complete_state()) {
    const GreedyStep<W> pick =
        cheapest_next_task(rules, model, s, pose, fixture, completable, lookahead);
    if (pick.rule < 0) return kInfinity;
    tasks.push_back(planned_task(rules.rule(pick.rule), pick.slot));
    total += pick.cost;
    pose = model.pose_of(pick.rule, pick.slot);
    s = pick.next;
  }
  return total;
}

/// The best greedy completion from the empty state over the first pieces `firsts` and each of
/// their reachable first directions (the first task pays nothing). Gives up trying further first
/// tasks once `until` has passed (the first one is always completed).
template <int W, typename Completable, typename Lookahead = NoLookahead>
Completion complete_from_empty(const RuleTables<W>& rules, TaskCostModel<W>& model,
                               const Completable& completable, const std::vector<PieceId>& firsts,
                               std::chrono::steady_clock::time_point until,
                               const Lookahead& lookahead = {}) {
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
        const double cost =
            complete_greedily(rules, model, completable, rule.adds, q, first, tasks, lookahead);
        if (cost < best.cost) best = {std::move(tasks), cost};
      }
    }
  }
  return best;
}

/// A lower bound on the optimum from the empty state: the first task pays nothing, so the optimum
/// is at least the least admissible bound on the rest after any allowed first task.
template <int W>
double lower_bound_from_empty(const RuleTables<W>& rules, const CostEvaluator& costs,
                              TaskCostModel<W>& model, const PlanOptions& options) {
  const RemainingCostBound<W> heuristic(rules, costs, options.weights);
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
                         std::size_t held_bytes, RunStatus& run_status) {
  using Candidate = typename CostToGoTable<W>::Candidate;
  DpOutcome<W> out;
  if (!g.feasible()) return out;
  CostToGoTable<W> table(rules, g, model, first);
  run_status = table.build(budget, held_bytes);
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
    for (PieceId p : first_pieces(rules, options))
      runs.push_back(p);
  } else {
    runs.push_back(options.first_piece);
  }
  double best = kInfinity;
  Completion partial;  // on a budget stop: the best plan found
  for (const auto& first : runs) {
    const AliveGraph<W> g = AliveGraph<W>::build(rules, oracle, first);
    const std::size_t held = oracle_bytes(oracle);
    result.stats.alive_states = std::max<std::uint64_t>(result.stats.alive_states, g.size());
    RunStatus status = RunStatus::Complete;
    // Without stability the fixture never matters; with it, `first` is set.
    const PieceId fixture = first.value_or(kNone);
    const DpOutcome<W> o =
        dp_on_graph(rules, g, model, fixture == kNone ? 0 : fixture, options.budget, held, status);
    result.stats.states_expanded += o.values;
    result.stats.memory_bytes = std::max(result.stats.memory_bytes, o.bytes);
    if (status != RunStatus::Complete) {
      result.run_status = status;
      // The plans of the first pieces done so far, or the greedy completion over this graph.
      partial = {result.tasks, best};
      const auto until = std::chrono::steady_clock::now() +
                         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(kCompletionSeconds));
      const auto alive = [&g](const Bits<W>& s) { return g.find(s) != AliveGraph<W>::kAbsent; };
      Completion c = complete_from_empty(
          rules, model, alive, first ? std::vector<PieceId>{*first} : first_pieces(rules, options),
          until);
      if (c.cost < partial.cost) partial = std::move(c);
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
// into states that can still be completed, heuristic from heuristics.hpp.

template <int W>
PlanResult plan_astar(const RuleTables<W>& rules, CompletionOracle<W>& oracle,
                      const CostEvaluator& costs, const PlanOptions& options) {
  using State = Bits<W>;
  PlanResult result;
  result.method = "astar";
  TaskCostModel<W> model(rules, costs, options.weights);
  const RemainingCostBound<W> heuristic(rules, costs, options.weights);
  const bool fixture_matters = options.weights.uses(CostTerm::Stability);

  struct Node {
    State state;
    std::int32_t pose;   // -1 for the empty state
    std::int32_t first;  // first piece when the fixture matters, else -1
    double g;
    double h;  // the heuristic, computed once per node
    std::int32_t parent;
    std::int32_t rule;
    std::int32_t slot;
    bool closed;
  };
  // Sized from the completable states up front where they are known: growing (rehashing,
  // first-touch page faults) was a third of the search time on the NASA truss.
  NodeTable<Node> nodes(oracle.backward() != nullptr ? oracle.known_completable() : 1 << 16);
  auto find_or_add = [&](const State& state, std::int32_t pose, std::int32_t first,
                         const Node& fresh) {
    std::uint64_t h = state.hash() ^ (static_cast<std::uint64_t>(pose + 7) * 0x9e3779b97f4a7c15ULL);
    h ^= static_cast<std::uint64_t>(first + 3) * 0xc2b2ae3d27d4eb4fULL;
    return nodes.find_or_add(h ^ (h >> 29), fresh, [&](const Node& n) {
      return n.pose == pose && n.first == first && n.state == state;
    });
  };
  // Ties on f go to the node with more installed (its state's bit count grows along every path):
  // on the wide plateaus of equal f that rotation has, a breadth-first order among them reached
  // no goal and gave the dives shallow nodes to start from.
  struct Entry {
    double f;
    std::int32_t installed;
    std::int32_t id;
    bool operator>(const Entry& o) const {
      if (f != o.f) return f > o.f;
      if (installed != o.installed) return installed < o.installed;
      return id > o.id;
    }
  };
  std::priority_queue<Entry, std::vector<Entry, HugePageAllocator<Entry>>, std::greater<>> open;

  const State empty{};
  if (!oracle.can_complete(empty)) {
    result.status = PlanStatus::Infeasible;
    result.objective = result.lower_bound = result.upper_bound = kInfinity;
    return result;
  }
  find_or_add(empty, -1, -1, Node{empty, -1, -1, 0.0, 0.0, -1, -1, -1, false});
  open.push({0.0, 0, 0});
  // The tasks on the search path to a node.
  auto path_to = [&](std::int32_t at) {
    std::vector<PlannedTask> tasks;
    for (; nodes[at].parent >= 0; at = nodes[at].parent) {
      const Node& n = nodes[at];
      tasks.push_back(planned_task(rules.rule(n.rule), n.slot));
    }
    std::reverse(tasks.begin(), tasks.end());
    return tasks;
  };
  const auto completable = [&oracle](const State& s) { return oracle.can_complete(s); };
  // The node's path completed greedily, each step the least cost plus bound on the rest: a plan,
  // so its cost bounds the optimum from above.
  const BoundLookahead<W> lookahead{heuristic, model};
  auto dive_from = [&](std::int32_t at, std::chrono::steady_clock::time_point until) {
    const Node node = nodes[at];
    if (node.pose < 0) {
      return complete_from_empty(rules, model, completable, first_pieces(rules, options), until,
                                 lookahead);
    }
    Completion c;
    c.tasks = path_to(at);
    const PieceId fixture = node.first >= 0 ? node.first : c.tasks.front().piece;
    c.cost = node.g + complete_greedily(rules, model, completable, node.state, node.pose, fixture,
                                        c.tasks, lookahead);
    return c;
  };

  const State goal = rules.complete_state();
  std::int32_t found = -1;
  std::uint64_t expansions = 0;
  // Anytime: the best plan known (dives from the best open node after 1, 2, 4, ... expansions).
  // Children with f >= its cost are not opened, and once the least f reaches it, it is optimal.
  Completion incumbent;
  std::uint64_t next_dive = 1;
  bool incumbent_proven = false;

  while (!open.empty()) {
    // Not a structured binding: clang 14 cannot capture one in the successor lambda below.
    const Entry top = open.top();
    const double f = top.f;
    const std::int32_t id = top.id;
    open.pop();
    Node& node = nodes[id];
    if (node.closed) continue;  // a stale entry: the node was reached more cheaply since
    if (f >= incumbent.cost) {
      incumbent_proven = true;
      break;
    }
    node.closed = true;
    if (node.state == goal) {
      found = id;
      break;
    }
    if (expansions + 1 == next_dive) {
      next_dive *= 2;
      Completion c = dive_from(id, std::chrono::steady_clock::now());
      if (c.cost < incumbent.cost) incumbent = std::move(c);
    }
    // Node ids are 31-bit: a search that would need more stops as out of memory, never wraps.
    const bool ids_left = nodes.size() + kMaxSuccessorNodes < NodeTable<Node>::kMaxNodes;
    if (++expansions % kPollInterval == 0 || !ids_left) {
      const std::size_t bytes = oracle_bytes(oracle) + nodes.memory_bytes() +
                                open.size() * sizeof(Entry) + model.memo_bytes();
      result.run_status =
          ids_left ? engine_status(options.budget, oracle, bytes) : RunStatus::OutOfMemory;
      if (result.run_status != RunStatus::Complete) {
        // The node is not expanded: it stays open. f is the least f of the open list, a proven
        // lower bound on the optimum (every optimal path has an open node with f <= optimum).
        node.closed = false;
        open.push(top);
        result.lower_bound = f;
        break;
      }
    }
    const State s = node.state;
    const std::int32_t pose = node.pose;
    const std::int32_t first = node.first;
    const double g = node.g;
    const bool first_task = s.none();
    const double inertia = first_task ? 0.0 : model.inertia(s);
    const std::vector<std::uint64_t> present = model.present(s);
    rules.for_each_successor(s, [&](int rule_index, const State& next, unsigned dirs) {
      const TaskRule<W>& r = rules.rule(rule_index);
      if (first_task && options.first_piece && r.piece != *options.first_piece) return;
      if (!oracle.may_complete(next)) return;
      const std::int32_t child_first = fixture_matters ? (first_task ? r.piece : first) : -1;
      const double paid = first_task ? 0.0
                                     : model.install(model.struts_added(present, rule_index)) +
                                           model.stability(next, child_first);
      const int missing = model.missing_after(present, rule_index);
      const double next_inertia = model.inertia(next);
      for (int d = 0; d < r.direction_count; ++d) {
        if (!(dirs & (1u << d))) continue;
        const int q = model.pose_of(rule_index, d);
        if (!model.reachable(q)) continue;
        const double child_g = g + paid + (first_task ? 0.0 : model.motion(pose, q, inertia));
        const auto [child, inserted] =
            find_or_add(next, q, child_first,
                        Node{next, q, child_first, child_g, 0.0, id, rule_index, d, false});
        Node& reached = nodes[child];
        if (!inserted) {
          Node& old = reached;
          if (child_g >= old.g - 1e-12) continue;
          // A better path to a known node (also re-opens closed ones: the bound need not be
          // consistent, only admissible).
          old.g = child_g;
          old.parent = id;
          old.rule = rule_index;
          old.slot = d;
          old.closed = false;
        } else {
          ++result.stats.states_generated;
          reached.h = heuristic.lower_bound(next, q, next_inertia, missing);
        }
        if (child_g + reached.h >= incumbent.cost) continue;  // it cannot beat the incumbent
        open.push({child_g + reached.h, next.count(), child});
      }
    });
  }
  result.stats.states_expanded = expansions;
  result.stats.stability_analyses = model.analyses();
  result.stats.memory_bytes = oracle_bytes(oracle) + nodes.memory_bytes() +
                              open.size() * sizeof(Entry) + model.memo_bytes();
  if (found < 0 && result.run_status != RunStatus::Complete) {
    // The best plan so far: each of the best open nodes' paths, completed greedily.
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(kCompletionSeconds));
    Completion best = std::move(incumbent);
    for (std::size_t tried = 0; tried < kCompletionNodes && !open.empty(); open.pop()) {
      const std::int32_t id = open.top().id;
      if (nodes[id].closed) continue;
      nodes[id].closed = true;  // each node once
      if (tried++ > 0 && std::chrono::steady_clock::now() > until) break;
      Completion c = dive_from(id, until);
      if (c.cost < best.cost) best = std::move(c);
    }
    result.stats.stability_analyses = model.analyses();
    finish_incomplete(result, std::move(best), result.lower_bound);
    return result;
  }
  if (found < 0 && (incumbent_proven || incumbent.cost < kInfinity)) {
    // Every node that could beat the incumbent was expanded (or the least f reached it).
    result.tasks = std::move(incumbent.tasks);
    result.status = PlanStatus::Optimal;
    result.objective = result.lower_bound = result.upper_bound = incumbent.cost;
    return result;
  }
  if (found < 0) {
    result.status = PlanStatus::Infeasible;
    result.objective = result.lower_bound = result.upper_bound = kInfinity;
    return result;
  }
  result.tasks = path_to(found);
  result.status = PlanStatus::Optimal;
  result.objective = result.lower_bound = result.upper_bound = nodes[found].g;
  return result;
}

// ---------------------------------------------------------------------------------------------
// Greedy: the paper's interactive preference, the cheapest next feasible task, no look-ahead.
// With the first piece free, every first piece is tried and the best complete run kept.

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
    // The first task: the first piece, from its first allowed direction (it pays nothing).
    for (const TaskRule<W>& r : rules.rules()) {
      if (r.piece == first && r.role != TaskRole::SecondHalf) {
        tasks.push_back(planned_task(r, 0));
        pose = model.pose_of(static_cast<int>(&r - rules.rules().data()), 0);
        s = r.adds;
        break;
      }
    }
    if (!oracle.can_complete(s)) dead_after = 1;
    while (s != rules.complete_state()) {
      // A step can pay one stability analysis per successor: poll every step.
      if ((result.run_status =
               engine_status(options.budget, oracle, oracle_bytes(oracle) + model.memo_bytes())) !=
          RunStatus::Complete) {
        break;
      }
      const GreedyStep<W> pick =
          cheapest_next_task(rules, model, s, pose, first, [](const Bits<W>&) { return true; });
      if (pick.rule < 0) break;
      tasks.push_back(planned_task(rules.rule(pick.rule), pick.slot));
      total += pick.cost;
      pose = model.pose_of(pick.rule, pick.slot);
      s = pick.next;
      if (dead_after < 0 && !oracle.can_complete(s)) dead_after = static_cast<int>(tasks.size());
    }
    if (result.run_status != RunStatus::Complete) break;
    const bool complete = s == rules.complete_state();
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
  return result;
}

}  // namespace

template <int W>
PlanResult plan_assembly(const RuleTables<W>& rules, CompletionOracle<W>& oracle,
                         const CostEvaluator& costs, const PlanOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  oracle.set_budget(options.budget);
  PlanResult result;
  switch (options.method) {
    case PlanMethod::DynamicProgramming:
      result = plan_dp(rules, oracle, costs, options);
      break;
    case PlanMethod::AStar:
      result = plan_astar(rules, oracle, costs, options);
      break;
    case PlanMethod::Greedy:
      result = plan_greedy(rules, oracle, costs, options);
      break;
  }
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
