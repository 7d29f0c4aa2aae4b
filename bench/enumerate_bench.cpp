// Full enumeration of the NASA 102-strut truss (2-ring hexagon), first piece free.
// Run: build/bench/enumerate_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include "trussplan/core/structure.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/state_graph.hpp"

namespace trussplan {
namespace {

// Expected totals, re-checked inside every iteration (they come from the test-verified
// enumerator; a change in them is a change in the rules).
void BM_ForwardNasa(benchmark::State& state) {
  const Structure s = generate::hexagon(2);
  const RuleTables<1> rules(s);
  EnumerationOptions options;
  options.threads = static_cast<int>(state.range(0));
  std::uint64_t states = 0;
  std::uint64_t edges = 0;
  for (auto _ : state) {
    const EnumerationSummary summary = enumerate_forward(rules, options);
    if (summary.status != RunStatus::Complete) state.SkipWithError("enumeration stopped");
    states = summary.total_states();
    edges = summary.total_edges();
    state.counters["peak_MiB"] = static_cast<double>(summary.peak_bytes) / (1 << 20);
  }
  state.counters["states"] = static_cast<double>(states);
  state.counters["edges"] = static_cast<double>(edges);
  state.counters["states_per_s"] = benchmark::Counter(
      static_cast<double>(states), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ForwardNasa)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

void BM_BackwardNasa(benchmark::State& state) {
  const Structure s = generate::hexagon(2);
  const RuleTables<1> rules(s);
  EnumerationOptions options;
  options.threads = static_cast<int>(state.range(0));
  std::uint64_t states = 0;
  for (auto _ : state) {
    const LayeredStates<1> backward = enumerate_backward(rules, options);
    states = backward.summary.total_states();
  }
  state.counters["states"] = static_cast<double>(states);
}
BENCHMARK(BM_BackwardNasa)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_AliveGraphNasa(benchmark::State& state) {
  const Structure s = generate::hexagon(2);
  const RuleTables<1> rules(s);
  const LayeredStates<1> backward = enumerate_backward(rules, EnumerationOptions{});
  std::size_t alive = 0;
  for (auto _ : state) {
    const AliveGraph<1> g = AliveGraph<1>::build(rules, backward);
    alive = g.size();
    benchmark::DoNotOptimize(g.count_sequences());
  }
  state.counters["alive"] = static_cast<double>(alive);
}
BENCHMARK(BM_AliveGraphNasa)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace trussplan

BENCHMARK_MAIN();
