#include "enumeration_report.hpp"

#include "trussplan/search/canonical_enumerate.hpp"
#include "trussplan/search/rule_kernel.hpp"
#include "trussplan/search/state_graph.hpp"

namespace trussplan::apps {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// Past two state words (the 3-ring, three: some 6 x 10^8 completable states) only canonical
/// states are stored, and the reachable states, far more, are counted only when asked for. Up to
/// two words the direct passes run, which count the reachable states too where they fit.
template <int W>
void enumerate_canonically(const RuleTables<W>& rules, const EnumerationOptions& options,
                           CanonicalPasses passes, EnumerationReport& report) {
  const CanonicalEnumeration c = enumerate_canonical(
      rules, enumeration_symmetries(rules, options.first_piece), options, passes);
  report.canonical = true;
  report.symmetries = c.symmetries;
  report.completable_per_layer = c.completable;
  for (const auto& n : c.canonical_completable)
    report.canonical_states += n.value_or(0);
  report.alive_per_layer = c.alive;
  report.backward_seconds = c.backward_seconds;
  report.alive_seconds = c.alive_seconds;
  report.peak_bytes = c.peak_bytes;
  report.status = c.status;
  report.stopped_in = c.stopped_in;
  if (c.forward) report.forward = *c.forward;
  report.reachable_counted = c.reachable_counted();
  if (!c.alive_counted()) return;
  report.alive_counted = true;
  report.alive_states = c.alive_states();
  report.alive_edges = c.alive_edges;
  report.sequences = c.sequences().str();
}

template <int W>
void enumerate_with(const Structure& s, const EnumerationOptions& options,
                    CanonicalPasses canonical, EnumerationReport& report) {
  const RuleTables<W> rules(s);
  if (W > 2) {
    enumerate_canonically(rules, options, canonical, report);
    return;
  }
  // Backward first: it is small, and alive states and sequence counts are exact even when the
  // forward pass later runs out of budget.
  const LayeredStates<W> backward = enumerate_backward(rules, options);
  report.backward_seconds = backward.summary.seconds;
  report.completable_per_layer.assign(backward.summary.layers.size(), std::nullopt);
  // Not counted (null) until the alive graph is built, as the canonical passes report it.
  report.alive_per_layer.assign(backward.summary.layers.size(), std::nullopt);
  // The pass counts layer k before expanding it, from the top down; a stopped pass leaves the
  // layers below the one it stopped in uncounted (0).
  for (std::size_t k = backward.summary.layers.size(); k-- > 0;) {
    const std::uint64_t n = backward.summary.layers[k].states;
    if (n == 0 && backward.summary.status != RunStatus::Complete) break;
    report.completable_per_layer[k] = n;
  }
  report.peak_bytes = backward.summary.peak_bytes;
  if (backward.summary.status != RunStatus::Complete) {
    report.status = backward.summary.status;
    report.stopped_in = "the backward pass";
    return;
  }
  const auto alive_start = std::chrono::steady_clock::now();
  std::size_t backward_bytes = 0;
  for (const auto& layer : backward.layers)
    backward_bytes += layer.capacity() * sizeof(Bits<W>);
  const AliveGraph<W> alive =
      AliveGraph<W>::build(rules, backward, options.first_piece, options.budget, backward_bytes);
  report.alive_seconds = seconds_since(alive_start);
  report.peak_bytes = std::max(report.peak_bytes, backward_bytes + alive.memory_bytes());
  // Stopped by the budget, or by more alive states than its ids number.
  if (alive.status() != RunStatus::Complete) {
    report.status = alive.status();
    report.stopped_in = "the alive graph";
    return;
  }
  report.alive_counted = true;
  report.alive_states = alive.size();
  report.alive_edges = alive.edge_count();
  report.sequences = alive.count_sequences().str();
  report.alive_per_layer.assign(static_cast<std::size_t>(s.task_count()) + 1, 0u);
  for (int k = 0; k < alive.layer_count(); ++k) {
    report.alive_per_layer[static_cast<std::size_t>(k)] =
        alive.layer_begin(k + 1) - alive.layer_begin(k);
  }
  EnumerationOptions forward_options = options;
  forward_options.budget.max_memory_bytes =
      options.budget.max_memory_bytes > alive.memory_bytes()
          ? options.budget.max_memory_bytes - alive.memory_bytes()
          : 1;
  report.forward = enumerate_forward(rules, forward_options);
  report.status = report.forward.status;
  report.reachable_counted = report.status == RunStatus::Complete;
  if (report.status != RunStatus::Complete) {
    report.stopped_in = "forward layer " + std::to_string(report.forward.layers.size());
  }
  report.peak_bytes = std::max(report.forward.peak_bytes + alive.memory_bytes(),
                               backward.summary.peak_bytes + alive.memory_bytes());
}

}  // namespace

EnumerationReport enumerate_structure(const Structure& s, const EnumerationOptions& options,
                                      const std::string& first_piece,
                                      std::chrono::steady_clock::time_point start,
                                      CanonicalPasses canonical) {
  EnumerationReport report;
  report.structure = s.name().empty() ? "(unnamed structure)" : s.name();
  report.tasks = s.task_count();
  report.budget_bytes = options.budget.max_memory_bytes;
  if (options.first_piece) report.first_piece = first_piece;
  dispatch_word_count(StateLayout(s).word_count(), [&](auto words) {
    enumerate_with<decltype(words)::value>(s, options, canonical, report);
  });
  report.total_seconds = seconds_since(start);
  return report;
}

nlohmann::ordered_json enumeration_json(const EnumerationReport& r) {
  nlohmann::ordered_json j;
  j["structure"] = r.structure;
  j["tasks"] = r.tasks;
  j["first_piece"] =
      r.first_piece.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(r.first_piece);
  j["status"] = to_string(r.status);
  if (!r.stopped_in.empty()) j["stopped_in"] = r.stopped_in;
  auto& layers = j["layers"] = nlohmann::ordered_json::array();
  std::uint64_t dead = 0;
  for (std::size_t k = 0; k < r.forward.layers.size(); ++k) {
    const LayerCounts& c = r.forward.layers[k];
    const std::uint64_t alive = k < r.alive_per_layer.size() ? r.alive_per_layer[k].value_or(0) : 0;
    dead += c.states - alive;
    layers.push_back({{"layer", k},
                      {"reachable", c.states},
                      {"edges", c.edges},
                      {"alive", alive},
                      {"dead_ends", c.states - alive}});
  }
  // What a stop left uncounted is null, never 0.
  const auto counted = [](bool yes, const auto& value) {
    return yes ? nlohmann::ordered_json(value) : nlohmann::ordered_json();
  };
  const bool forward_complete = r.alive_counted && r.reachable_counted;
  const std::uint64_t reachable = r.forward.total_states();
  const auto by_layer = [&](const std::vector<std::optional<std::uint64_t>>& per_layer) {
    auto out = nlohmann::ordered_json::array();
    for (const auto& n : per_layer)
      out.push_back(counted(n.has_value(), n.value_or(0)));
    return out;
  };
  j["completable_by_layer"] = by_layer(r.completable_per_layer);
  j["alive_by_layer"] = by_layer(r.alive_per_layer);
  // Past two state words: the group the states were canonicalised under and what was stored.
  j["canonical"] = r.canonical ? nlohmann::ordered_json{{"symmetries", r.symmetries},
                                                        {"states_stored", r.canonical_states}}
                               : nlohmann::ordered_json();
  j["reachable_states"] = counted(forward_complete, reachable);
  j["edges"] = counted(forward_complete, r.forward.total_edges());
  j["alive_states"] = counted(r.alive_counted, r.alive_states);
  j["alive_edges"] = counted(r.alive_counted, r.alive_edges);
  j["dead_ends"] = counted(forward_complete, dead);
  j["dead_end_fraction"] =
      counted(forward_complete,
              reachable == 0 ? 0.0 : static_cast<double>(dead) / static_cast<double>(reachable));
  // A decimal string: it passes 2^64.
  j["complete_sequences"] = counted(r.alive_counted, r.sequences);
  j["seconds"] = {{"total", r.total_seconds},
                  {"backward", r.backward_seconds},
                  {"alive_graph", r.alive_seconds},
                  {"forward", r.forward.seconds},
                  {"forward_expanding", r.forward.phase_seconds[0]},
                  {"forward_deduplicating", r.forward.phase_seconds[1]}};
  j["peak_resident_bytes"] = peak_resident_bytes();
  j["kernel"] = to_string(active_rule_kernel());
  j["engine_peak_bytes"] = r.peak_bytes;
  j["memory_budget_bytes"] = r.budget_bytes;
  return j;
}

}  // namespace trussplan::apps
