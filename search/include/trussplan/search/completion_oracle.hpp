// The one question every engine asks of the state graph: can this state still be completed?
//
// Two answers to it, both exact:
// - From the complete backward enumeration (every state from which the truss can be completed),
//   when it has been built: one hash probe. DP and the counts need that set anyway.
// - Lazily, for trusses whose backward set does not fit: the monotone dead-end test
//   (dead_ends.hpp) rejects most dead ends at once, and a depth-first search for a completion
//   settles the rest, memoising every state it proves completable or dead. On the NASA truss a
//   forward walk through the states the test passes meets only 19 of the 21.9 million dead ends
//   (docs/search.md), so the search almost never backtracks and a query costs about one
//   successor walk per task left.
//
// The lazy search obeys a budget: when it runs out it answers "completable" (so an engine that
// prunes on "no" stays exact) and reports the stop through status(); engines check it with their
// own polls.
#pragma once

#include <cstdint>
#include <vector>

#include "trussplan/search/budget.hpp"
#include "trussplan/search/dead_ends.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/rules.hpp"
#include "trussplan/search/state_set.hpp"

namespace trussplan {

template <int W>
class CompletionOracle {
 public:
  using State = Bits<W>;

  /// The lazy oracle: nothing enumerated up front.
  explicit CompletionOracle(const RuleTables<W>& rules) : rules_(rules), test_(rules) {}

  /// The exact set of `backward` (a complete backward enumeration of `rules`), which the oracle
  /// keeps a reference to for the engines that need it whole (backward()).
  CompletionOracle(const RuleTables<W>& rules, const LayeredStates<W>& backward)
      : rules_(rules), test_(rules), backward_(&backward) {
    std::size_t total = 0;
    for (const auto& layer : backward.layers)
      total += layer.size();
    completable_.reset(total);
    for (const auto& layer : backward.layers)
      completable_.insert_all(layer, [](const State&) {});
  }

  /// Budget for the lazy searches (none by default); clears an earlier stop.
  void set_budget(const Budget& budget) {
    budget_ = budget;
    status_ = RunStatus::Complete;
  }

  bool can_complete(const State& s) {
    if (backward_ != nullptr) return completable_.contains(s);
    if (s == rules_.complete_state() || completable_.contains(s)) return true;
    if (test_.dead(s) || dead_.contains(s)) return false;
    return search(s);
  }

  /// States known to be completable: all of them with the backward set, those proven so far
  /// by the lazy one.
  std::size_t known_completable() const { return completable_.size(); }
  /// False only for states that cannot be completed; with the backward set exactly
  /// can_complete, lazily the dead-end test and what earlier searches proved, with no search.
  /// A* prunes on this: it needs no proof that a state can be completed, only that it cannot,
  /// and the test alone lets few dead ends through (19 on the NASA truss).
  bool may_complete(const State& s) const {
    if (backward_ != nullptr) return completable_.contains(s);
    return !test_.dead(s) && !dead_.contains(s);
  }

  /// may_complete for the successors of one state s: prepare(s, c) once, then
  /// may_complete_after(c, next, rule_index) for each state `next` that a task makes of s (the
  /// dead-end test's word-parallel form, dead_after).
  using Context = typename DeadEndTest<W>::Context;
  void prepare(const State& s, Context& c) const {
    if (backward_ == nullptr) test_.prepare(s, c);
  }
  bool may_complete_after(const Context& c, const State& next, int rule_index) const {
    if (backward_ != nullptr) return completable_.contains(next);
    return !test_.dead_after(c, rule_index) && !dead_.contains(next);
  }

  /// The complete backward enumeration, or nullptr for the lazy oracle.
  const LayeredStates<W>* backward() const { return backward_; }
  bool lazy() const { return backward_ == nullptr; }
  /// Complete, or why a lazy search stopped early.
  RunStatus status() const { return status_; }
  std::size_t memory_bytes() const {
    return completable_.memory_bytes() + dead_.memory_bytes() + stack_.capacity() * sizeof(Frame) +
           successors_.capacity() * sizeof(State);
  }
  /// Lazy searches run, and states they expanded.
  std::uint64_t searches() const { return searches_; }
  std::uint64_t expansions() const { return expansions_; }

 private:
  static constexpr std::uint64_t kPollInterval = 4096;

  struct Frame {
    std::size_t first;  // this frame's successors in successors_: [first, end)
    std::size_t end;
    std::size_t next;
  };

  /// Depth-first search from `start` for the complete state, through states neither the test
  /// nor the memo rules out. Every state on the path to a completion is completable; every state
  /// whose successors all fail is dead.
  bool search(const State& start) {
    ++searches_;
    stack_.clear();
    successors_.clear();
    push(start);
    while (!stack_.empty()) {
      Frame& top = stack_.back();
      if (top.next == top.end) {
        remember(dead_, state_of(stack_.size() - 1, start));
        successors_.resize(top.first);
        stack_.pop_back();
        continue;
      }
      const State next = successors_[top.next++];
      if (next == rules_.complete_state() || completable_.contains(next)) {
        for (std::size_t k = 0; k < stack_.size(); ++k)
          remember(completable_, state_of(k, start));
        return true;
      }
      if (dead_.contains(next)) continue;  // push() left out those the test rules out
      if (++expansions_ % kPollInterval == 0 && status_ == RunStatus::Complete) {
        status_ = budget_.check_time();
        if (status_ == RunStatus::Complete && budget_.memory_exceeded(memory_bytes()))
          status_ = RunStatus::OutOfMemory;
      }
      if (status_ != RunStatus::Complete) return true;  // unknown: never prune on it
      path_.resize(stack_.size());
      path_.back() = successors_[top.next - 1];
      push(next);
    }
    return false;
  }

  /// Adds `s` to a memo unless the table's doubling would pass the budget: the memo only saves
  /// searches, so a full one stops growing (and the oracle reports the stop) but stays exact.
  void remember(FlatStateSet<W>& memo, const State& s) {
    const std::size_t growth = memo.next_growth_bytes();
    if (growth > (std::size_t{1} << 20) && budget_.memory_exceeded(memory_bytes(), growth)) {
      status_ = RunStatus::OutOfMemory;
      return;
    }
    memo.insert(s);
  }

  /// The state of stack frame k (frame 0 is the start; frame k > 0 was entered through path_).
  const State& state_of(std::size_t k, const State& start) const {
    return k == 0 ? start : path_[k - 1];
  }

  /// A frame for `s`, with its successors that the dead-end test passes.
  void push(const State& s) {
    const std::size_t first = successors_.size();
    test_.prepare(s, successors_of_);
    rules_.for_each_successor(s, [&](int rule, const State& next, unsigned) {
      if (!test_.dead_after(successors_of_, rule)) successors_.push_back(next);
    });
    stack_.push_back({first, successors_.size(), first});
  }

  const RuleTables<W>& rules_;
  DeadEndTest<W> test_;
  const LayeredStates<W>* backward_ = nullptr;
  FlatStateSet<W> completable_;
  FlatStateSet<W> dead_;
  Budget budget_;
  RunStatus status_ = RunStatus::Complete;
  std::vector<Frame> stack_;
  std::vector<State> successors_;
  typename DeadEndTest<W>::Context successors_of_;  // of the state push() is framing
  std::vector<State> path_;                         // path_[k]: the state of frame k + 1
  std::uint64_t searches_ = 0;
  std::uint64_t expansions_ = 0;
};

}  // namespace trussplan
