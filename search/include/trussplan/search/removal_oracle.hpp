// The mirror of the completion oracle (completion_oracle.hpp) for removals: can this state still
// be taken down to the fixture alone (and then to the empty state), that is, can it be reached
// from the fixture by assembly? Disassembly and teardown keep their removals in such states; on
// one-word trusses repair.cpp has them all (the alive set), past one word they do not fit and
// this answers lazily.
//
// - The monotone test: every piece was attached, when it was installed, to pieces installed
//   before it (a tetrahedron to a face neighbour, a pentahedron or first half to two of its
//   supporting tetrahedra, a second half to its first), so in a state reachable from the fixture
//   the closure of the fixture under "attaches to what is already there" is the whole state.
//   Removals only shrink a state and so the closure of what stays: a piece outside it stays
//   outside it until it comes off, and the state it comes off from is not reachable either.
//   Clearance is left out: removals only make more room.
// - A depth-first search over removals (rules.for_each_predecessor) for the fixture alone,
//   through states the test and the memo pass, memoising what it proves either way. Clearance
//   only loosens as pieces come off, so the test misses few dead ends and the search rarely
//   backtracks.
//
// Like CompletionOracle, the search obeys a budget: out of it, it answers "yes" (an engine that
// prunes on "no" stays exact) and reports the stop through status().
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "trussplan/search/budget.hpp"
#include "trussplan/search/rules.hpp"
#include "trussplan/search/state_set.hpp"

namespace trussplan {

template <int W>
class RemovalOracle {
 public:
  using State = Bits<W>;

  /// `fixture_bits`: the fixture's first-piece bits (none: any piece may be the last).
  RemovalOracle(const RuleTables<W>& rules, const State& fixture_bits)
      : rules_(rules), fixture_(fixture_bits) {
    const Structure& s = rules.structure();
    units_.resize(s.units().size());
    for (std::size_t u = 0; u < s.units().size(); ++u) {
      units_[u].offset = rules.layout().offset(static_cast<UnitId>(u));
      units_[u].octahedron = s.units()[u].kind == UnitKind::Octahedron;
    }
    for (const TaskRule<W>& r : rules.rules()) {
      UnitWays& u = units_[static_cast<std::size_t>(r.unit)];
      u.mask = r.unit_mask;
      switch (r.role) {
        case TaskRole::Tetrahedron:
          u.attach_any = r.attach_any;
          break;
        case TaskRole::PeripheralPentahedron:
          u.support[0] = r.support;
          break;
        case TaskRole::FirstHalf:
          u.support[static_cast<std::size_t>(kApexSlotOfHalfCode[r.adds.field6(u.offset)])] =
              r.support;
          break;
        case TaskRole::SecondHalf:
          break;
      }
    }
    // Which units may attach to each: those whose attachment or support masks hold its bits.
    for (std::size_t v = 0; v < units_.size(); ++v) {
      State needs = units_[v].attach_any;
      for (const State& support : units_[v].support)
        needs |= support;
      for (std::size_t u = 0; u < units_.size(); ++u) {
        if (u != v && needs.intersects(units_[u].mask))
          units_[u].dependents.push_back(static_cast<std::uint32_t>(v));
      }
      if (fixture_.intersects(units_[v].mask)) fixture_unit_ = static_cast<std::uint32_t>(v);
    }
  }

  void set_budget(const Budget& budget) {
    budget_ = budget;
    status_ = RunStatus::Complete;
  }

  /// False when the monotone test proves `s` cannot be taken down to the fixture: the closure
  /// of the fixture, grown unit by unit from each unit closed to those that may attach to it.
  bool passes_test(const State& s) const {
    if (s.none() || fixture_.none()) return true;  // no fixture: no root to close from
    if ((s & fixture_) != fixture_) return false;
    State closed = s & units_[fixture_unit_].mask;  // a half octahedron closes with its second
    queue_.assign(1, fixture_unit_);
    for (std::size_t head = 0; head < queue_.size(); ++head) {
      for (const std::uint32_t v : units_[queue_[head]].dependents) {
        const UnitWays& w = units_[v];
        if (!s.intersects(w.mask) || closed.intersects(w.mask) || !attaches(w, s, closed)) continue;
        closed |= s & w.mask;
        queue_.push_back(v);
      }
    }
    return closed == s;
  }

  /// Exact: whether `s` can be taken down to the fixture (and so to the empty state).
  bool can_take_down(const State& s) {
    if (s.none() || s == fixture_ || reachable_.contains(s)) return true;
    if (dead_.contains(s) || !passes_test(s)) return false;
    return search(s);
  }
  /// False only for states that cannot be taken down: the test and what searches proved.
  bool may_take_down(const State& s) const {
    return s.none() || (passes_test(s) && !dead_.contains(s));
  }

  RunStatus status() const { return status_; }
  std::size_t memory_bytes() const {
    return reachable_.memory_bytes() + dead_.memory_bytes() + stack_.capacity() * sizeof(Frame) +
           (predecessors_.capacity() + path_.capacity()) * sizeof(State);
  }
  std::uint64_t searches() const { return searches_; }
  std::uint64_t expansions() const { return expansions_; }

 private:
  static constexpr std::uint64_t kPollInterval = 4096;

  struct UnitWays {
    int offset = 0;
    bool octahedron = false;
    State mask;
    State attach_any;              // a tetrahedron: any of these
    std::array<State, 6> support;  // two of these: a pentahedron's [0], an octahedron's by apex
    std::vector<std::uint32_t> dependents;  // the units that may attach to this one
  };

  static bool attaches(const UnitWays& w, const State& s, const State& closed) {
    if (w.attach_any.any()) return closed.intersects(w.attach_any);
    if (!w.octahedron) return closed.shares_two(w.support[0]);
    const unsigned code = s.field6(w.offset);
    if (code != 63u) {
      const int slot = kApexSlotOfHalfCode[code];
      return slot >= 0 && closed.shares_two(w.support[static_cast<std::size_t>(slot)]);
    }
    for (const State& support : w.support) {  // either half may have come first
      if (closed.shares_two(support)) return true;
    }
    return false;
  }

  struct Frame {
    std::size_t first;  // this frame's predecessors in predecessors_: [first, end)
    std::size_t end;
    std::size_t next;
  };

  bool search(const State& start) {
    ++searches_;
    stack_.clear();
    predecessors_.clear();
    path_.clear();
    if (push(start)) return remember_path(start);
    while (!stack_.empty()) {
      Frame& top = stack_.back();
      if (top.next == top.end) {
        remember(dead_, state_of(stack_.size() - 1, start));
        predecessors_.resize(top.first);
        stack_.pop_back();
        continue;
      }
      const State next = predecessors_[top.next++];
      if (next == fixture_ || reachable_.contains(next)) return remember_path(start);
      if (dead_.contains(next) || !passes_test(next)) continue;
      if (++expansions_ % kPollInterval == 0 && status_ == RunStatus::Complete) {
        status_ = budget_.check_time();
        if (status_ == RunStatus::Complete && budget_.memory_exceeded(memory_bytes()))
          status_ = RunStatus::OutOfMemory;
      }
      if (status_ != RunStatus::Complete) return true;  // unknown: never prune on it
      path_.resize(stack_.size());
      path_.back() = next;
      if (push(next)) return remember_path(start);
    }
    return false;
  }

  /// Every state on the stack can be taken down.
  bool remember_path(const State& start) {
    for (std::size_t k = 0; k < stack_.size(); ++k)
      remember(reachable_, state_of(k, start));
    return true;
  }

  void remember(FlatStateSet<W>& memo, const State& s) {
    const std::size_t growth = memo.next_growth_bytes();
    if (growth > (std::size_t{1} << 20) && budget_.memory_exceeded(memory_bytes(), growth)) {
      status_ = RunStatus::OutOfMemory;
      return;
    }
    memo.insert(s);
  }

  const State& state_of(std::size_t k, const State& start) const {
    return k == 0 ? start : path_[k - 1];
  }

  /// Pushes the frame of `s`; true when one of its removals empties it (it is the last piece,
  /// the fixture or, with none, any), so that it is proven.
  bool push(const State& s) {
    const std::size_t first = predecessors_.size();
    bool emptied = false;
    rules_.for_each_predecessor(s, [&](int, const State& before, unsigned) {
      if (before.none()) {
        emptied = true;
        return;
      }
      if ((before & fixture_) != fixture_) return;  // the fixture stays to the end
      predecessors_.push_back(before);
    });
    stack_.push_back({first, predecessors_.size(), first});
    return emptied;
  }

  const RuleTables<W>& rules_;
  State fixture_;
  std::vector<UnitWays> units_;
  std::uint32_t fixture_unit_ = 0;
  mutable std::vector<std::uint32_t> queue_;
  FlatStateSet<W> reachable_;
  FlatStateSet<W> dead_;
  Budget budget_;
  RunStatus status_ = RunStatus::Complete;
  std::vector<Frame> stack_;
  std::vector<State> predecessors_;
  std::vector<State> path_;  // path_[k]: the state of frame k + 1
  std::uint64_t searches_ = 0;
  std::uint64_t expansions_ = 0;
};

}  // namespace trussplan
