// Optimal plans of the NASA 102-strut truss, end to end: read the truss file, plan (dead ends
// recognised by the lazy completion oracle, as `trussplan plan` does), write the plan file; then
// the 3- and 4-ring hexagons: their rotation optima, the 3-ring's translation optimum, and anytime
// plans under translation and time within a time limit (the bounds reached are the counters). One
// core. Run: build/bench/plan_bench
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include "trussplan/costs/cost_model.hpp"
#include "trussplan/io/atomic_write.hpp"
#include "trussplan/io/plan_file.hpp"
#include "trussplan/io/truss_file.hpp"
#include "trussplan/search/planner.hpp"

namespace trussplan {
namespace {

void plan_end_to_end(benchmark::State& state, const char* cost, PlanMethod method,
                     double expected) {
  const std::filesystem::path input = std::filesystem::path(TRUSSPLAN_DATA_DIR) / "nasa-102.json";
  const std::filesystem::path output =
      std::filesystem::temp_directory_path() / "trussplan-bench-plan.json";
  const CostWeights weights = parse_cost_expression(cost);
  PlanResult last;
  for (auto _ : state) {
    const Structure s = io::read_truss_file(input);
    const CostEvaluator costs(s, default_facility());
    const RuleTables<1> rules(s);
    CompletionOracle<1> oracle(rules);
    PlanOptions options;
    options.method = method;
    options.weights = weights;
    last = plan_assembly(rules, oracle, costs, options);
    if (last.status != PlanStatus::Optimal ||
        std::abs(last.objective - expected) > 1e-6 * (1 + expected)) {
      state.SkipWithError("wrong optimum");
    }
    io::write_file_atomically(output, io::plan_json(s, costs, weights, last).dump(2));
  }
  state.counters["objective"] = last.objective;
  state.counters["expanded"] = static_cast<double>(last.stats.states_expanded);
  // 239,958 alive states; 1,605,768 (state, entry pose) values for DP.
  state.counters["expanded_per_alive"] = static_cast<double>(last.stats.states_expanded) / 239958.0;
}

// Expected optima, as found by both DP and A* (tests/planner_test.cpp cross-checks them).
BENCHMARK_CAPTURE(plan_end_to_end, rotation_astar, "rotation", PlanMethod::AStar, 240.0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(plan_end_to_end, rotation_dp, "rotation", PlanMethod::DynamicProgramming, 240.0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(plan_end_to_end, translation_astar, "translation", PlanMethod::AStar, 9.041452)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(plan_end_to_end, translation_dp, "translation", PlanMethod::DynamicProgramming,
                  9.041452)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(plan_end_to_end, time_dp, "time", PlanMethod::DynamicProgramming, 5915.547005)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(plan_end_to_end, time_astar, "time", PlanMethod::AStar, 5915.547005)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(plan_end_to_end, energy_dp, "energy", PlanMethod::DynamicProgramming, 1969.094524)
    ->Unit(benchmark::kMillisecond);

/// A generated hexagon of `rings` rings under `cost`, stopped after `seconds` (0: none); an
/// expected optimum > 0 must be proven.
void plan_hexagon(benchmark::State& state, int rings, const char* cost, double seconds,
                  double expected) {
  const Structure s = generate::hexagon(rings);
  const CostEvaluator costs(s, default_facility());
  const CostWeights weights = parse_cost_expression(cost);
  PlanResult last;
  for (auto _ : state) {
    last = dispatch_word_count(StateLayout(s).word_count(), [&](auto words) {
      constexpr int W = decltype(words)::value;
      const RuleTables<W> rules(s);
      CompletionOracle<W> oracle(rules);
      PlanOptions options;
      options.weights = weights;
      if (seconds > 0) {
        options.budget.deadline = std::chrono::steady_clock::now() +
                                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>(seconds));
      }
      return plan_assembly(rules, oracle, costs, options);
    });
    if (expected > 0 && (last.status != PlanStatus::Optimal ||
                         std::abs(last.objective - expected) > 1e-6 * (1 + expected))) {
      state.SkipWithError("wrong optimum");
    }
    if (last.tasks.empty()) state.SkipWithError("no plan");
  }
  state.counters["lower_bound"] = last.lower_bound;
  state.counters["upper_bound"] = last.upper_bound;
  state.counters["expanded"] = static_cast<double>(last.stats.states_expanded);
}

BENCHMARK_CAPTURE(plan_hexagon, ring3_rotation, 3, "rotation", 0.0, 240.0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(plan_hexagon, ring4_rotation, 4, "rotation", 0.0, 240.0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
// The proofs: about 16 s and 0.7 GiB, 2 minutes and 2.7 GiB (docs/performance.md).
BENCHMARK_CAPTURE(plan_hexagon, ring3_translation, 3, "translation", 0.0, 21.7735027)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(plan_hexagon, ring3_time, 3, "time", 0.0, 14229.547005)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
// Not proven in minutes: the bound and plan after 60 s.
BENCHMARK_CAPTURE(plan_hexagon, ring3_energy_60s, 3, "energy", 60.0, 0.0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(plan_hexagon, ring4_translation_60s, 4, "translation", 60.0, 0.0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace trussplan

BENCHMARK_MAIN();
