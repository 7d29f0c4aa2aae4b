// `trussplan enumerate`: the whole assembly state graph, layer by layer: reachable states,
// edges, alive states, dead ends, and the exact number of complete sequences.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "enumeration_report.hpp"
#include "piece_spec.hpp"
#include "run_control.hpp"
#include "structure_source.hpp"
#include "subcommands.hpp"
#include "trussplan/search/enumerate.hpp"

namespace trussplan::apps {
namespace {

struct EnumerateOptions {
  StructureSource source;
  RunControl control;
  std::string first;
  bool json = false;
  bool reachable = false;
};

std::string percent(double fraction) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4f %%", fraction * 100.0);
  return buffer;
}

std::string count_or_not(bool counted, std::uint64_t n) {
  return counted ? std::to_string(n) : "not counted";
}

std::string count_or_not(const std::optional<std::uint64_t>& n) {
  return count_or_not(n.has_value(), n.value_or(0));
}

/// The forward pass's layers: reachable states, edges, alive states and dead ends.
void print_forward_layers(const EnumerationReport& r) {
  std::printf("%5s %14s %14s %12s %14s\n", "layer", "reachable", "edges", "alive", "dead ends");
  std::uint64_t dead = 0;
  for (std::size_t k = 0; k < r.forward.layers.size(); ++k) {
    const LayerCounts& c = r.forward.layers[k];
    const std::uint64_t alive = k < r.alive_per_layer.size() ? r.alive_per_layer[k].value_or(0) : 0;
    dead += c.states - alive;
    std::printf("%5zu %14llu %14llu %12llu %14llu\n", k, static_cast<unsigned long long>(c.states),
                static_cast<unsigned long long>(c.edges), static_cast<unsigned long long>(alive),
                static_cast<unsigned long long>(c.states - alive));
  }
  const bool forward_complete = r.alive_counted && r.reachable_counted;
  const std::uint64_t reachable = r.forward.total_states();
  std::printf("%5s %14s %14s %12s %14s\n", "total",
              count_or_not(forward_complete, reachable).c_str(),
              count_or_not(forward_complete, r.forward.total_edges()).c_str(),
              count_or_not(r.alive_counted, r.alive_states).c_str(),
              count_or_not(forward_complete, dead).c_str());
  if (forward_complete) {
    std::printf(
        "dead-end fraction: %s of reachable states\n",
        percent(reachable == 0 ? 0.0 : static_cast<double>(dead) / static_cast<double>(reachable))
            .c_str());
  }
}

/// The canonical passes' layers: completable and alive states, as each pass finished them.
void print_canonical_layers(const EnumerationReport& r) {
  std::printf("states stored canonically under %d symmetries: %llu\n", r.symmetries,
              static_cast<unsigned long long>(r.canonical_states));
  std::printf("%5s %16s %16s\n", "layer", "completable", "alive");
  std::uint64_t completable = 0;
  for (std::size_t k = 0; k < r.completable_per_layer.size(); ++k) {
    completable += r.completable_per_layer[k].value_or(0);
    std::printf("%5zu %16s %16s\n", k, count_or_not(r.completable_per_layer[k]).c_str(),
                count_or_not(r.alive_per_layer[k]).c_str());
  }
  std::printf("%5s %16s %16s\n", "total", count_or_not(true, completable).c_str(),
              count_or_not(r.alive_counted, r.alive_states).c_str());
  if (r.forward.layers.empty()) {
    std::printf(
        "reachable states and dead ends: not counted (past two state words, --reachable counts "
        "them)\n");
  }
}

void print_text(const EnumerationReport& r) {
  std::printf("%s: %d tasks, first piece %s\n", r.structure.c_str(), r.tasks,
              r.first_piece.empty() ? "free" : r.first_piece.c_str());
  const bool backward_complete = r.stopped_in != "the backward pass";
  if (r.canonical && backward_complete) {
    print_canonical_layers(r);
    if (!r.forward.layers.empty()) print_forward_layers(r);
  } else {
    print_forward_layers(r);
  }
  if (r.status == RunStatus::Complete) {
    // Nothing to add: every count above was made.
  } else if (r.alive_counted) {
    std::printf(
        "stopped: %s in %s (budget %s); the rows above are complete layers, the alive states "
        "and sequences below are exact\n",
        to_string(r.status), r.stopped_in.c_str(), format_bytes(r.budget_bytes).c_str());
  } else if (backward_complete) {
    std::printf(
        "stopped: %s in %s (budget %s): the rows above are the layers each pass finished; no "
        "sequence was counted\n",
        to_string(r.status), r.stopped_in.c_str(), format_bytes(r.budget_bytes).c_str());
  } else {
    std::printf(
        "stopped: %s in %s (budget %s): no forward layer, alive state, sequence or dead end was "
        "counted\n",
        to_string(r.status), r.stopped_in.c_str(), format_bytes(r.budget_bytes).c_str());
    std::printf("completable states in the layers the backward pass finished:");
    for (std::size_t k = r.completable_per_layer.size(); k-- > 0;) {
      if (r.completable_per_layer[k])
        std::printf(" %zu: %llu", k, static_cast<unsigned long long>(*r.completable_per_layer[k]));
    }
    std::printf("\n");
  }
  if (r.alive_counted) {
    std::printf("alive states: %llu (%llu task-direction edges among them)\n",
                static_cast<unsigned long long>(r.alive_states),
                static_cast<unsigned long long>(r.alive_edges));
  } else {
    std::printf("alive states: not counted\n");
  }
  std::printf("complete sequences: %s\n",
              r.sequences.empty() ? "not counted" : r.sequences.c_str());
  std::printf(
      "wall time: %.3f s (backward %.3f s, alive graph %.3f s, forward %.3f s: expanding %.3f s, "
      "deduplicating %.3f s)\nmemory: %s resident at peak (the whole process, as the system counts "
      "it); the engine's tables peaked at %s allocated (allocated pages never touched count here "
      "but are not resident)\n",
      r.total_seconds, r.backward_seconds, r.alive_seconds, r.forward.seconds,
      r.forward.phase_seconds[0], r.forward.phase_seconds[1],
      format_bytes(peak_resident_bytes()).c_str(), format_bytes(r.peak_bytes).c_str());
}

ExitCode run_enumerate(const EnumerateOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Structure s = options.source.load();
  const std::unique_ptr<ProgressObserver> progress = options.control.progress();
  EnumerationOptions engine =
      options.control.enumeration_options(options.control.budget(), progress.get());
  if (!options.first.empty()) engine.first_piece = parse_piece_spec(s, "--first", options.first);

  CanonicalPasses canonical;
  canonical.reachable = options.reachable;
  const EnumerationReport report = enumerate_structure(s, engine, options.first, start, canonical);
  if (options.json) {
    std::cout << enumeration_json(report).dump(2) << '\n';
  } else {
    print_text(report);
  }
  return RunControl::exit_code(report.status);
}

}  // namespace

Subcommand add_enumerate_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "enumerate",
      "Enumerate every reachable assembly state, layer by layer: edges, alive states, dead ends "
      "and the number of complete sequences");
  auto options = std::make_shared<EnumerateOptions>();
  options->source.add_options(*command);
  options->control.add_options(*command);
  command->add_option("--first", options->first,
                      "Restrict the first task to this piece, CELL:PIECE (e.g. 1,1:P8, 0,0:T)");
  command->add_flag("--json", options->json, "Print the results as JSON");
  command->add_flag("--reachable", options->reachable,
                    "Past two state words (the 3-ring and larger), count the reachable states and "
                    "dead ends too: a last pass over canonical states, far more than the "
                    "completable ones (up to two words they are always counted)");
  return {command, [options] { return run_enumerate(*options); }};
}

}  // namespace trussplan::apps
