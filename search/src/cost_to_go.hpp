// The optimal cost-to-go V(S, p) of every alive state S and every pose p of a task that leads
// into it: what the dynamic programme of planner.cpp solves, and what the advisor looks up.
//
// V(S, p) = min over tasks (S -> T, pose q) of motion(p, q, I(S)) + install + stability(T)
// + V(T, q), and V(goal, .) = 0. The alive graph's ids are a topological order, so one pass from
// the last id to the first fills the table.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "budget_poll.hpp"
#include "state_stability.hpp"
#include "task_cost_model.hpp"
#include "trussplan/search/budget.hpp"
#include "trussplan/search/state_graph.hpp"

namespace trussplan::detail {

/// The poses of the tasks that lead into each state of `graph`, ascending and deduplicated.
template <int W>
std::vector<std::vector<int>> entry_poses(const RuleTables<W>& rules, const AliveGraph<W>& graph,
                                          const TaskCostModel<W>& model) {
  std::vector<std::vector<int>> entry(graph.size());
  for (typename AliveGraph<W>::Id id = 0; id < graph.size(); ++id) {
    for (const auto& e : graph.out_edges(id)) {
      const TaskRule<W>& r = rules.rule(e.rule);
      for (int d = 0; d < r.direction_count; ++d) {
        if (e.directions & (1u << d)) entry[e.target].push_back(model.pose_of(e.rule, d));
      }
    }
  }
  for (auto& poses : entry) {
    std::sort(poses.begin(), poses.end());
    poses.erase(std::unique(poses.begin(), poses.end()), poses.end());
    poses.shrink_to_fit();
  }
  return entry;
}

template <int W>
class CostToGoTable {
 public:
  using Id = typename AliveGraph<W>::Id;

  /// A task out of a state into an alive one, with what it pays besides the motion to it.
  struct Candidate {
    int pose;
    double rest;  // install + stability of the target + the target's value
    std::int32_t rule;
    int slot;
    Id target;
  };

  /// `first` is the fixture of the stability analyses (any piece when stability does not count).
  /// The graph and the model must outlive the table.
  CostToGoTable(const RuleTables<W>& rules, const AliveGraph<W>& graph, TaskCostModel<W>& model,
                PieceId first)
      : rules_(rules), graph_(graph), model_(model), first_(first), pose_free_(model.pose_free()) {}

  /// Fills the table; stops early (returning why) when `budget` runs out. `held_bytes`: what the
  /// caller holds besides the graph; the budget covers it, the graph, the entry poses, the values
  /// and the model's memo tables. The stability analyses run on `threads` threads.
  RunStatus build(const Budget& budget, std::size_t held_bytes, int threads = 1) {
    const std::size_t n = graph_.size();
    if (!graph_.feasible()) return RunStatus::Complete;
    bytes_ = held_bytes + graph_.memory_bytes() + 2 * n * sizeof(std::vector<int>);
    RunStatus status = budget_status(budget, bytes_ + model_.memo_bytes());
    if (status != RunStatus::Complete) return status;
    fill_entry_poses();
    if ((status = fill_stability(budget, threads)) != RunStatus::Complete) return status;
    value_.assign(n, {});
    std::vector<Candidate> candidates;
    for (Id id = static_cast<Id>(n); id-- > 0;) {
      if (id % kPollInterval == 0 &&
          (status = budget_status(budget, bytes_ + model_.memo_bytes())) != RunStatus::Complete) {
        return status;
      }
      value_[id].assign(entry_[id].size(), kInfinity);
      bytes_ += value_[id].capacity() * sizeof(double);
      if (id == graph_.goal()) {
        std::fill(value_[id].begin(), value_[id].end(), 0.0);
        continue;
      }
      if (id == graph_.source()) break;
      gather(id, false, candidates);
      const double inertia = model_.inertia(graph_.state(id));
      for (std::size_t k = 0; k < entry_[id].size(); ++k) {
        double best = kInfinity;
        const auto motions = model_.motions_from(entry_[id][k]);
        for (const Candidate& c : candidates)
          best = std::min(best, motions.to(c.pose, inertia) + c.rest);
        value_[id][k] = best;
        ++values_;
      }
    }
    return RunStatus::Complete;
  }

  /// The poses of the tasks that lead into `id`, ascending: where value() is defined.
  const std::vector<int>& entry_poses(Id id) const { return entry_[id]; }
  /// V(id, pose); +inf when no task at `pose` leads into `id`.
  double value(Id id, int pose) const {
    if (pose_free_) return value_[id].empty() ? kInfinity : value_[id][0];
    const auto& poses = entry_[id];
    const auto at = std::lower_bound(poses.begin(), poses.end(), pose);
    if (at == poses.end() || *at != pose) return kInfinity;
    return value_[id][static_cast<std::size_t>(at - poses.begin())];
  }
  /// The tasks out of `id` at reachable poses into states with a finite value. The first task of
  /// an assembly (`first_task`) pays nothing.
  void gather(Id id, bool first_task, std::vector<Candidate>& out) {
    out.clear();
    const std::vector<std::uint64_t> present = model_.present(graph_.state(id));
    for (const auto& e : graph_.out_edges(id)) {
      const TaskRule<W>& r = rules_.rule(e.rule);
      const double paid = first_task ? 0.0
                                     : model_.install(model_.struts_added(present, e.rule)) +
                                           stability_of(e.target);
      for (int d = 0; d < r.direction_count; ++d) {
        if (!(e.directions & (1u << d))) continue;
        const int q = model_.pose_of(e.rule, d);
        if (!model_.reachable(q)) continue;
        const double rest = paid + value(e.target, q);
        if (rest < kInfinity) out.push_back({q, rest, e.rule, d, e.target});
      }
    }
  }
  std::uint64_t values_computed() const { return values_; }
  /// The weighted stability of the state `id` (0 without the stability term).
  double stability_of(Id id) const { return stability_.empty() ? 0.0 : stability_[id]; }
  /// The peak counted against the budget (without the model's memo tables).
  std::size_t bytes() const { return bytes_; }

 private:
  const RuleTables<W>& rules_;
  const AliveGraph<W>& graph_;
  TaskCostModel<W>& model_;
  /// Entry poses of each state (poses of the tasks that lead into it), deduplicated. Where no
  /// term depends on the pose, each state has the one entry pose 0, standing for all of them
  /// (value() then ignores the pose it is given).
  void fill_entry_poses() {
    const std::size_t n = graph_.size();
    if (pose_free_) {
      entry_.assign(n, std::vector<int>{0});
      bytes_ += n * sizeof(int);
      return;
    }
    entry_ = detail::entry_poses(rules_, graph_, model_);
    for (const auto& poses : entry_)
      bytes_ += poses.capacity() * sizeof(int);
  }

  /// The stability of every state (state_stability.hpp).
  RunStatus fill_stability(const Budget& budget, int threads) {
    if (!model_.weights().uses(CostTerm::Stability)) return RunStatus::Complete;
    bytes_ += graph_.size() * sizeof(double);
    return stability_of_states(graph_, model_, first_, budget, threads, stability_);
  }

  PieceId first_;
  bool pose_free_ = false;
  std::vector<double> stability_;  // by state id, when the stability term counts
  std::vector<std::vector<int>> entry_;
  std::vector<std::vector<double>> value_;
  std::uint64_t values_ = 0;
  std::size_t bytes_ = 0;
};

}  // namespace trussplan::detail
