// Enumeration on canonical states (canonical_form.hpp), for trusses whose completable states do
// not fit in memory one by one (the 3-ring hexagon: some 6-7 x 10^8 of them).
//
// Two passes over layers (k = tasks done), each storing one canonical state per orbit:
//   backward: from the complete truss down, every canonical state that can still be completed;
//     all layers are kept, sorted within the layer engine's buckets (layered_closure.hpp);
//   alive: from the empty state up, the canonical successors of the alive states that the
//     backward layer above holds (a merge of two sorted buckets, no lookups), two layers at a
//     time, each state with the number of paths into its orbit.
// Between them, when asked, a pass down the backward layers gives each canonical state the
// probability that a random walk from it completes the truss (the score, score.hpp), looking its
// successors up in the layer above; and after them, when asked, a pass from the empty state up
// counts the reachable states, keeping two layers.
// The counts of actual states are the sums of the orbit sizes. The paths: W(T), summed over the
// orbit of T of the number of paths from the empty state, is the sum over every (S, T') with S a
// canonical alive state and T' a successor of S whose canonical form is T of W(S) (the edges
// between two orbits counted from either side agree), so no division by an orbit size is needed,
// and W(complete) is the number of complete sequences (the complete state is its own orbit).
#pragma once

#include <boost/multiprecision/cpp_int.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "trussplan/core/symmetry.hpp"
#include "trussplan/search/enumerate.hpp"

namespace trussplan {

struct CanonicalEnumeration {
  RunStatus status = RunStatus::Complete;
  /// Where a budget stopped it: "the backward pass", "the score pass", "the alive pass" or "the
  /// reachable pass"; empty when complete.
  std::string stopped_in;
  /// The order of the group the states were canonicalised under.
  int symmetries = 1;
  /// Per layer (index = tasks done), for the layers each pass finished (nullopt for the others):
  /// the states that can still be completed (the backward pass goes from the complete truss
  /// down), the canonical ones among them (what was stored), the alive states (the alive pass
  /// goes from the empty state up) and the task sequences from the empty state into the alive
  /// states (paths; at the last layer, the complete sequences).
  std::vector<std::optional<std::uint64_t>> completable;
  std::vector<std::optional<std::uint64_t>> canonical_completable;
  std::vector<std::optional<std::uint64_t>> alive;
  std::vector<std::optional<boost::multiprecision::cpp_int>> alive_paths;
  /// When asked for, the states reachable from the empty state (under the first-piece
  /// restriction, if any) as the direct forward pass reports them, for the layers the reachable
  /// pass finished: per layer the states and the task-direction edges leaving them, weighted by
  /// orbit sizes (no transitions: they would be between canonical states).
  std::optional<EnumerationSummary> forward;
  /// Task-with-direction edges between alive states, when the alive pass finished.
  std::uint64_t alive_edges = 0;
  /// The score (score.hpp): the probability that a walk choosing each piece uniformly among the
  /// feasible ones completes the truss; set when asked for and its pass finished.
  std::optional<double> completion_probability;
  double backward_seconds = 0.0;
  double probability_seconds = 0.0;
  double alive_seconds = 0.0;
  /// The engine's own peak bytes, as measured against the budget.
  std::size_t peak_bytes = 0;

  /// Whether the alive pass finished (a later pass may still have stopped).
  bool alive_counted() const { return !alive.empty() && alive.back().has_value(); }
  /// Complete sequences (under the first-piece restriction, if any); 0 before the alive pass
  /// finished.
  boost::multiprecision::cpp_int sequences() const;
  std::uint64_t alive_states() const;
  std::uint64_t completable_states() const;
  /// Whether the reachable pass ran to its end.
  bool reachable_counted() const;
};

/// The symmetries of the rules' structure that keep `first_piece` (all of them when none is
/// given): the group an enumeration under that restriction may canonicalise by.
template <int W>
std::vector<Symmetry> enumeration_symmetries(const RuleTables<W>& rules,
                                             std::optional<PieceId> first_piece);

/// The passes enumerate_canonical runs beyond the backward and alive ones.
struct CanonicalPasses {
  /// The completion probability: a pass down the backward layers between the two, one
  /// successor evaluation per canonical completable state (about as long as the backward pass).
  bool completion_probability = false;
  /// The reachable states: a last pass from the empty state up, two layers at a time, through
  /// every canonical successor (the 3-ring's are far more than its completable states).
  bool reachable = false;
};

/// Enumerates on states canonical under `group` (symmetries of the rules' structure, closed
/// under composition, identity first, keeping the options' first piece if any).
template <int W>
CanonicalEnumeration enumerate_canonical(const RuleTables<W>& rules,
                                         const std::vector<Symmetry>& group,
                                         const EnumerationOptions& options,
                                         CanonicalPasses passes = {});

}  // namespace trussplan
