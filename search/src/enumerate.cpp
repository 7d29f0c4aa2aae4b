#include "trussplan/search/enumerate.hpp"

#include <array>
#include <chrono>
#include <stdexcept>
#include <string>

#include "layered_closure.hpp"

namespace trussplan {

std::uint64_t EnumerationSummary::total_states() const {
  std::uint64_t n = 0;
  for (const LayerCounts& c : layers)
    n += c.states;
  return n;
}

std::uint64_t EnumerationSummary::total_edges() const {
  std::uint64_t n = 0;
  for (const LayerCounts& c : layers)
    n += c.edges;
  return n;
}

template <int W>
Bits<W> first_piece_state(const RuleTables<W>& rules, PieceId piece) {
  for (const TaskRule<W>& r : rules.rules()) {
    if (r.piece == piece && r.role != TaskRole::SecondHalf) return r.adds;
  }
  throw std::invalid_argument("no piece with id " + std::to_string(piece));
}

namespace {

using detail::direction_count;
using detail::seconds_since;

/// Successors of `s`; from the empty state only `first` when one is given.
template <int W>
struct ForwardExpand {
  const RuleTables<W>& rules;
  std::optional<Bits<W>> first;

  template <typename Emit>
  void operator()(const Bits<W>& s, Emit& emit) const {
    rules.for_each_successor(s, [&](int, const Bits<W>& next, unsigned dirs) {
      if (first && s.none() && next != *first) return;
      emit(next, direction_count(dirs));
    });
  }
};

}  // namespace

template <int W>
EnumerationSummary enumerate_forward(const RuleTables<W>& rules,
                                     const EnumerationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  EnumerationSummary summary;
  std::optional<Bits<W>> first;
  if (options.first_piece) first = first_piece_state(rules, *options.first_piece);
  const ForwardExpand<W> expand{rules, first};

  detail::LayerExpander<W> expander(options.threads, options.budget, options.progress, false);
  detail::SegmentedLayer<W> current;
  current.segments.push_back({Bits<W>{}});
  detail::SegmentedLayer<W> next;
  for (int layer = 0;; ++layer) {
    LayerCounts counts;
    counts.states = current.size();
    if (counts.states == 0) break;
    const std::size_t held = current.memory_bytes() + next.memory_bytes();
    summary.status = expander.expand_layer(
        "layer " + std::to_string(layer) + "/" + std::to_string(rules.task_count()), current, next,
        counts, held, expand);
    if (summary.status != RunStatus::Complete) break;
    summary.layers.push_back(counts);
    std::swap(current, next);
  }
  summary.peak_bytes = expander.peak_bytes();
  summary.seconds = seconds_since(start);
  summary.phase_seconds = expander.phase_seconds();
  return summary;
}

template <int W>
LayeredStates<W> enumerate_backward(const RuleTables<W>& rules, const EnumerationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  LayeredStates<W> result;
  const int tasks = rules.task_count();
  result.layers.assign(static_cast<std::size_t>(tasks) + 1, {});
  result.summary.layers.assign(static_cast<std::size_t>(tasks) + 1, {});
  const auto expand = [&](const Bits<W>& s, auto& emit) {
    rules.for_each_predecessor(
        s, [&](int, const Bits<W>& before, unsigned dirs) { emit(before, direction_count(dirs)); });
  };
  detail::LayerExpander<W> expander(options.threads, options.budget, options.progress, true);
  result.layers[static_cast<std::size_t>(tasks)] = {rules.complete_state()};
  detail::SegmentedLayer<W> current;
  current.segments.push_back({rules.complete_state()});
  detail::SegmentedLayer<W> below;
  std::size_t held = sizeof(Bits<W>);
  for (int layer = tasks; layer > 0; --layer) {
    LayerCounts& counts = result.summary.layers[static_cast<std::size_t>(layer)];
    counts.states = current.size();
    if (counts.states == 0) break;
    // Edges are counted at the layer they leave in the forward direction: here, the layer below.
    LayerCounts into_below;
    result.summary.status =
        expander.expand_layer("back " + std::to_string(layer) + "/" + std::to_string(tasks),
                              current, below, into_below, held + below.memory_bytes(), expand);
    if (result.summary.status != RunStatus::Complete) break;
    // The layer is kept as one array: a copy, which the budget must allow first.
    const std::size_t copy_bytes = below.size() * sizeof(Bits<W>);
    result.summary.status = detail::budget_status(
        options.budget, held + below.memory_bytes() + expander.resident_bytes(), copy_bytes);
    if (result.summary.status != RunStatus::Complete) break;
    auto& lower = result.layers[static_cast<std::size_t>(layer) - 1];
    lower = below.flatten();
    result.summary.layers[static_cast<std::size_t>(layer) - 1].edges = into_below.edges;
    result.summary.layers[static_cast<std::size_t>(layer) - 1].transitions = into_below.transitions;
    held += lower.capacity() * sizeof(Bits<W>);
    std::swap(current, below);
  }
  result.summary.layers[0].states = result.layers[0].size();
  result.summary.peak_bytes = expander.peak_bytes();
  result.summary.seconds = seconds_since(start);
  return result;
}

#define TRUSSPLAN_INSTANTIATE(W)                                               \
  template Bits<W> first_piece_state<W>(const RuleTables<W>&, PieceId);        \
  template EnumerationSummary enumerate_forward<W>(const RuleTables<W>&,       \
                                                   const EnumerationOptions&); \
  template LayeredStates<W> enumerate_backward<W>(const RuleTables<W>&, const EnumerationOptions&);
TRUSSPLAN_FOR_EACH_WORD_COUNT(TRUSSPLAN_INSTANTIATE)
#undef TRUSSPLAN_INSTANTIATE

}  // namespace trussplan
