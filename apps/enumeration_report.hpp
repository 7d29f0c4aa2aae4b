// What `trussplan enumerate` counts, shared with the Python module: the backward pass (the states
// that can still be completed), the alive graph (alive states, edges, the exact number of complete
// sequences) and the forward pass (reachable states and edges per layer), and the JSON of
// `enumerate --json`. A stopped run reports what each pass finished and never a count it did not
// make.
#pragma once

#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "trussplan/core/structure.hpp"
#include "trussplan/search/canonical_enumerate.hpp"
#include "trussplan/search/enumerate.hpp"

namespace trussplan::apps {

struct EnumerationReport {
  std::string structure;
  int tasks = 0;
  std::string first_piece;
  RunStatus status = RunStatus::Complete;
  std::string stopped_in;  // which pass and layer a budget stopped
  EnumerationSummary forward;
  /// Completable states per layer, for the layers the backward pass finished (it goes from the
  /// complete truss down); nullopt for the others.
  std::vector<std::optional<std::uint64_t>> completable_per_layer;
  /// False when a stop came before the alive states were all counted: alive states, their
  /// edges, the sequences and the dead ends were not counted (and are reported as such, never as
  /// 0).
  bool alive_counted = false;
  /// Alive states per layer, for the layers counted (all of them when alive_counted); nullopt for
  /// the others.
  std::vector<std::optional<std::uint64_t>> alive_per_layer;
  /// False when the forward pass did not run to its end: reachable states, edges and dead ends
  /// were not counted. Past two state words the states are enumerated canonically, and the
  /// reachable ones are counted (canonically too) only when CanonicalPasses::reachable asks.
  bool reachable_counted = false;
  /// Whether only canonical states were stored (search/canonical_enumerate.hpp), under how many
  /// symmetries, and how many in the layers the backward pass finished.
  bool canonical = false;
  int symmetries = 1;
  std::uint64_t canonical_states = 0;
  std::uint64_t alive_states = 0;
  std::uint64_t alive_edges = 0;
  std::string sequences;
  double backward_seconds = 0.0;
  double alive_seconds = 0.0;
  double total_seconds = 0.0;
  std::size_t peak_bytes = 0;
  std::size_t budget_bytes = 0;
};

/// Enumerates `structure` under `options`; `first_piece` is the piece spec that `options`'s first
/// piece was read from ("" when free), `start` when the run began (for the total time),
/// `canonical` the passes beyond the backward and alive ones past two state words.
EnumerationReport enumerate_structure(const Structure& structure, const EnumerationOptions& options,
                                      const std::string& first_piece,
                                      std::chrono::steady_clock::time_point start,
                                      CanonicalPasses canonical = {});

/// The report as `enumerate --json` prints it: what a stop left uncounted is null, never 0.
nlohmann::ordered_json enumeration_json(const EnumerationReport& report);

}  // namespace trussplan::apps
