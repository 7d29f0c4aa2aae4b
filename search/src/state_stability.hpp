// The stability cost of every state of an alive graph, analysed once each and in parallel: what
// the engines over a whole graph (the DP's cost-to-go table, the Pareto passes) pay per edge into
// a state, looked up by the state's id instead of a memo keyed by the state.
#pragma once

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

#include "budget_poll.hpp"
#include "task_cost_model.hpp"
#include "trussplan/search/state_graph.hpp"

namespace trussplan::detail {

/// `deflection[id]`: the deflection of `graph`'s state `id` with `first`'s nodes fixed (+inf for
/// a mechanism; 0 for the source, the empty state, which no task pays for). Each state is its own
/// analysis, so the values do not depend on `threads`. Stops between chunks when the budget's
/// time runs out.
template <int W>
RunStatus deflections_of_states(const AliveGraph<W>& graph, TaskCostModel<W>& model, PieceId first,
                                const Budget& budget, int threads,
                                std::vector<double>& deflection) {
  using Id = typename AliveGraph<W>::Id;
  const std::size_t n = graph.size();
  deflection.assign(n, 0.0);
  std::atomic<std::size_t> next{0};
  std::atomic<std::uint64_t> analysed{0};
  std::atomic<RunStatus> stopped{RunStatus::Complete};
  const auto work = [&] {
    while (stopped.load(std::memory_order_relaxed) == RunStatus::Complete) {
      const std::size_t begin = next.fetch_add(kPollInterval);
      if (begin >= n) return;
      const RunStatus status = budget.check_time();
      if (status != RunStatus::Complete) {
        stopped.store(status);
        return;
      }
      const std::size_t end = std::min(n, begin + kPollInterval);
      for (std::size_t id = begin; id < end; ++id) {
        if (id == graph.source()) continue;
        deflection[id] = model.deflection(graph.state(static_cast<Id>(id)), first);
        analysed.fetch_add(1, std::memory_order_relaxed);
      }
    }
  };
  std::vector<std::thread> helpers;
  for (int t = 1; t < threads && static_cast<std::size_t>(t) * kPollInterval < n; ++t)
    helpers.emplace_back(work);
  work();
  for (std::thread& t : helpers)
    t.join();
  model.count_analyses(analysed.load());
  return stopped.load();
}

/// `out[id]`: what `model` charges for entering state `id` on stability (deflections_of_states,
/// weighted). `known`, when given, holds the deflections of an earlier pass over the same graph
/// with the same fixture (DeflectionsByFixture), and receives them when it is empty.
template <int W>
RunStatus stability_of_states(const AliveGraph<W>& graph, TaskCostModel<W>& model, PieceId first,
                              const Budget& budget, int threads, std::vector<double>& out,
                              std::vector<double>* known = nullptr) {
  std::vector<double> own;
  std::vector<double>& deflection = known != nullptr ? *known : own;
  if (deflection.size() != graph.size()) {
    const RunStatus status =
        deflections_of_states(graph, model, first, budget, threads, deflection);
    if (status != RunStatus::Complete) {
      deflection.clear();
      return status;
    }
  }
  out.resize(deflection.size());
  for (std::size_t id = 0; id < deflection.size(); ++id)
    out[id] = id == graph.source() ? 0.0 : model.weighted_stability(deflection[id]);
  return RunStatus::Complete;
}

}  // namespace trussplan::detail
