// The one best-first engine behind every optimal planner over (state, pose) nodes: assembly
// (planner.cpp) and disassembly, repair and resumption (repair.cpp). The planners say what a
// node's successors are, when a node is a goal and how to turn a node into a complete plan (a
// dive); the engine owns the node table, the open list, the budget polls, the memory accounting
// and the anytime behaviour, written once.
//
// A* with an admissible bound h that need not be consistent (a node reached again more cheaply
// is re-opened). Anytime: after 1, 2, 4, ... expansions, and then every kDiveInterval, the
// planner dives from the node being expanded; the best dive is the incumbent, children with g + h
// >= its cost are not opened, and once the least f of the open list reaches it the incumbent is a
// proven optimum. Ties on f go to the node with more progress, a measure the planner gives (the
// bits installed, for assembly): rotation has wide plateaus of equal f, and a breadth-first order
// among them reached no goal (and gave the dives shallow nodes to start from).
#pragma once

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdint>
#include <optional>
#include <queue>
#include <vector>

#include "budget_poll.hpp"
#include "cost_to_go.hpp"
#include "node_symmetry.hpp"
#include "node_table.hpp"
#include "packed_state_store.hpp"
#include "task_cost_model.hpp"
#include "trussplan/search/budget.hpp"
#include "trussplan/search/packed_state.hpp"
#include "trussplan/search/planner.hpp"

namespace trussplan::detail {

/// A complete plan found along the way, and its cost (+infinity: none).
struct Completion {
  std::vector<PlannedTask> tasks;
  double cost = std::numeric_limits<double>::infinity();
};

/// `dive_with(tested)`'s cost, a dive that takes a step only into a state it is told can still
/// be completed: first (`tested` true) by the one-sided dead-end tests and the dead ends proven
/// so far, then, only if that dive found no way on before `give_up`, by the exact answer.
/// Proving every step walks the rest of a plan each time where the backward set does not fit:
/// most of the time before the 18-ring's first plan. The tests let few dead ends through (19 of
/// the NASA truss's 21.9 million), and a dive that strays into one stops there, short of the
/// goal.
template <typename DiveWith>
double test_then_prove(DiveWith&& dive_with, std::chrono::steady_clock::time_point give_up) {
  const double tested = dive_with(true);
  if (tested < std::numeric_limits<double>::infinity() ||
      std::chrono::steady_clock::now() >= give_up) {
    return tested;
  }
  return dive_with(false);
}

// After a stop. A stopped search still turns what it has into plans, dives from its best open
// nodes, for kCompletionSeconds; it stops that much before the caller's deadline, so that those
// dives end by it and `--time-limit S` returns within S.
inline constexpr double kCompletionSeconds = 0.25;
// The most open nodes a stopped search dives from.
inline constexpr std::size_t kCompletionNodes = 32;

/// The caller's budget with its deadline kCompletionSeconds earlier, but not before `started`.
inline Budget searching_budget(const Budget& caller,
                               std::chrono::steady_clock::time_point started) {
  Budget searching = caller;
  if (searching.deadline)
    searching.deadline = std::max(started, *searching.deadline - seconds(kCompletionSeconds));
  return searching;
}

/// The budget of a stopped search's last completions: kCompletionSeconds from now, whatever
/// stopped it (an interrupt included), so that the oracles answer them exactly again; within the
/// resident-memory cap of the stopped run.
inline Budget completion_budget(const Budget& stopped) {
  Budget completing;
  completing.deadline = std::chrono::steady_clock::now() + seconds(kCompletionSeconds);
  completing.max_resident_bytes = stopped.max_resident_bytes;  // the process's cap still holds
  return completing;
}

template <int W>
class BestFirstSearch {
 public:
  using State = Bits<W>;
  using Id = std::int32_t;

  /// A node; its state is stored packed beside it (state()).
  struct Node {
    std::int32_t pose;  // -1: no task before
    std::int32_t tag;   // what else tells nodes apart: the first piece, the phase, or -1
    double g;
    double h;  // computed once, when the node is first reached
    Id parent;
    std::int32_t rule;      // the task that reached it; -1: an edge that is no task
    std::int32_t progress;  // the planner's tie-breaker: more goes first among equal f
    std::int8_t slot;       // the task's direction slot
    std::int8_t frame;      // the symmetry that filed it (node_symmetry.hpp); 0: none
    bool closed;
  };

  /// How a node is reached: from `parent` (-1: a start) by `rule` (-1: an edge that is no task) in
  /// direction `slot`, the successor then filed as its image under symmetry `frame`.
  struct Arrival {
    Id parent = -1;
    std::int32_t rule = -1;
    int slot = -1;
    int frame = 0;
  };

  /// How a run ended: a goal popped (goal >= 0), the incumbent proven optimal, the open list
  /// exhausted (no plan, or the incumbent optimal), or a budget stop (lower_bound proven).
  struct Outcome {
    RunStatus run_status = RunStatus::Complete;
    Id goal = -1;
    double lower_bound = 0.0;
  };

  /// `codec`: how the rules' states pack; `expected`: the nodes the search is likely to reach,
  /// to size the table once; `max_successors`: the most nodes one expansion offers
  /// (successor_bound()); `budget`'s id limit caps the node ids.
  BestFirstSearch(StateCodec<W> codec, std::size_t expected, std::size_t max_successors,
                  const Budget& budget)
      : nodes_(expected, budget.id_limit(NodeTable<Node>::kMaxNodes)),
        states_(std::move(codec)),
        max_successors_(max_successors),
        deadline_(budget.deadline.value_or(std::chrono::steady_clock::time_point::max())) {}

  /// Offers the node (state, pose, tag) reached at cost g as `via` says, with the given
  /// progress; bound() gives its h, asked only when the node is new.
  template <typename Bound>
  void offer(const State& state, std::int32_t pose, std::int32_t tag, double g, const Arrival& via,
             std::int32_t progress, Bound&& bound) {
    std::uint64_t h = state.hash() ^ (static_cast<std::uint64_t>(pose + 7) * 0x9e3779b97f4a7c15ULL);
    h ^= static_cast<std::uint64_t>(tag + 3) * 0xc2b2ae3d27d4eb4fULL;
    const Node fresh{pose,
                     tag,
                     g,
                     0.0,
                     via.parent,
                     via.rule,
                     progress,
                     static_cast<std::int8_t>(via.slot),
                     static_cast<std::int8_t>(via.frame),
                     false};
    states_.stage(state);
    const auto [id, inserted] =
        nodes_.find_or_add(h ^ (h >> 29), fresh, [&](Id candidate, const Node& n) {
          return n.pose == pose && n.tag == tag && states_.holds_staged(candidate);
        });
    Node& node = nodes_[id];
    if (inserted) {
      states_.push_back_staged();
      ++generated_;
      node.h = bound();
    } else {
      if (g >= node.g - 1e-12) return;
      node.g = g;
      node.parent = via.parent;
      node.rule = via.rule;
      node.slot = static_cast<std::int8_t>(via.slot);
      node.frame = static_cast<std::int8_t>(via.frame);
      node.progress = progress;
      node.closed = false;
    }
    if (g + node.h >= incumbent_.cost) return;  // it cannot beat the incumbent
    open_.push({g + node.h, node.progress, id});
  }

  /// Expands nodes until one of the ways Outcome lists. The planner:
  ///   bool is_goal(const Node&, const State&);
  ///   void expand(Id, const Node&, const State&): offers the node's successors;
  ///   Completion dive(Id): a complete plan through the node, or none;
  ///   std::size_t memory_bytes(): what it holds besides the engine's tables;
  ///   RunStatus status(): Complete, or why its own work (the oracle's searches) stopped.
  /// The planner dives after 1, 2, 4, ... expansions, from `first_dive` on (2: it dived from
  /// the root already).
  template <typename Planner>
  Outcome run(Planner& planner, const Budget& budget, std::uint64_t first_dive = 1) {
    Outcome out;
    std::uint64_t next_dive = first_dive;
    while (!open_.empty()) {
      const Entry top = open_.top();
      open_.pop();
      Node& node = nodes_[top.id];
      if (node.closed) continue;  // a stale entry: the node was reached more cheaply since
      if (top.f >= incumbent_.cost) {
        out.lower_bound = incumbent_.cost;
        return out;
      }
      // When a node is popped its f is the least in the open list, so at most the optimum: the
      // greatest such f is a proven bound, though with an inconsistent h later ones can be less.
      popped_f_ = std::max(popped_f_, top.f);
      node.closed = true;
      // Unpacked once for the goal test and the expansion.
      const State state = states_[static_cast<std::size_t>(top.id)];
      if (planner.is_goal(node, state)) {
        out.goal = top.id;
        out.lower_bound = node.g;
        return out;
      }
      // Ids are int32 (or fewer, under the budget's id limit): a search that could need more
      // in this expansion stops as out of memory, before the table would refuse a node.
      const bool ids_left = nodes_.size() + max_successors_ <= nodes_.id_limit();
      if (poll_.due(++expansions_) || !ids_left) {
        poll_.polled(expansions_);
        // The growth the next expansions may set off is planned, so that both the engine's
        // count and the process's resident memory are held to the budget during it.
        out.run_status =
            budget_status(budget, memory_bytes() + planner.memory_bytes(), bytes_until_next_poll());
        if (out.run_status == RunStatus::Complete) out.run_status = planner.status();
        if (!ids_left) out.run_status = RunStatus::OutOfMemory;
        if (out.run_status != RunStatus::Complete) {
          // Not expanded: it stays open. Its f, the least of the open list, is a proven lower
          // bound (every optimal path has an open node with f <= the optimum), and so is every
          // f popped before.
          node.closed = false;
          open_.push(top);
          out.lower_bound = popped_f_;
          return out;
        }
      }
      if (expansions_ == next_dive) {
        next_dive = std::min(next_dive * 2, next_dive + kDiveInterval);
        offer_plan(planner.dive(top.id));
      }
      planner.expand(top.id, nodes_[top.id], state);
    }
    out.lower_bound = incumbent_.cost;  // every node that could beat it was expanded
    return out;
  }

  /// A complete plan found outside the search (a dive): the incumbent when it is cheaper.
  void offer_plan(Completion c) {
    if (c.cost < incumbent_.cost) incumbent_ = std::move(c);
  }
  Completion& incumbent() { return incumbent_; }

  /// The best open node not yet taken, marked taken (-1 when none): for the plans a stopped
  /// search completes from its frontier.
  Id take_best_open() {
    while (!open_.empty()) {
      const Id id = open_.top().id;
      open_.pop();
      if (nodes_[id].closed) continue;
      nodes_[id].closed = true;
      return id;
    }
    return -1;
  }

  /// When a dive's beam stops with no plan: at `until` (the last completions') or the search's
  /// own deadline, whichever is later. On the 6-ring one beam took 8 s, and a beam begun just
  /// before the deadline made `--time-limit 20` return after 28 s.
  std::chrono::steady_clock::time_point dive_ends(
      std::chrono::steady_clock::time_point until) const {
    return std::max(until, deadline_);
  }
  /// When a greedy dive gives up: with a plan in hand at dive_ends(until) (on the 5-ring one
  /// dive takes 0.3 s); without one never, so that a stop still finds a plan where a dive can.
  std::chrono::steady_clock::time_point dive_gives_up(
      std::chrono::steady_clock::time_point until) const {
    return incumbent_.cost < kInfinity ? dive_ends(until)
                                       : std::chrono::steady_clock::time_point::max();
  }

  /// A stopped search's last plans: dives (`dive(id)`, a Completion) from up to
  /// kCompletionNodes of its best open nodes, each offered as a plan, until `until`. Without a
  /// plan in hand the first dive runs whatever the time, so that a stop never says "no plan"
  /// where one dive would find one.
  template <typename Dive>
  void complete_best_open(std::chrono::steady_clock::time_point until, Dive&& dive) {
    for (std::size_t tried = 0; tried < kCompletionNodes; ++tried) {
      const bool planned = tried > 0 || incumbent_.cost < kInfinity;
      if (planned && std::chrono::steady_clock::now() > until) break;
      const Id id = take_best_open();
      if (id < 0) break;
      offer_plan(dive(id));
    }
  }

  const Node& node(Id id) const { return nodes_[id]; }
  State state(Id id) const { return states_[static_cast<std::size_t>(id)]; }
  /// The nodes from the start to `id`, the start excluded.
  std::vector<Id> path_to(Id id) const {
    std::vector<Id> path;
    for (; nodes_[id].parent >= 0; id = nodes_[id].parent)
      path.push_back(id);
    return {path.rbegin(), path.rend()};
  }

  std::uint64_t expansions() const { return expansions_; }
  std::uint64_t generated() const { return generated_; }
  std::size_t memory_bytes() const {
    return nodes_.memory_bytes() + states_.memory_bytes() + open_.size() * sizeof(Entry);
  }
  /// What the engine may allocate beyond memory_bytes() before its next budget poll: the node
  /// table's growth that many expansions could set off, and the open list's vector, whose
  /// capacity doubles.
  std::size_t bytes_until_next_poll() const {
    const std::size_t more = kPollInterval * max_successors_;
    return nodes_.bytes_to_add(more) + states_.bytes_to_add(more) +
           (std::bit_ceil(open_.size() + more) - open_.size()) * sizeof(Entry);
  }

 private:
  struct Entry {
    double f;
    std::int32_t progress;
    Id id;
    bool operator>(const Entry& o) const {
      if (f != o.f) return f > o.f;
      if (progress != o.progress) return progress < o.progress;
      return id > o.id;
    }
  };

  // A long search keeps diving: the nodes it expands late are deep, and their dives are the best
  // plans a stopped search has. A dive costs about as much as a few hundred expansions.
  static constexpr std::uint64_t kDiveInterval = std::uint64_t{1} << 16;

  NodeTable<Node> nodes_;
  PackedStateStore<W> states_;  // node id's state
  std::size_t max_successors_;
  std::priority_queue<Entry, std::vector<Entry, HugePageAllocator<Entry>>, std::greater<>> open_;
  Completion incumbent_;
  double popped_f_ = 0.0;  // the greatest f popped so far
  std::uint64_t expansions_ = 0;
  PollSchedule poll_;
  std::uint64_t generated_ = 0;
  std::chrono::steady_clock::time_point deadline_;  // the budget's, or none
};

/// The most nodes one expansion over `rules` can offer: a node per rule and direction (each rule
/// gives a state at most one successor or predecessor), and a phase switch.
template <int W>
std::size_t successor_bound(const RuleTables<W>& rules) {
  return rules.rules().size() * 6 + 1;
}

/// Where a successor is filed: the state and pose the node table keys it by, and the symmetry
/// that maps it there (node_symmetry.hpp; 0: none).
template <int W>
struct Filed {
  const Bits<W>& state;
  int pose;
  int frame;
};

/// Files every successor as it is: a search that folds no symmetry.
struct Unfolded {
  template <int W>
  Filed<W> operator()(const Bits<W>& state, int pose) const {
    return {state, pose, 0};
  }
};

/// Offers `to`, what rule `rule_index` makes of node `from_id`'s state, once for each direction in
/// `dirs` whose pose the facility reaches: at g = from's g + `paid` + the motion from from's pose
/// (none when from has no pose: the first task pays nothing), with h = bound(pose), filed where
/// `file`(to, pose) says.
template <int W, typename Bound, typename File = Unfolded>
void offer_task(BestFirstSearch<W>& search, TaskCostModel<W>& model, const TaskRule<W>& rule,
                int rule_index, typename BestFirstSearch<W>::Id from_id,
                const typename BestFirstSearch<W>::Node& from, const Bits<W>& to, unsigned dirs,
                double paid, double inertia, std::int32_t tag, std::int32_t progress, Bound&& bound,
                const File& file = {}) {
  for (int d = 0; d < rule.direction_count; ++d) {
    if (!(dirs & (1u << d))) continue;
    const int q = model.pose_of(rule_index, d);
    if (!model.reachable(q)) continue;
    const double motion = from.pose >= 0 ? model.motion(from.pose, q, inertia) : 0.0;
    const Filed<W> at = file(to, q);
    search.offer(at.state, at.pose, tag, from.g + paid + motion, {from_id, rule_index, d, at.frame},
                 progress, [&] { return bound(q); });
  }
}

/// The real tasks from the start to a node of a folded search, and the frame that maps the
/// node's to the real one (node_symmetry.hpp).
struct RealPath {
  std::vector<PlannedTask> tasks;
  int frame = 0;
};

/// The path to node `id`: each node's task (`task_of`(node): none for an edge that is no task)
/// mapped by the frames so far.
template <int W, typename TaskOf>
RealPath real_path(const BestFirstSearch<W>& search, const NodeSymmetry<W>& symmetry,
                   typename BestFirstSearch<W>::Id id, const TaskOf& task_of) {
  RealPath path;
  for (const auto at : search.path_to(id)) {
    const auto& n = search.node(at);
    const std::optional<PlannedTask> task = task_of(n);
    if (task) path.tasks.push_back(symmetry.image(path.frame, *task));
    path.frame = symmetry.compose(path.frame, symmetry.inverse(n.frame));
  }
  return path;
}

/// The plan of cost `cost` that follows `path` with `rest`, whose tasks were found in the
/// frame of the path's last node.
template <int W>
Completion completed(const NodeSymmetry<W>& symmetry, const RealPath& path, double cost,
                     const std::vector<PlannedTask>& rest) {
  Completion out;
  out.cost = cost;
  out.tasks = path.tasks;
  symmetry.append_images(path.frame, rest, out.tasks);
  return out;
}

}  // namespace trussplan::detail
