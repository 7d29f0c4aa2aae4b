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
  if (backward.summary.status != RunStatus::Complete) {
    report.status = backward.summary.status;
    report.stopped_in = "the backward pass";
    return;
  }
  const auto alive_start = std::chrono::steady_clock::now();
  const AliveGraph<W> alive = AliveGraph<W>::build(rules, backward, options.first_piece);
  report.alive_seconds = seconds_since(alive_start);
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
  const std::uint64_t reachable = r.forward.total_states();
  std::printf(
      "%5s %14llu %14llu %12llu %14llu\n", "total", static_cast<unsigned long long>(reachable),
      static_cast<unsigned long long>(r.forward.total_edges()),
      static_cast<unsigned long long>(r.alive_states), static_cast<unsigned long long>(dead));
  if (r.status == RunStatus::Complete) {
    std::printf(
        "dead-end fraction: %s of reachable states\n",
        percent(reachable == 0 ? 0.0 : static_cast<double>(dead) / static_cast<double>(reachable))
            .c_str());
  } else {
    std::printf(
        "stopped: %s in %s (budget %s); the rows above are complete layers, the alive states "
        "and sequences below are exact\n",
        to_string(r.status), r.stopped_in.c_str(), format_bytes(r.budget_bytes).c_str());
  }
  std::printf("alive states: %llu (%llu task-direction edges among them)\n",
              static_cast<unsigned long long>(r.alive_states),
              static_cast<unsigned long long>(r.alive_edges));
  std::printf("complete sequences: %s\n", r.sequences.empty() ? "unknown" : r.sequences.c_str());
  std::printf(
      "wall time: %.3f s (backward %.3f s, alive graph %.3f s, forward %.3f s: expanding %.3f s, "
      "deduplicating %.3f s); peak memory %s (engine data %s)\n",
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
  const std::uint64_t reachable = r.forward.total_states();
  j["reachable_states"] = reachable;
  j["edges"] = r.forward.total_edges();
  j["alive_states"] = r.alive_states;
  j["alive_edges"] = r.alive_edges;
  j["dead_ends"] = dead;
  j["dead_end_fraction"] =
      reachable == 0 ? 0.0 : static_cast<double>(dead) / static_cast<double>(reachable);
  j["complete_sequences"] = r.sequences;  // a decimal string: it passes 2^64
  j["seconds"] = {{"total", r.total_seconds},
                  {"backward", r.backward_seconds},
                  {"alive_graph", r.alive_seconds},
                  {"forward", r.forward.seconds},
                  {"forward_expanding", r.forward.phase_seconds[0]},
                  {"forward_deduplicating", r.forward.phase_seconds[1]}};
  j["peak_resident_bytes"] = peak_resident_bytes();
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
