// A stopped search's best plan made cheaper by moving blocks of tasks (an "or-opt" pass).
//
// Each block of one to kLongestBlock consecutive tasks in turn is taken out and put back at
// each other place within kWindow tasks of its own. Every task keeps its approach direction and
// must still apply where it lands (installing a task can block another's direction, and
// removing one can detach another), except a block of one task, which takes whichever of its
// feasible, reachable directions is cheapest between its new neighbours. Only the states
// between the two places change, so a move is checked and priced on that stretch alone; the
// cheapest move of each block is kept when it lowers the plan's cost. Passes repeat until one
// keeps no move or the deadline passes.
//
// The first task stays where it is: it pays nothing, and it is the fixture of the stability
// term. A plan that weighs stability is left as it is (every moved state would need a
// structural analysis). The install charge needs no pricing: whatever the order, each strut
// past the first task's is installed once.
#pragma once

#include <chrono>
#include <cmath>
#include <optional>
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
    for (std::size_t k = 0; k < best.size(); ++k) {
      const auto at = static_cast<std::size_t>(best_lo) + k;
      steps_[at] = best[k];
      states_[at + 1] = states_[at] | rules_.rule(best[k].rule).adds;
    }
    ++moves_;
    return true;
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
  double tolerance_ = 0.0;
  std::uint64_t moves_ = 0;
};

}  // namespace trussplan::detail
