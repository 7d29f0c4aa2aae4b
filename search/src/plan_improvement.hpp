// A stopped search's best plan made cheaper by moving blocks of tasks (an "or-opt" pass) and by
// reordering windows of them exactly.
//
// Each block of one to kLongestBlock consecutive tasks in turn is taken out and put back at
// each other place within kWindow tasks of its own. Every task keeps its approach direction and
// must still apply where it lands (installing a task can block another's direction, and
// removing one can detach another), except a block of one task, which takes whichever of its
// feasible, reachable directions is cheapest between its new neighbours. Only the states
// between the two places change, so a move is checked and priced on that stretch alone; the
// cheapest move of each block is kept when it lowers the plan's cost.
//
// When no block move is left, windows of kReorderWindow consecutive tasks (each half a window
// after the last) are replaced by their cheapest equivalent outright: a shortest path from the
// state before the window to the state after it, over the states between and the last task's
// pose, through every task of the window's units in each direction that applies (so in any
// order, and with an octahedron split into other halves). Attachment leaves few of the states
// between reachable, so a window of 14 takes milliseconds; it finds what no single move does,
// such as two interleaved groups swapped. Passes repeat until one keeps no change or the
// deadline passes.
//
// The first task stays where it is: it pays nothing, and it is the fixture of the stability
// term. A plan that weighs stability is left as it is (every moved state would need a
// structural analysis). The install charge needs no pricing: whatever the order, each strut
// past the first task's is installed once.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "best_first_search.hpp"
#include "task_cost_model.hpp"
#include "trussplan/search/rules.hpp"

namespace trussplan::detail {

template <int W>
class PlanImprover {
 public:
  using State = Bits<W>;
  static constexpr int kWindow = 24;
  static constexpr int kLongestBlock = 8;
  /// The tasks a reorder takes at once: every order of them is priced, 2^k sets of them.
  static constexpr int kReorderWindow = 14;

  PlanImprover(const RuleTables<W>& rules, TaskCostModel<W>& model)
      : rules_(rules), model_(model), rules_of_piece_(rules.structure().pieces().size()) {
    for (int r = 0; r < static_cast<int>(rules.rules().size()); ++r)
      rules_of_piece_[static_cast<std::size_t>(rules.rule(r).piece)].push_back(r);
  }

  /// `plan` after the moves that lower its cost, found until `deadline`; `plan` itself when
  /// stability is weighed, when it is too short to move a task, or when its cost is not the one
  /// this pass computes for it (a term it does not price).
  Completion improve(const Completion& plan, std::chrono::steady_clock::time_point deadline) {
    moves_ = 0;
    if (model_.weights().uses(CostTerm::Stability) || plan.tasks.size() < 3 ||
        !(plan.cost < kInfinity) || !load(plan))
      return plan;
    tolerance_ = 1e-9 * std::max(1.0, std::abs(plan.cost));
    if (std::abs(total_cost() - plan.cost) > tolerance_) return plan;
    for (bool moved = true; moved;) {
      moved = false;
      for (int from = 1; from < static_cast<int>(steps_.size()); ++from) {
        if (std::chrono::steady_clock::now() > deadline) return result(plan);
        moved = move_if_cheaper(from) || moved;
      }
      if (moved) continue;  // the cheap moves first, until they find nothing
      for (int lo = 1; lo + 1 < static_cast<int>(steps_.size()); lo += kReorderWindow / 2) {
        if (std::chrono::steady_clock::now() > deadline) return result(plan);
        moved = reorder_if_cheaper(lo, deadline) || moved;
      }
    }
    return result(plan);
  }

  /// The moves the last improve() kept.
  std::uint64_t moves() const { return moves_; }

 private:
  struct Step {
    int rule;
    int slot;
  };
  /// A reorder's cheapest way to one of its states ending at `pose`, and the entry before.
  struct Entry {
    int pose;
    double cost;
    Step step;
    int parent_state;
    int parent;
  };

  int pose(const Step& s) const { return model_.pose_of(s.rule, s.slot); }
  PieceId piece(const Step& s) const { return rules_.rule(s.rule).piece; }
  Hour direction(const Step& s) const {
    return rules_.rule(s.rule).directions[static_cast<std::size_t>(s.slot)];
  }

  /// The rule of `piece` that applies in `s` with approach `direction`, if any.
  std::optional<Step> applying(const State& s, PieceId piece, Hour direction) const {
    for (int r : rules_of_piece_[static_cast<std::size_t>(piece)]) {
      const TaskRule<W>& rule = rules_.rule(r);
      const unsigned dirs = rules_.feasible_directions(s, rule);
      for (int d = 0; d < rule.direction_count; ++d) {
        if ((dirs & (1u << d)) && rule.directions[static_cast<std::size_t>(d)] == direction)
          return Step{r, d};
      }
    }
    return std::nullopt;
  }

  /// The cheapest way to install `piece` in `s` between poses `previous` and `next` (none at
  /// the plan's end), over its rules that apply and their reachable directions.
  std::optional<Step> cheapest(const State& s, PieceId piece, int previous,
                               std::optional<int> next) {
    std::optional<Step> best;
    double best_cost = kInfinity;
    const double inertia = model_.inertia(s);
    for (int r : rules_of_piece_[static_cast<std::size_t>(piece)]) {
      const TaskRule<W>& rule = rules_.rule(r);
      const unsigned dirs = rules_.feasible_directions(s, rule);
      if (dirs == 0) continue;
      const double inertia_after = next ? model_.inertia(s | rule.adds) : 0.0;
      for (int d = 0; d < rule.direction_count; ++d) {
        const int q = model_.pose_of(r, d);
        if (!(dirs & (1u << d)) || !model_.reachable(q)) continue;
        const double c = model_.motion(previous, q, inertia) +
                         (next ? model_.motion(q, *next, inertia_after) : 0.0);
        if (c < best_cost) {
          best_cost = c;
          best = Step{r, d};
        }
      }
    }
    return best;
  }

  /// The plan's tasks as rules and direction slots, and the states after each; false when a
  /// task does not apply where the plan has it, or the plan does not complete the truss.
  bool load(const Completion& plan) {
    steps_.clear();
    states_.assign(1, State{});
    for (const PlannedTask& t : plan.tasks) {
      const std::optional<Step> step = applying(states_.back(), t.piece, t.direction);
      if (!step) return false;
      steps_.push_back(*step);
      states_.push_back(states_.back() | rules_.rule(step->rule).adds);
    }
    return states_.back() == rules_.complete_state();
  }

  /// The motion of the step into position k (k >= 1), carrying the state before it.
  double motion_into(int k) {
    const auto at = static_cast<std::size_t>(k);
    return model_.motion(pose(steps_[at - 1]), pose(steps_[at]), model_.inertia(states_[at]));
  }

  /// What the search charges for the plan: each task after the first, its installs and motion.
  double total_cost() {
    double total = 0.0;
    for (std::size_t k = 1; k < steps_.size(); ++k) {
      total += model_.install(model_.struts_added(model_.present(states_[k]), steps_[k].rule)) +
               motion_into(static_cast<int>(k));
    }
    return total;
  }

  /// Moves a block starting at `from` to the place within the window where the plan is
  /// cheapest, if that is cheaper than where it is; true when it moved.
  bool move_if_cheaper(int from) {
    const int last = static_cast<int>(steps_.size()) - 1;
    double best_saving = tolerance_;  // below it a saving could be rounding
    std::vector<Step> best;
    int best_lo = -1;
    std::vector<Step> stretch;
    for (int length = 1; length <= kLongestBlock && from + length - 1 <= last; ++length) {
      for (int to = std::max(1, from - kWindow); to <= std::min(last, from + kWindow); ++to) {
        if (to == from || to + length - 1 > last) continue;
        const double saving = saving_of(from, length, to, stretch);
        if (saving > best_saving) {
          best_saving = saving;
          best = stretch;
          best_lo = std::min(from, to);
        }
      }
    }
    if (best_lo < 0) return false;
    replace_steps(best_lo, best);
    return true;
  }

  /// Puts `stretch` in the plan from position `lo` on, with the states after each of its steps.
  void replace_steps(int lo, const std::vector<Step>& stretch) {
    for (std::size_t k = 0; k < stretch.size(); ++k) {
      const auto at = static_cast<std::size_t>(lo) + k;
      steps_[at] = stretch[k];
      states_[at + 1] = states_[at] | rules_.rule(stretch[k].rule).adds;
    }
    ++moves_;
  }

  /// Replaces the tasks from `lo` on (kReorderWindow of them, fewer at the plan's end) with
  /// the cheapest tasks that lead from the state before them to the state after them, if that
  /// is cheaper: a shortest path over those states and the last task's pose, through every task
  /// of the window's units (an octahedron may be split into other halves) in each direction
  /// that applies. The states before and after the window are the plan's, so only its steps and
  /// the step out of it change. True when the plan changed.
  bool reorder_if_cheaper(int lo, std::chrono::steady_clock::time_point deadline) {
    const int last = static_cast<int>(steps_.size()) - 1;
    const int hi = std::min(last, lo + kReorderWindow - 1);
    if (hi - lo < 1) return false;
    const State& before = states_[static_cast<std::size_t>(lo)];
    const State& after = states_[static_cast<std::size_t>(hi) + 1];
    const State missing = after ^ before;  // `before` is a subset of `after`
    collect_window_rules(lo, hi, missing);
    if (!search_window(before, missing, pose(steps_[static_cast<std::size_t>(lo) - 1]), deadline))
      return false;

    const auto end_at = window_index_.find(after);
    if (end_at == window_index_.end()) return false;
    const std::vector<Entry>& ends = window_entries_[static_cast<std::size_t>(end_at->second)];
    const bool plan_ends = hi == last;
    const int next_pose = plan_ends ? -1 : pose(steps_[static_cast<std::size_t>(hi) + 1]);
    const double inertia_after = plan_ends ? 0.0 : model_.inertia(after);
    const auto [best_end, best_cost] = cheapest_entry(
        ends, plan_ends ? std::nullopt : std::optional<int>(next_pose), inertia_after);
    double current = 0.0;
    for (int k = lo; k <= std::min(hi + 1, last); ++k)
      current += motion_into(k);
    if (best_end < 0 || !(current - best_cost > tolerance_)) return false;
    // A path from `before` to `after` has as many tasks as the window: a unit's part in it
    // takes the same number of tasks whichever halves build it. The check keeps the plan's
    // length should that ever not hold.
    std::vector<Step> path;
    for (int id = end_at->second, e = best_end; id > 0;) {
      const Entry& entry =
          window_entries_[static_cast<std::size_t>(id)][static_cast<std::size_t>(e)];
      path.push_back(entry.step);
      id = entry.parent_state;
      e = entry.parent;
    }
    if (static_cast<int>(path.size()) != hi - lo + 1) return false;
    std::reverse(path.begin(), path.end());
    replace_steps(lo, path);
    return true;
  }

  /// The rules a window may use: those of its tasks' units that add only bits it adds.
  void collect_window_rules(int lo, int hi, const State& missing) {
    candidates_.clear();
    for (int k = lo; k <= hi; ++k) {
      const auto [first, end] = rules_.rules_of(rules_.rule(steps_[k].rule).unit);
      for (int r = first; r < end; ++r) {
        if ((rules_.rule(r).adds & missing) == rules_.rule(r).adds) candidates_.push_back(r);
      }
    }
    std::sort(candidates_.begin(), candidates_.end());
    candidates_.erase(std::unique(candidates_.begin(), candidates_.end()), candidates_.end());
  }

  /// The cheapest way to each state from `before` (at pose `start`) by the window's rules and
  /// each last pose: window_entries_, by state in window_index_. False at the deadline.
  bool search_window(const State& before, const State& missing, int start,
                     std::chrono::steady_clock::time_point deadline) {
    // The states by the bits they add to `before`: every task adds some, so each layer's
    // entries are final when it is reached.
    window_states_.clear();
    window_index_.clear();
    window_entries_.clear();
    std::vector<std::vector<int>> layers(static_cast<std::size_t>(missing.count()) + 1);
    const auto intern = [&](const State& s) {
      const auto [it, added] =
          window_index_.try_emplace(s, static_cast<int>(window_states_.size()));
      if (added) {
        window_states_.push_back(s);
        window_entries_.emplace_back();
        layers[static_cast<std::size_t>((s & missing).count())].push_back(it->second);
      }
      return it->second;
    };
    intern(before);
    window_entries_[0].push_back({start, 0.0, {}, -1, -1});
    std::uint64_t visited = 0;
    for (std::size_t layer = 0; layer + 1 < layers.size(); ++layer) {
      for (std::size_t at = 0; at < layers[layer].size(); ++at) {
        if (++visited % 64 == 0 && std::chrono::steady_clock::now() > deadline) return false;
        const int id = layers[layer][at];
        const State s = window_states_[static_cast<std::size_t>(id)];  // intern() may grow it
        const double inertia = model_.inertia(s);
        for (int r : candidates_) {
          const TaskRule<W>& rule = rules_.rule(r);
          if (rule.adds.intersects(s)) continue;
          const unsigned dirs = rules_.feasible_directions(s, rule);
          if (dirs == 0) continue;
          const int next = intern(s | rule.adds);
          for (int d = 0; d < rule.direction_count; ++d) {
            const int q = model_.pose_of(r, d);
            if (!(dirs & (1u << d)) || !model_.reachable(q)) continue;
            relax(id, inertia, next, q, Step{r, d});
          }
        }
      }
    }
    return true;
  }

  /// The entry of `entries` from which the step into pose `q` (none: no step follows) is
  /// cheapest, carrying `inertia`, and its cost then; -1 when no entry has a finite cost.
  std::pair<int, double> cheapest_entry(const std::vector<Entry>& entries, std::optional<int> q,
                                        double inertia) {
    int best = -1;
    double best_cost = kInfinity;
    for (int e = 0; e < static_cast<int>(entries.size()); ++e) {
      const Entry& entry = entries[static_cast<std::size_t>(e)];
      const double c = entry.cost + (q ? model_.motion(entry.pose, *q, inertia) : 0.0);
      if (c < best_cost) {
        best_cost = c;
        best = e;
      }
    }
    return {best, best_cost};
  }

  /// Lowers the cost of reaching window state `to` at pose `q` by `step` from window state
  /// `from`'s cheapest entry for it.
  void relax(int from, double inertia, int to, int q, Step step) {
    const auto [best_from, best_cost] =
        cheapest_entry(window_entries_[static_cast<std::size_t>(from)], q, inertia);
    if (best_from < 0) return;
    std::vector<Entry>& into = window_entries_[static_cast<std::size_t>(to)];
    const auto at =
        std::find_if(into.begin(), into.end(), [q](const Entry& e) { return e.pose == q; });
    const Entry candidate{q, best_cost, step, from, best_from};
    if (at == into.end()) {
      into.push_back(candidate);
    } else if (best_cost < at->cost) {
      *at = candidate;
    }
  }

  /// What moving the `length` tasks from `from` on so that they start at `to` saves (-infinity
  /// when a task would not apply), and the steps of the stretch it changes, from min(from, to).
  double saving_of(int from, int length, int to, std::vector<Step>& stretch) {
    const int lo = std::min(from, to);
    const int hi = std::max(from, to) + length - 1;
    const int last = static_cast<int>(steps_.size()) - 1;
    // The stretch's steps in their new order, by the positions they come from: the block
    // before the tasks it passes when it moves earlier, after them when it moves later.
    order_.clear();
    const auto add_block = [&] {
      for (int k = from; k < from + length; ++k)
        order_.push_back(k);
    };
    if (to < from) add_block();
    for (int k = lo; k <= hi; ++k) {
      if (k < from || k >= from + length) order_.push_back(k);
    }
    if (to > from) add_block();
    const std::vector<int>& order = order_;
    const auto pose_at = [&](int k) { return pose(steps_[static_cast<std::size_t>(k)]); };

    double before = 0.0;
    for (int k = lo; k <= std::min(hi + 1, last); ++k)
      before += motion_into(k);
    State s = states_[static_cast<std::size_t>(lo)];
    int previous = pose_at(lo - 1);
    double after = 0.0;
    stretch.clear();
    for (std::size_t k = 0; k < order.size(); ++k) {
      const Step& old = steps_[static_cast<std::size_t>(order[k])];
      std::optional<Step> step;
      if (length == 1 && order[k] == from) {
        // Between its new neighbours: the next task keeps its direction, so its pose.
        const int next_at = k + 1 < order.size() ? order[k + 1] : hi + 1;
        step = cheapest(s, piece(old), previous,
                        next_at <= last ? std::optional<int>(pose_at(next_at)) : std::nullopt);
      } else {
        step = applying(s, piece(old), direction(old));
      }
      if (!step) return -kInfinity;
      after += model_.motion(previous, pose(*step), model_.inertia(s));
      s |= rules_.rule(step->rule).adds;
      previous = pose(*step);
      stretch.push_back(*step);
    }
    if (hi + 1 <= last) after += model_.motion(previous, pose_at(hi + 1), model_.inertia(s));
    return before - after;
  }

  /// The improved plan, its cost summed anew; `plan` when no move was kept.
  Completion result(const Completion& plan) {
    if (moves_ == 0) return plan;
    Completion out;
    for (const Step& s : steps_)
      out.tasks.push_back(planned_task(rules_.rule(s.rule), s.slot));
    out.cost = total_cost();
    return out.cost < plan.cost ? out : plan;
  }

  const RuleTables<W>& rules_;
  TaskCostModel<W>& model_;
  std::vector<std::vector<int>> rules_of_piece_;
  std::vector<Step> steps_;
  std::vector<State> states_;  // states_[k]: after the first k steps
  std::vector<int> order_;     // saving_of's, kept for its capacity
  // reorder_if_cheaper's: the rules it may use, its states (interned) and their entries by pose
  std::vector<int> candidates_;
  std::vector<State> window_states_;
  std::unordered_map<State, int, StateHash<W>> window_index_;
  std::vector<std::vector<Entry>> window_entries_;
  double tolerance_ = 0.0;
  std::uint64_t moves_ = 0;
};

}  // namespace trussplan::detail
