// One stability analysis on the NASA 102-strut truss: the block LDL' that answers
// CostEvaluator::stability against the CHOLMOD reference (stability_reference), on the same
// states: a sample of those that `trussplan plan data/nasa-102.json --cost stability --first
// 1,1:P12` analyses, with that piece's nodes fixed. The per_call counter is the CPU time of one
// analysis. One core. Run, alternating the two:
//   build/bench/stability_bench --benchmark_repetitions=5 --benchmark_enable_random_interleaving
#include <benchmark/benchmark.h>

#include <bitset>
#include <filesystem>
#include <string>
#include <vector>

#include "trussplan/costs/cost_model.hpp"
#include "trussplan/io/truss_file.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/rules.hpp"
#include "trussplan/search/state_graph.hpp"

namespace trussplan {
namespace {

constexpr std::size_t kMaxStruts = 128;  // the NASA truss has 102

/// The truss, its evaluator and the states to analyse, built once: every 60th alive state after
/// the first piece 1,1:P12 (the half octahedron at cell (1, 1), apex at 12 o'clock), in the alive
/// graph's order, which is the dynamic programme's. The programme analyses each alive state once,
/// so these have the same mix of sizes as the plan's 184,152 analyses.
struct PlanStates {
  Structure structure;
  CostEvaluator costs;
  std::vector<NodeId> fixed;
  std::vector<std::vector<StrutId>> installed;  // one state each
  double mean_free_dofs = 0.0;
  int mechanisms = 0;

  PlanStates()
      : structure(io::read_truss_file(std::filesystem::path(TRUSSPLAN_DATA_DIR) / "nasa-102.json")),
        costs(structure, default_facility()) {
    const PieceId first = structure.piece_of(structure.unit_at(Cell{1, 1}), Hour::from_clock(12));
    fixed = structure.piece(first).nodes;
    const RuleTables<1> rules(structure);
    const AliveGraph<1> graph =
        AliveGraph<1>::build(rules, enumerate_backward(rules, EnumerationOptions{}), first);
    // A state's struts: its predecessor's and those of the task's piece (an octahedron's two
    // halves share the four struts of its square). Ids are in topological order.
    std::vector<std::bitset<kMaxStruts>> struts(graph.size());
    if (graph.state(graph.source()).any()) {
      for (const StrutId id : structure.piece(first).struts) {
        struts[graph.source()].set(static_cast<std::size_t>(id));
      }
    }
    for (AliveGraph<1>::Id id = 0; id < graph.size(); ++id) {
      for (const auto& edge : graph.out_edges(id)) {
        struts[edge.target] = struts[id];
        for (const StrutId strut : structure.piece(rules.rule(edge.rule).piece).struts) {
          struts[edge.target].set(static_cast<std::size_t>(strut));
        }
      }
    }
    for (std::size_t id = 1; id < struts.size(); id += 60) {
      std::vector<StrutId>& state = installed.emplace_back();
      for (std::size_t strut = 0; strut < structure.struts().size(); ++strut) {
        if (struts[id].test(strut)) state.push_back(static_cast<StrutId>(strut));
      }
      const StabilityResult r = costs.stability(state, fixed);
      mechanisms += r.mechanism ? 1 : 0;
      mean_free_dofs += r.free_dofs;
    }
    mean_free_dofs /= static_cast<double>(installed.size());
  }
};

const PlanStates& plan_states() {
  static const PlanStates states;
  return states;
}

void analyse_states(benchmark::State& state, bool reference) {
  const PlanStates& w = plan_states();
  for (auto _ : state) {
    for (const auto& installed : w.installed) {
      benchmark::DoNotOptimize(reference ? w.costs.stability_reference(installed, w.fixed)
                                         : w.costs.stability(installed, w.fixed));
    }
  }
  state.counters["per_call"] = benchmark::Counter(
      static_cast<double>(w.installed.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["states"] = static_cast<double>(w.installed.size());
  state.counters["mechanisms"] = w.mechanisms;
  state.counters["mean_free_dofs"] = w.mean_free_dofs;
}

BENCHMARK_CAPTURE(analyse_states, block_ldl, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(analyse_states, cholmod, true)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace trussplan

BENCHMARK_MAIN();
