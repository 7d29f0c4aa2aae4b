// The alive state graph: every state on some complete assembly sequence, interned with dense ids
// in layer order (so id order is a topological order), and its edges in compressed sparse row
// form. Built by a forward pass that only enters states that can still be completed (the backward
// enumeration's, or the lazy oracle's): a reachable state is alive exactly when it can still
// reach the complete structure.
#pragma once

#include <boost/multiprecision/cpp_int.hpp>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "trussplan/search/completion_oracle.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/state_set.hpp"

namespace trussplan {

template <int W>
class AliveGraph {
 public:
  using State = Bits<W>;
  using Id = std::uint32_t;
  static constexpr Id kAbsent = StateRegistry<W>::kAbsent;

  /// A task between alive states: `rule` indexes RuleTables::rules(), `directions` is the mask of
  /// the rule's feasible approach directions.
  struct Edge {
    Id target;
    std::int32_t rule;
    std::uint32_t directions;
  };

  /// `backward` must be a complete backward enumeration of the same rules. The budget as below.
  static AliveGraph build(const RuleTables<W>& rules, const LayeredStates<W>& backward,
                          std::optional<PieceId> first_piece = std::nullopt,
                          const Budget& budget = {}, std::size_t held_bytes = 0);
  /// The same from any completion oracle of the same rules: the forward pass enters the states
  /// it accepts. Under `budget` (its memory counts the graph, the oracle and `held_bytes`) the
  /// build can stop: status() says why, and the partial graph is not feasible().
  static AliveGraph build(const RuleTables<W>& rules, CompletionOracle<W>& oracle,
                          std::optional<PieceId> first_piece = std::nullopt,
                          const Budget& budget = {}, std::size_t held_bytes = 0);

  /// Complete, or why the build stopped.
  RunStatus status() const { return status_; }

  /// False when no complete assembly exists (under the first-piece restriction, if any).
  bool feasible() const { return goal_ != kAbsent; }
  std::size_t size() const { return registry_.size(); }
  Id source() const { return 0; }
  Id goal() const { return goal_; }
  const State& state(Id id) const { return registry_.state(id); }
  Id find(const State& s) const { return registry_.find(s); }
  int layer_count() const { return static_cast<int>(layer_begin_.size()) - 1; }
  /// Ids of layer k are [layer_begin(k), layer_begin(k+1)).
  Id layer_begin(int k) const { return layer_begin_[static_cast<std::size_t>(k)]; }
  int layer_of(Id id) const;
  std::span<const Edge> out_edges(Id id) const {
    return {edges_.data() + edge_begin_[id], edges_.data() + edge_begin_[id + 1]};
  }
  /// Number of transitions (distinct state pairs) and of task-with-direction edges.
  std::size_t transition_count() const { return edges_.size(); }
  std::uint64_t edge_count() const;
  /// Number of complete sequences from the source (sequences of pieces; directions not counted).
  boost::multiprecision::cpp_int count_sequences() const;
  std::size_t memory_bytes() const;

 private:
  /// A graph with no state: infeasible, or (with a status) a build that stopped.
  static AliveGraph no_states(RunStatus status = RunStatus::Complete);

  StateRegistry<W> registry_;
  std::vector<Id> layer_begin_;
  std::vector<std::uint64_t> edge_begin_;
  std::vector<Edge> edges_;
  Id goal_ = kAbsent;
  RunStatus status_ = RunStatus::Complete;
};

#define TRUSSPLAN_DECLARE_ALIVEGRAPH(W) extern template class AliveGraph<W>;
TRUSSPLAN_FOR_EACH_WORD_COUNT(TRUSSPLAN_DECLARE_ALIVEGRAPH)
#undef TRUSSPLAN_DECLARE_ALIVEGRAPH

}  // namespace trussplan
