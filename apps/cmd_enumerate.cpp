// `trussplan enumerate`: the whole assembly state graph, layer by layer: reachable states,
// edges, alive states, dead ends, and the exact number of complete sequences.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "piece_spec.hpp"
#include "run_control.hpp"
#include "structure_source.hpp"
#include "subcommands.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/state_graph.hpp"

namespace trussplan::apps {
namespace {

struct EnumerateOptions {
  StructureSource source;
  RunControl control;
  std::string first;
  bool json = false;
};

struct Report {
  std::string structure;
  int tasks = 0;
  std::string first_piece;
  RunStatus status = RunStatus::Complete;
  std::string stopped_in;  // which pass and layer a budget stopped
  EnumerationSummary forward;
  /// Completable states per layer, for the layers the backward pass finished (it goes from the
  /// complete truss down); nullopt for the others.
  std::vector<std::optional<std::uint64_t>> completable_per_layer;
  /// False when a stop came before the alive graph: alive states, their edges, the sequences and
  /// the dead ends were not counted (and are reported as such, never as 0).
  bool alive_counted = false;
  std::vector<std::uint64_t> alive_per_layer;
  std::uint64_t alive_states = 0;
  std::uint64_t alive_edges = 0;
  std::string sequences;
  double backward_seconds = 0.0;
  double alive_seconds = 0.0;
  double total_seconds = 0.0;
  std::size_t peak_bytes = 0;
  std::size_t budget_bytes = 0;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

template <int W>
void enumerate_with(const Structure& s, const EnumerationOptions& options, Report& report) {
  const RuleTables<W> rules(s);
  // Backward first: it is small, and alive states and sequence counts are exact even when the
  // forward pass later runs out of budget.
  const LayeredStates<W> backward = enumerate_backward(rules, options);
  report.backward_seconds = backward.summary.seconds;
  report.completable_per_layer.assign(backward.summary.layers.size(), std::nullopt);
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
  const AliveGraph<W> alive = AliveGraph<W>::build(rules, backward, options.first_piece);
  report.alive_seconds = seconds_since(alive_start);
  if (alive.status() != RunStatus::Complete) {  // more alive states than its ids number
    report.status = alive.status();
    report.stopped_in = "the alive graph";
    return;
  }
  report.alive_counted = true;
  report.alive_states = alive.size();
  report.alive_edges = alive.edge_count();
  report.sequences = alive.count_sequences().str();
  report.alive_per_layer.assign(static_cast<std::size_t>(s.task_count()) + 1, 0);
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
  if (report.status != RunStatus::Complete) {
    report.stopped_in = "forward layer " + std::to_string(report.forward.layers.size());
  }
  report.peak_bytes = std::max(report.forward.peak_bytes + alive.memory_bytes(),
                               backward.summary.peak_bytes + alive.memory_bytes());
}

std::string percent(double fraction) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4f %%", fraction * 100.0);
  return buffer;
}

std::string count_or_not(bool counted, std::uint64_t n) {
  return counted ? std::to_string(n) : "not counted";
}

void print_text(const Report& r) {
  std::printf("%s: %d tasks, first piece %s\n", r.structure.c_str(), r.tasks,
              r.first_piece.empty() ? "free" : r.first_piece.c_str());
  std::printf("%5s %14s %14s %12s %14s\n", "layer", "reachable", "edges", "alive", "dead ends");
  std::uint64_t dead = 0;
  for (std::size_t k = 0; k < r.forward.layers.size(); ++k) {
    const LayerCounts& c = r.forward.layers[k];
    const std::uint64_t alive = k < r.alive_per_layer.size() ? r.alive_per_layer[k] : 0;
    dead += c.states - alive;
    std::printf("%5zu %14llu %14llu %12llu %14llu\n", k, static_cast<unsigned long long>(c.states),
                static_cast<unsigned long long>(c.edges), static_cast<unsigned long long>(alive),
                static_cast<unsigned long long>(c.states - alive));
  }
  const bool forward_complete = r.alive_counted && r.status == RunStatus::Complete;
  const std::uint64_t reachable = r.forward.total_states();
  std::printf("%5s %14s %14s %12s %14s\n", "total",
              count_or_not(forward_complete, reachable).c_str(),
              count_or_not(forward_complete, r.forward.total_edges()).c_str(),
              count_or_not(r.alive_counted, r.alive_states).c_str(),
              count_or_not(forward_complete, dead).c_str());
  if (r.status == RunStatus::Complete) {
    std::printf(
        "dead-end fraction: %s of reachable states\n",
        percent(reachable == 0 ? 0.0 : static_cast<double>(dead) / static_cast<double>(reachable))
            .c_str());
  } else if (r.alive_counted) {
    std::printf(
        "stopped: %s in %s (budget %s); the rows above are complete layers, the alive states "
        "and sequences below are exact\n",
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

void print_json(const Report& r) {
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
    const std::uint64_t alive = k < r.alive_per_layer.size() ? r.alive_per_layer[k] : 0;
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
  const bool forward_complete = r.alive_counted && r.status == RunStatus::Complete;
  const std::uint64_t reachable = r.forward.total_states();
  auto& completable = j["completable_by_layer"] = nlohmann::ordered_json::array();
  for (const auto& n : r.completable_per_layer)
    completable.push_back(counted(n.has_value(), n.value_or(0)));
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
  std::cout << j.dump(2) << '\n';
}

ExitCode run_enumerate(const EnumerateOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Structure s = options.source.load();
  const std::unique_ptr<ProgressObserver> progress = options.control.progress();
  EnumerationOptions engine =
      options.control.enumeration_options(options.control.budget(), progress.get());
  if (!options.first.empty()) engine.first_piece = parse_piece_spec(s, "--first", options.first);

  Report report;
  report.structure = s.name().empty() ? "(unnamed structure)" : s.name();
  report.tasks = s.task_count();
  report.budget_bytes = engine.budget.max_memory_bytes;
  if (engine.first_piece) report.first_piece = options.first;
  dispatch_word_count(StateLayout(s).word_count(), [&](auto words) {
    enumerate_with<decltype(words)::value>(s, engine, report);
  });
  report.total_seconds = seconds_since(start);
  if (options.json) {
    print_json(report);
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
  return {command, [options] { return run_enumerate(*options); }};
}

}  // namespace trussplan::apps
