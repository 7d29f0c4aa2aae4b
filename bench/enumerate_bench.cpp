// Full enumeration of the NASA 102-strut truss (2-ring hexagon), first piece free; the lazy
// completion oracle and the dead-end test on it; canonical enumeration of it and of the 3-ring;
// the rule kernel on 1- to 5-word states.
// Run: build/bench/enumerate_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "trussplan/core/structure.hpp"
#include "trussplan/search/canonical_enumerate.hpp"
#include "trussplan/search/completion_oracle.hpp"
#include "trussplan/search/dead_ends.hpp"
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

/// The same graph through the lazy completion oracle: no backward pass.
void BM_AliveGraphLazyNasa(benchmark::State& state) {
  const Structure s = generate::hexagon(2);
  const RuleTables<1> rules(s);
  std::size_t alive = 0;
  std::uint64_t searches = 0;
  std::uint64_t expansions = 0;
  for (auto _ : state) {
    CompletionOracle<1> oracle(rules);
    const AliveGraph<1> g = AliveGraph<1>::build(rules, oracle);
    alive = g.size();
    searches = oracle.searches();
    expansions = oracle.expansions();
    if (alive != 239958) state.SkipWithError("wrong alive count");
  }
  state.counters["alive"] = static_cast<double>(alive);
  state.counters["oracle_searches"] = static_cast<double>(searches);
  state.counters["oracle_expansions"] = static_cast<double>(expansions);
}
BENCHMARK(BM_AliveGraphLazyNasa)->Unit(benchmark::kMillisecond)->UseRealTime();

/// Enumeration on canonical states (what `enumerate` runs past one state word): the NASA truss
/// (Arg 2, against the direct engines' totals) and the 3-ring (Arg 3, minutes: one iteration).
void BM_CanonicalEnumeration(benchmark::State& state) {
  const Structure s = generate::hexagon(static_cast<int>(state.range(0)));
  dispatch_word_count(StateLayout(s).word_count(), [&](auto w) {
    constexpr int W = decltype(w)::value;
    const RuleTables<W> rules(s);
    EnumerationOptions options;
    options.threads = 2;
    CanonicalEnumeration c;
    for (auto _ : state) {
      c = enumerate_canonical(rules, enumeration_symmetries(rules, std::nullopt), options);
      if (c.status != RunStatus::Complete) state.SkipWithError("enumeration stopped");
      if (state.range(0) == 2 &&
          c.sequences() != boost::multiprecision::cpp_int("381465599990283852926870400"))
        state.SkipWithError("wrong sequence count");
    }
    state.counters["completable"] = static_cast<double>(c.completable_states());
    state.counters["alive"] = static_cast<double>(c.alive_states());
    state.counters["backward_s"] = c.backward_seconds;
    state.counters["alive_s"] = c.alive_seconds;
    state.counters["peak_MiB"] = static_cast<double>(c.peak_bytes) / (1 << 20);
  });
}
BENCHMARK(BM_CanonicalEnumeration)
    ->Arg(2)
    ->Arg(3)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

/// How much the monotone dead-end test alone leaves: a forward walk that enters only the states
/// it passes, and how many of those are dead ends after all (by the backward set).
void BM_DeadEndTestWalkNasa(benchmark::State& state) {
  const Structure s = generate::hexagon(2);
  const RuleTables<1> rules(s);
  const LayeredStates<1> backward = enumerate_backward(rules, EnumerationOptions{});
  CompletionOracle<1> exact(rules, backward);
  const DeadEndTest<1> test(rules);
  std::uint64_t met = 0;
  std::uint64_t dead = 0;
  std::uint64_t rejected = 0;
  for (auto _ : state) {
    met = dead = rejected = 0;
    std::vector<Bits<1>> layer{Bits<1>{}};
    while (!layer.empty()) {
      FlatStateSet<1> seen;
      seen.reset(layer.size() * 4);
      std::vector<Bits<1>> next;
      for (const Bits<1>& st : layer) {
        ++met;
        dead += exact.can_complete(st) ? 0 : 1;
        rules.for_each_successor(st, [&](int, const Bits<1>& n, unsigned) {
          if (!seen.insert(n)) return;
          if (test.dead(n)) {
            ++rejected;
          } else {
            next.push_back(n);
          }
        });
      }
      layer.swap(next);
    }
  }
  state.counters["states_met"] = static_cast<double>(met);
  state.counters["dead_among_them"] = static_cast<double>(dead);
  state.counters["rejected_by_test"] = static_cast<double>(rejected);
}
BENCHMARK(BM_DeadEndTestWalkNasa)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

/// All successors (and predecessors) of one state: the rule kernel for up to four state words,
/// the per-unit walk beyond, over 20,000 states of random assembly walks on an N-ring hexagon.
template <bool kPredecessors>
void BM_NeighboursOfAState(benchmark::State& state) {
  const Structure s = generate::hexagon(static_cast<int>(state.range(0)));
  dispatch_word_count(StateLayout(s).word_count(), [&](auto words) {
    constexpr int W = decltype(words)::value;
    const RuleTables<W> rules(s);
    std::mt19937_64 random(1);
    std::vector<Bits<W>> states;
    while (states.size() < 20000) {
      Bits<W> st{};
      while (st != rules.complete_state()) {
        std::vector<Bits<W>> next;
        rules.for_each_successor(st, [&](int, const Bits<W>& n, unsigned) { next.push_back(n); });
        if (next.empty()) break;
        st = next[random() % next.size()];
        states.push_back(st);
      }
    }
    std::uint64_t sum = 0;
    for (auto _ : state) {
      for (const Bits<W>& st : states) {
        const auto count = [&](int r, const Bits<W>& n, unsigned d) { sum += r + d + n.w[0]; };
        if constexpr (kPredecessors) {
          rules.for_each_predecessor(st, count);
        } else {
          rules.for_each_successor(st, count);
        }
      }
    }
    benchmark::DoNotOptimize(sum);
    state.counters["words"] = W;
    state.counters["ns_per_state"] = benchmark::Counter(
        static_cast<double>(states.size()),
        benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  });
}
BENCHMARK(BM_NeighboursOfAState<false>)->Arg(2)->Arg(3)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NeighboursOfAState<true>)->Arg(2)->Arg(3)->Arg(4)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace trussplan

BENCHMARK_MAIN();
