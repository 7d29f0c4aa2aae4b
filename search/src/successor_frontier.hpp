// The tasks that apply as a walk installs one piece after another (a dive), kept up to date
// rather than found afresh at each step.
//
// A task applies when its unit is in the state the task needs, an installed piece holds it
// (attachment or support) and one of its directions is clear. Installing only adds bits: it
// leaves every other unit as it was, never detaches a task and never unblocks a direction. So
// after a task at unit u the only tasks that can have begun to apply are u's own and those whose
// attachment reads u (RuleTables::rules_reading); every other task that applies applied before.
// A step tests those and the tasks that applied, a few hundred rules, where the walk over every
// unit tests them all: 12,000 rules of 128 words on the 18-ring.
//
// States of up to RuleTables::kKernelWords words keep the vector kernel's walk over every rule,
// which is faster there than any bookkeeping.
#pragma once

#include <algorithm>
#include <vector>

#include "trussplan/search/rules.hpp"

namespace trussplan::detail {

template <int W>
class SuccessorFrontier {
 public:
  using State = Bits<W>;

  /// The tasks that apply in `s`, which is not the empty state.
  SuccessorFrontier(const RuleTables<W>& rules, const State& s) : rules_(rules), state_(s) {
    if constexpr (kIncremental) {
      rules.for_each_successor(s, [&](int rule, const State&, unsigned dirs) {
        applying_.push_back({rule, dirs});
      });
    }
  }

  const State& state() const { return state_; }

  /// Calls f(rule_index, successor, direction_mask) for every task that applies in state(), in
  /// the order of RuleTables::for_each_successor.
  template <typename F>
  void for_each_successor(F&& f) const {
    if constexpr (kIncremental) {
      for (const Applying& a : applying_)
        f(a.rule, state_ | rules_.rule(a.rule).adds, a.dirs);
    } else {
      rules_.for_each_successor(state_, f);
    }
  }

  /// Moves on to `next`, what task `rule_index` (one that applied) makes of state().
  void install(int rule_index, const State& next) {
    state_ = next;
    if constexpr (!kIncremental) return;
    const UnitId unit = rules_.rule(rule_index).unit;
    std::vector<Applying> kept;
    kept.reserve(applying_.size() + 16);
    for (const Applying& a : applying_) {
      if (rules_.rule(a.rule).unit == unit) continue;  // tested below, with the unit's own
      if (const unsigned dirs = directions(a.rule); dirs != 0) kept.push_back({a.rule, dirs});
    }
    const std::size_t old = kept.size();
    const auto [first, last] = rules_.rules_of(unit);
    for (int r = first; r < last; ++r)
      consider(r, kept, old);
    for (const int r : rules_.rules_reading(unit))
      consider(r, kept, old);
    const auto by_rule = [](const Applying& a, const Applying& b) { return a.rule < b.rule; };
    std::sort(kept.begin() + static_cast<std::ptrdiff_t>(old), kept.end(), by_rule);
    std::inplace_merge(kept.begin(), kept.begin() + static_cast<std::ptrdiff_t>(old), kept.end(),
                       by_rule);
    applying_ = std::move(kept);
  }

 private:
  // RuleTables::for_each_successor walks the units, and so the rules, in index order past the
  // kernel's width; the frontier keeps that order.
  static constexpr bool kIncremental = W > RuleTables<W>::kKernelWords;

  struct Applying {
    int rule;
    unsigned dirs;
  };

  unsigned directions(int rule) const {
    return rules_.feasible_directions(state_, rules_.rule(rule));
  }

  /// Adds `rule` when it applies and is not among kept's first `old` entries or added since.
  void consider(int rule, std::vector<Applying>& kept, std::size_t old) const {
    const unsigned dirs = directions(rule);
    if (dirs == 0) return;
    const auto end = kept.begin() + static_cast<std::ptrdiff_t>(old);
    const auto at = std::lower_bound(kept.begin(), end, rule,
                                     [](const Applying& a, int r) { return a.rule < r; });
    if (at != end && at->rule == rule) return;
    for (auto k = end; k != kept.end(); ++k) {
      if (k->rule == rule) return;
    }
    kept.push_back({rule, dirs});
  }

  const RuleTables<W>& rules_;
  State state_;
  std::vector<Applying> applying_;  // by increasing rule index
};

}  // namespace trussplan::detail
