#include "trussplan/search/state_graph.hpp"

#include <algorithm>
#include <bit>

#include "cost_to_go.hpp"

namespace trussplan {

template <int W>
AliveGraph<W> AliveGraph<W>::build(const RuleTables<W>& rules, const LayeredStates<W>& backward,
                                   std::optional<PieceId> first_piece, const Budget& budget,
                                   std::size_t held_bytes) {
  CompletionOracle<W> oracle(rules, backward);
  return build(rules, oracle, first_piece, budget, held_bytes);
}

template <int W>
AliveGraph<W> AliveGraph<W>::build(const RuleTables<W>& rules, CompletionOracle<W>& oracle,
                                   std::optional<PieceId> first_piece, const Budget& budget,
                                   std::size_t held_bytes) {
  constexpr Id kPollInterval = 4096;
  AliveGraph g;
  g.registry_ = StateRegistry<W>(budget.id_limit(kAbsent));
  const int tasks = rules.task_count();
  g.layer_begin_.push_back(0);
  g.edge_begin_.push_back(0);
  if (!oracle.can_complete(State{})) return no_states();
  std::optional<State> first;
  if (first_piece) first = first_piece_state(rules, *first_piece);

  if (const LayeredStates<W>* backward = oracle.backward()) {
    std::size_t total = 0;
    for (const auto& layer : backward->layers)
      total += layer.size();
    const std::size_t registry_bytes = total * (sizeof(State) + 2 * sizeof(Id));
    if (budget.memory_exceeded(oracle.memory_bytes() + held_bytes, registry_bytes)) {
      return no_states(RunStatus::OutOfMemory);
    }
    g.registry_.reserve(total);
  }
  g.registry_.intern(State{});
  for (int k = 0; k <= tasks; ++k) {
    const Id begin = g.layer_begin_.back();
    const Id end = static_cast<Id>(g.registry_.size());
    g.layer_begin_.push_back(end);
    if (begin == end) break;
    for (Id id = begin; id < end; ++id) {
      // A state has at most one successor per rule: where they might not all get an id, the
      // build stops as out of memory, before the registry would refuse one.
      const bool ids_left =
          k == tasks || g.registry_.size() + rules.rules().size() <= g.registry_.id_limit();
      if (id % kPollInterval == 0 || !ids_left) {
        g.status_ = detail::budget_status(
            budget, g.memory_bytes() + oracle.memory_bytes() + held_bytes, oracle.status());
        if (!ids_left) g.status_ = RunStatus::OutOfMemory;
        if (g.status_ != RunStatus::Complete) {
          return no_states(g.status_);
        }
      }
      const State s = g.registry_.state(id);
      if (k < tasks) {
        bool out_of_memory = false;
        rules.for_each_successor(s, [&](int rule, const State& next, unsigned dirs) {
          if (out_of_memory || (first && k == 0 && next != *first)) return;
          if (!oracle.can_complete(next)) return;
          // A rehash or a doubling takes its bytes at once: the cap must allow them first.
          const std::size_t growth =
              g.registry_.next_growth_bytes() +
              (g.edges_.size() == g.edges_.capacity() ? g.edges_.capacity() * sizeof(Edge) : 0);
          if (growth > (std::size_t{1} << 20) &&
              budget.memory_exceeded(g.memory_bytes() + oracle.memory_bytes() + held_bytes,
                                     growth)) {
            out_of_memory = true;
            return;
          }
          g.edges_.push_back({g.registry_.intern(next), rule, dirs});
        });
        if (out_of_memory) {
          return no_states(RunStatus::OutOfMemory);
        }
      }
      g.edge_begin_.push_back(g.edges_.size());
    }
  }
  // layer_begin_ ends with one past the last layer's end.
  while (g.layer_begin_.size() > static_cast<std::size_t>(tasks) + 2)
    g.layer_begin_.pop_back();
  g.goal_ = g.registry_.find(rules.complete_state());
  // Under a first-piece restriction that leads nowhere, not even the empty state is alive.
  if (g.goal_ == kAbsent) return no_states();
  return g;
}

template <int W>
AliveGraph<W> AliveGraph<W>::no_states(RunStatus status) {
  AliveGraph empty;
  empty.status_ = status;
  empty.layer_begin_ = {0, 0};
  empty.edge_begin_ = {0};
  return empty;
}

template <int W>
int AliveGraph<W>::layer_of(Id id) const {
  const auto it = std::upper_bound(layer_begin_.begin(), layer_begin_.end(), id);
  return static_cast<int>(it - layer_begin_.begin()) - 1;
}

template <int W>
std::uint64_t AliveGraph<W>::edge_count() const {
  std::uint64_t n = 0;
  for (const Edge& e : edges_)
    n += static_cast<std::uint64_t>(std::popcount(e.directions));
  return n;
}

template <int W>
boost::multiprecision::cpp_int AliveGraph<W>::count_sequences() const {
  using boost::multiprecision::cpp_int;
  if (!feasible()) return 0;
  std::vector<cpp_int> paths(size());
  paths[source()] = 1;
  for (Id id = 0; id < size(); ++id) {
    for (const Edge& e : out_edges(id))
      paths[e.target] += paths[id];
  }
  return paths[goal_];
}

template <int W>
std::size_t AliveGraph<W>::memory_bytes() const {
  return registry_.memory_bytes() + edges_.capacity() * sizeof(Edge) +
         edge_begin_.capacity() * sizeof(std::uint64_t) + layer_begin_.capacity() * sizeof(Id);
}

#define TRUSSPLAN_DEFINE_ALIVEGRAPH(W) template class AliveGraph<W>;
TRUSSPLAN_FOR_EACH_WORD_COUNT(TRUSSPLAN_DEFINE_ALIVEGRAPH)
#undef TRUSSPLAN_DEFINE_ALIVEGRAPH

}  // namespace trussplan
