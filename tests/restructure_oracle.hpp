// An independent oracle for the engines that plan from a partial structure (the restructuring
// planner and the advisor): memoised recursion over every sequence of removals and installations,
// with rules from AssemblyReplay and costs from CostEvaluator directly.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "trussplan/core/structure.hpp"
#include "trussplan/costs/cost_model.hpp"
#include "trussplan/search/reference_rules.hpp"

namespace trussplan::oracle {

/// Every sequence of removals, then (after the switch the job allows) every sequence of
/// installations, minimised by memoised recursion over (phase, state, last pose), with rules
/// from AssemblyReplay and costs from CostEvaluator directly: none of the engine's tables, sets,
/// bounds or search order.
class BruteForceRestructure {
 public:
  enum class Job { Disassemble, Repair, Teardown, Resume };

  BruteForceRestructure(const Structure& s, const CostEvaluator& costs, const CostWeights& weights)
      : s_(s), costs_(costs), weights_(weights), replay_(s) {}

  /// The cheapest plan of `job` from `start` after a task at `previous` (none: the first task pays
  /// nothing). What it memoised is kept while the job, the fixture and the strut stay the same.
  double run(Job job, const std::vector<PieceId>& start, PieceId fixture, StrutId strut = kNone,
             std::optional<Pose> previous = std::nullopt) {
    if (fixture != fixture_ || !removals_memoised_ || job != job_ || strut != strut_) {
      memo_.clear();
      deflection_.clear();
    }
    removals_memoised_ = true;
    job_ = job;
    fixture_ = fixture;
    strut_ = strut;
    replay_ = AssemblyReplay(s_);
    for (PieceId p : start)
      replay_.install(p);
    return removing(previous);
  }

  /// The cheapest completion of `start` by installations alone after a task at `previous` (none:
  /// the next task pays nothing), with `fixture` the first piece. Keeps what it memoised while
  /// the fixture stays the same.
  double completion(const std::vector<PieceId>& start, PieceId fixture,
                    std::optional<Pose> previous) {
    if (fixture != fixture_) {
      memo_.clear();
      deflection_.clear();
      removals_memoised_ = false;
    }
    fixture_ = fixture;
    replay_ = AssemblyReplay(s_);
    for (PieceId p : start)
      replay_.install(p);
    return installing(previous);
  }

 private:
  using MemoKey = std::tuple<bool, std::string, int, int, int>;
  MemoKey key(bool installing, const std::optional<Pose>& last) const {
    return {installing, replay_.key(), last ? last->cell.i : 1 << 20, last ? last->cell.j : 0,
            last ? last->direction.index() : -1};
  }

  double deflection() {
    if (replay_.empty() || !weights_.uses(CostTerm::Stability)) return 0.0;
    const auto it = deflection_.find(replay_.key());
    if (it != deflection_.end()) return it->second;
    const double d = costs_.stability(replay_.present_struts(), s_.piece(fixture_).nodes).cost();
    deflection_.emplace(replay_.key(), d);
    return d;
  }

  double step_cost(const std::optional<Pose>& last, Pose to, int moved, double inertia) {
    if (!last) return 0.0;
    return weights_.combine(costs_.task_costs(*last, to, moved, inertia, deflection()));
  }

  bool holds_strut() const {
    const std::vector<StrutId> present = replay_.present_struts();
    return std::binary_search(present.begin(), present.end(), strut_);
  }

  bool completable() {
    if (replay_.complete()) return true;
    const auto it = completable_.find(replay_.key());
    if (it != completable_.end()) return it->second;
    bool yes = false;
    for (PieceId p = 0; p < static_cast<PieceId>(s_.pieces().size()) && !yes; ++p) {
      if (!replay_.check(p).feasible()) continue;
      replay_.install(p);
      yes = completable();
      replay_.remove(p);
    }
    completable_.emplace(replay_.key(), yes);
    return yes;
  }

  double removing(const std::optional<Pose>& last) {
    if (job_ == Job::Disassemble && replay_.empty()) return 0.0;
    const MemoKey k = key(false, last);
    if (const auto it = memo_.find(k); it != memo_.end()) return it->second;
    double best = std::numeric_limits<double>::infinity();
    const bool may_switch = (job_ == Job::Repair && !holds_strut()) ||
                            (job_ == Job::Teardown && replay_.empty()) ||
                            (job_ == Job::Resume && completable());
    if (may_switch) {
      const double replacement =
          job_ == Job::Resume ? 0.0
                              : weights_.weights[index_of(CostTerm::Time)] * costs_.install_time(2);
      best = replacement + installing(last);
    }
    const double inertia = costs_.structure_inertia(replay_.present_struts());
    for (PieceId p = 0; p < static_cast<PieceId>(s_.pieces().size()); ++p) {
      if (!replay_.installed(p)) continue;
      const std::string before = replay_.key();
      replay_.remove(p);
      // The fixture (a half octahedron too) stays installed, unless it is the last piece.
      const bool fixture_ok = replay_.installed(fixture_) || replay_.empty();
      const AssemblyReplay::Verdict v = replay_.check(p);
      if (fixture_ok && v.feasible()) {
        const int moved = static_cast<int>(replay_.struts_added_by(p).size());
        for (Hour d : v.directions) {
          const Pose to{s_.piece(p).cell, d};
          if (!costs_.reachable(to)) continue;
          const double step = step_cost(last, to, moved, inertia);
          best = std::min(best, step + removing(to));
        }
      }
      replay_.install(p);
      EXPECT_EQ(replay_.key(), before);
    }
    memo_.emplace(k, best);
    return best;
  }

  double installing(const std::optional<Pose>& last) {
    if (replay_.complete()) return 0.0;
    const MemoKey k = key(true, last);
    if (const auto it = memo_.find(k); it != memo_.end()) return it->second;
    double best = std::numeric_limits<double>::infinity();
    const bool empty = replay_.empty();
    const double inertia = costs_.structure_inertia(replay_.present_struts());
    for (PieceId p = 0; p < static_cast<PieceId>(s_.pieces().size()); ++p) {
      if (empty && p != fixture_) continue;
      const AssemblyReplay::Verdict v = replay_.check(p);
      if (!v.feasible()) continue;
      const int moved = static_cast<int>(replay_.struts_added_by(p).size());
      replay_.install(p);
      for (Hour d : v.directions) {
        const Pose to{s_.piece(p).cell, d};
        if (!costs_.reachable(to)) continue;
        const double step = step_cost(last, to, moved, inertia);
        best = std::min(best, step + installing(to));
      }
      replay_.remove(p);
    }
    memo_.emplace(k, best);
    return best;
  }

  const Structure& s_;
  const CostEvaluator& costs_;
  const CostWeights& weights_;
  AssemblyReplay replay_;
  Job job_ = Job::Disassemble;
  PieceId fixture_ = kNone;
  StrutId strut_ = kNone;
  bool removals_memoised_ = false;  // memo_'s removing entries are job_'s (fixture_, strut_)
  std::map<MemoKey, double> memo_;
  std::map<std::string, double> deflection_;
  std::map<std::string, bool> completable_;
};

}  // namespace trussplan::oracle
