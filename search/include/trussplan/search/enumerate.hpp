// Exhaustive enumeration of the assembly state graph.
//
// A layer is the set of states with the same number of tasks done. Forward enumeration expands
// every state reachable from the empty state (optionally through a given first piece), layer by
// layer, and counts states and edges; an edge is a task with its approach direction, so a
// tetrahedron installable from three directions is three edges to one successor. Backward
// enumeration expands predecessors of the complete structure: the states from which the truss
// can still be completed. The alive states (on some complete sequence) are the forward-reachable
// ones among those, found by a forward pass that only enters backward states
// (state_graph.hpp); the dead ends are the reachable states that are not alive.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "trussplan/search/budget.hpp"
#include "trussplan/search/rules.hpp"

namespace trussplan {

struct LayerCounts {
  std::uint64_t states = 0;
  /// Task-with-direction edges leaving the layer's states.
  std::uint64_t edges = 0;
  /// Distinct (state, successor) pairs leaving the layer's states.
  std::uint64_t transitions = 0;
};

struct EnumerationOptions {
  /// Restrict the first task to this piece (forward and alive enumeration).
  std::optional<PieceId> first_piece;
  int threads = 1;
  Budget budget;
  ProgressObserver* progress = nullptr;
};

struct EnumerationSummary {
  RunStatus status = RunStatus::Complete;
  /// Per layer, index = tasks done; a stopped run has the layers it finished.
  std::vector<LayerCounts> layers;
  double seconds = 0.0;
  /// The engine's own peak bytes (its containers), as measured against the budget.
  std::size_t peak_bytes = 0;
  /// Where the time went: expanding states, deduplicating successors.
  std::array<double, 2> phase_seconds{};

  std::uint64_t total_states() const;
  std::uint64_t total_edges() const;
};

template <int W>
struct LayeredStates {
  EnumerationSummary summary;
  /// Each layer's states in an order fixed by the input (not by thread timing).
  std::vector<std::vector<Bits<W>>> layers;
};

/// Every state reachable from the empty one. Keeps only two layers in memory.
template <int W>
EnumerationSummary enumerate_forward(const RuleTables<W>& rules, const EnumerationOptions& options);

/// Every state from which the complete structure can be reached, by disassembly layers. Layer
/// k holds states of k tasks done; all layers are kept.
template <int W>
LayeredStates<W> enumerate_backward(const RuleTables<W>& rules, const EnumerationOptions& options);

/// The state after installing `piece` first (the empty state's successor through it).
template <int W>
Bits<W> first_piece_state(const RuleTables<W>& rules, PieceId piece);

}  // namespace trussplan
