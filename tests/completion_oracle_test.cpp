// The lazy completion oracle against the complete backward enumeration, and the engines on it
// against the engines on the full set: the same answers for every state, the same alive graphs
// and sequence counts, the same optima and the same plans.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "trussplan/core/structure.hpp"
#include "trussplan/io/truss_file.hpp"
#include "trussplan/search/completion_oracle.hpp"
#include "trussplan/search/dead_ends.hpp"
#include "trussplan/search/planner.hpp"
#include "trussplan/search/repair.hpp"
#include "trussplan/search/state_graph.hpp"

namespace trussplan {
namespace {

/// Every shipped truss and every generated shape up to the 2-ring.
std::vector<Structure> structures() {
  std::vector<Structure> out;
  for (const auto& entry : std::filesystem::directory_iterator(TRUSSPLAN_DATA_DIR)) {
    if (entry.path().extension() == ".json") out.push_back(io::read_truss_file(entry.path()));
  }
  for (LargeFace face : {LargeFace::Top, LargeFace::Bottom}) {
    out.push_back(generate::hexagon(1, face));
    if (face == LargeFace::Bottom) out.push_back(generate::hexagon(2, face));  // top: data/
    out.push_back(generate::parallelogram(3, 3, face));
    out.push_back(generate::parallelogram(2, 6, face));
    out.push_back(generate::parallelogram(4, 4, face));
    out.push_back(generate::triangle(4, face));
    out.push_back(generate::triangle(5, face));
    out.push_back(generate::trimmed_hexagon(2, 3, face));
  }
  return out;
}

template <typename F>
void for_each_structure(F&& f) {
  for (const Structure& s : structures()) {
    SCOPED_TRACE(s.name());
    dispatch_word_count(StateLayout(s).word_count(), [&](auto w) {
      constexpr int W = decltype(w)::value;
      const RuleTables<W> rules(s);
      f(rules, enumerate_backward(rules, EnumerationOptions{}));
    });
  }
}

TEST(CompletionOracle, LazyAnswersEqualTheBackwardSetOnEveryReachableState) {
  for_each_structure([](const auto& rules, const auto& backward) {
    using State = typename std::decay_t<decltype(rules.complete_state())>;
    constexpr int W = State::kWords;
    CompletionOracle<W> exact(rules, backward);
    CompletionOracle<W> lazy(rules);
    const DeadEndTest<W> test(rules);
    // Every reachable state, layer by layer, asked in the order a forward walk meets them; on
    // trusses of over 30 tasks (22 million reachable states on the NASA truss) every alive state
    // and every successor of one, which holds every dead end a walk can step into.
    const bool every_state = rules.task_count() <= 30;
    std::vector<State> layer{State{}};
    std::uint64_t asked = 0;
    while (!layer.empty()) {
      FlatStateSet<W> seen;
      seen.reset(layer.size() * 8);
      std::vector<State> next;
      for (const State& s : layer) {
        const bool completable = exact.can_complete(s);
        ASSERT_EQ(lazy.can_complete(s), completable);
        // The monotone test never calls a completable state dead.
        if (completable) {
          ASSERT_FALSE(test.dead(s));
        }
        ++asked;
        rules.for_each_successor(s, [&](int, const State& n, unsigned) {
          if (!seen.insert(n)) return;
          if (every_state || exact.can_complete(n)) {
            next.push_back(n);
          } else {
            ASSERT_FALSE(lazy.can_complete(n));
          }
        });
      }
      layer.swap(next);
    }
    EXPECT_GT(asked, 0u);
    EXPECT_EQ(lazy.status(), RunStatus::Complete);
  });
}

TEST(DeadEndTest, TheWordParallelTestAfterATaskEqualsTheWholeTest) {
  // Every generated shape up to the 2-ring and the 3-ring (four state words): the first states
  // a forward walk meets, dead ends included, each with every successor.
  std::vector<Structure> shapes = structures();
  shapes.push_back(generate::hexagon(3, LargeFace::Top));
  for (const Structure& s : shapes) {
    SCOPED_TRACE(s.name());
    dispatch_word_count(StateLayout(s).word_count(), [&](auto w) {
      constexpr int W = decltype(w)::value;
      const RuleTables<W> rules(s);
      const DeadEndTest<W> test(rules);
      typename DeadEndTest<W>::Context context;
      std::vector<Bits<W>> layer{Bits<W>{}};
      std::size_t tested = 0, dead = 0;
      while (!layer.empty() && tested < 200000) {
        FlatStateSet<W> seen;
        seen.reset(layer.size() * 8);
        std::vector<Bits<W>> next_layer;
        for (const Bits<W>& state : layer) {
          test.prepare(state, context);
          rules.for_each_successor(state, [&](int rule, const Bits<W>& next, unsigned) {
            const bool expected = test.dead(next);
            ASSERT_EQ(test.dead_after(context, rule), expected);
            ++tested;
            dead += expected ? 1 : 0;
            if (seen.insert(next) && next_layer.size() < 2000) next_layer.push_back(next);
          });
        }
        layer.swap(next_layer);
      }
      EXPECT_GT(tested, 0u);
      if (rules.task_count() > 20) {
        EXPECT_GT(dead, 0u);  // the walk met dead ends to tell apart
      }
    });
  }
}

TEST(CompletionOracle, AliveGraphsAndSequenceCountsAgree) {
  for_each_structure([](const auto& rules, const auto& backward) {
    constexpr int W = std::decay_t<decltype(rules.complete_state())>::kWords;
    CompletionOracle<W> lazy(rules);
    const AliveGraph<W> a = AliveGraph<W>::build(rules, backward);
    const AliveGraph<W> b = AliveGraph<W>::build(rules, lazy);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(a.edge_count(), b.edge_count());
    EXPECT_EQ(a.count_sequences(), b.count_sequences());
    for (std::size_t id = 0; id < a.size(); ++id)
      ASSERT_NE(b.find(a.state(static_cast<typename AliveGraph<W>::Id>(id))),
                AliveGraph<W>::kAbsent);
  });
}

TEST(CompletionOracle, PlansOnTheLazyOracleEqualPlansOnTheFullSet) {
  for_each_structure([](const auto& rules, const auto& backward) {
    constexpr int W = std::decay_t<decltype(rules.complete_state())>::kWords;
    const CostEvaluator costs(rules.structure(), default_facility());
    for (CostTerm term : {CostTerm::Rotation, CostTerm::Translation, CostTerm::Time}) {
      for (PlanMethod method :
           {PlanMethod::AStar, PlanMethod::DynamicProgramming, PlanMethod::Greedy}) {
        if (method == PlanMethod::AStar && term == CostTerm::Time) continue;  // DP's job
        SCOPED_TRACE(std::string(to_string(term)) + " " + to_string(method));
        PlanOptions options;
        options.method = method;
        options.weights = single_term_weights(term);
        CompletionOracle<W> lazy(rules);
        const PlanResult a = plan_assembly(rules, backward, costs, options);
        const PlanResult b = plan_assembly(rules, lazy, costs, options);
        EXPECT_EQ(a.status, b.status);
        // Tied optimal plans can sum their costs in another order; no plan is +infinity.
        if (a.objective != b.objective) {
          EXPECT_NEAR(a.objective, b.objective, 1e-9 * (1 + std::abs(a.objective)));
        }
        EXPECT_EQ(a.dead_end_after, b.dead_end_after);
        ASSERT_EQ(a.tasks.size(), b.tasks.size());
        // A* on the lazy oracle may also open the few dead ends the test misses, which can
        // break a tie between optimal plans the other way.
        if (method == PlanMethod::AStar) {
          if (b.status != PlanStatus::Optimal) continue;
          const auto violation = find_violation(rules.structure(), b.tasks);
          EXPECT_FALSE(violation.has_value()) << violation->step << ": " << violation->problem;
          continue;
        }
        for (std::size_t k = 0; k < a.tasks.size(); ++k) {
          EXPECT_EQ(a.tasks[k].piece, b.tasks[k].piece);
          EXPECT_EQ(a.tasks[k].direction, b.tasks[k].direction);
        }
      }
    }
  });
}

TEST(CompletionOracle, AStarOnTheLazyOracleFindsTheSameFirstPiecesInfeasible) {
  // On the lazy oracle A* dives from the empty state before it asks whether that state can be
  // completed at all, and asks only when the dive finds no plan.
  for_each_structure([](const auto& rules, const auto& backward) {
    constexpr int W = std::decay_t<decltype(rules.complete_state())>::kWords;
    const Structure& s = rules.structure();
    const CostEvaluator costs(s, default_facility());
    int infeasible = 0;
    // Every third piece: a few seconds in all, feasible and infeasible first pieces alike.
    for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); p += 3) {
      SCOPED_TRACE(piece_label(s.piece(p)));
      PlanOptions options;
      options.method = PlanMethod::AStar;
      options.weights = single_term_weights(CostTerm::Rotation);
      options.first_piece = p;
      CompletionOracle<W> lazy(rules);
      const PlanResult a = plan_assembly(rules, backward, costs, options);
      const PlanResult b = plan_assembly(rules, lazy, costs, options);
      ASSERT_EQ(a.status, b.status);
      if (a.status == PlanStatus::Infeasible) {
        ++infeasible;
        continue;
      }
      EXPECT_NEAR(a.objective, b.objective, 1e-9 * (1 + a.objective));
    }
    EXPECT_GT(infeasible, 0);
  });
}

}  // namespace
}  // namespace trussplan

namespace trussplan {
namespace {

TEST(CompletionOracle, RestructuringOnTheLazyOracleEqualsTheFullSet) {
  const std::vector<Structure> shapes = {generate::hexagon(1), generate::parallelogram(3, 3),
                                         generate::triangle(4), generate::triangle(5)};
  for (const Structure& s : shapes) {
    SCOPED_TRACE(s.name());
    const RuleTables<1> rules(s);
    const LayeredStates<1> backward = enumerate_backward(rules, EnumerationOptions{});
    const CostEvaluator costs(s, default_facility());
    for (CostTerm term : {CostTerm::Rotation, CostTerm::Translation}) {
      SCOPED_TRACE(to_string(term));
      const CostWeights weights = single_term_weights(term);
      RestructurePlanner<1> full(rules, backward, costs, weights);
      RestructurePlanner<1> lazy(rules, costs, weights);
      const PieceId fixture = full.default_fixture();
      ASSERT_EQ(lazy.default_fixture(), fixture);
      EXPECT_EQ(full.disassemble(fixture, {}).objective, lazy.disassemble(fixture, {}).objective);
      // A few struts, the fixture's own among them (a teardown and rebuild).
      for (StrutId strut : {StrutId{0}, static_cast<StrutId>(s.struts().size() / 2),
                            s.piece(fixture).struts.front()}) {
        const PlanResult a = full.repair(strut, fixture, {});
        const PlanResult b = lazy.repair(strut, fixture, {});
        EXPECT_EQ(a.status, b.status);
        EXPECT_NEAR(a.objective, b.objective, 1e-9);
        PlanScenario scenario = b.scenario;
        const auto violation = find_violation(s, b.tasks, scenario);
        EXPECT_FALSE(violation.has_value()) << violation->problem;
      }
      // Resuming halfway through the reverse of the full set's own disassembly (an assembly
      // from the fixture), so the pieces come in an order that installs them.
      const PlanResult d = full.disassemble(fixture, {});
      std::vector<PieceId> kept;
      for (std::size_t k = d.tasks.size(); k-- > d.tasks.size() / 2;)
        kept.push_back(d.tasks[k].piece);
      ASSERT_TRUE(full.completable(kept));
      EXPECT_NEAR(full.resume(kept, std::nullopt, fixture, {}).objective,
                  lazy.resume(kept, std::nullopt, fixture, {}).objective, 1e-9);
    }
  }
}

}  // namespace
}  // namespace trussplan
