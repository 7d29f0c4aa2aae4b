// Disassembly and teardown past one state word (issue 13): the removal oracle against the exact
// alive set, and the 3-ring's rotation optima, proven where the search without the oracle, its
// dives and the reversed assembly ran out of time.
#include <gtest/gtest.h>

#include <chrono>
#include <random>

#include "trussplan/core/structure.hpp"
#include "trussplan/costs/cost_model.hpp"
#include "trussplan/search/completion_oracle.hpp"
#include "trussplan/search/planner.hpp"
#include "trussplan/search/reference_rules.hpp"
#include "trussplan/search/removal_oracle.hpp"
#include "trussplan/search/repair.hpp"
#include "trussplan/search/state_graph.hpp"

namespace trussplan {
namespace {

/// The plan is valid under its scenario and its costs, recomputed, give its objective.
void expect_valid(const Structure& s, const CostEvaluator& costs, const CostWeights& w,
                  const PlanResult& r) {
  const auto violation = find_violation(s, r.tasks, r.scenario);
  EXPECT_FALSE(violation.has_value())
      << (violation ? "step " + std::to_string(violation->step) + ": " + violation->problem : "");
  double total = w.combine(replacement_costs(costs, r.scenario));
  for (const CostVector& v : task_cost_breakdown(s, costs, r.tasks, r.scenario))
    total += w.combine(v);
  EXPECT_NEAR(total, r.objective, 1e-7 * (1 + r.objective));
}

template <int W>
Bits<W> first_piece_bits(const RuleTables<W>& rules, PieceId piece) {
  for (const TaskRule<W>& r : rules.rules()) {
    if (r.piece == piece && r.role != TaskRole::SecondHalf) return r.adds;
  }
  return {};
}

Budget within(double seconds) {
  Budget b;
  b.deadline = std::chrono::steady_clock::now() +
               std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                   std::chrono::duration<double>(seconds));
  return b;
}

// Along random removal walks from the complete NASA truss (the fixture kept), the oracle says a
// state can be taken down exactly when it is alive with the fixture first (states reached by
// removals can all be completed), and its monotone test passes every alive state.
TEST(RemovalOracle, AgreesWithTheAliveSetOnRemovalWalks) {
  const Structure s = generate::hexagon(2);
  const RuleTables<1> rules(s);
  const LayeredStates<1> backward = enumerate_backward(rules, EnumerationOptions{});
  CompletionOracle<1> completion(rules, backward);
  const CostEvaluator costs(s, default_facility());
  const RestructurePlanner<1> planner(rules, backward, costs,
                                      single_term_weights(CostTerm::Rotation));
  const PieceId fixture = planner.default_fixture();
  ASSERT_NE(fixture, kNone);
  const AliveGraph<1> alive = AliveGraph<1>::build(rules, completion, fixture);
  ASSERT_EQ(alive.status(), RunStatus::Complete);
  const Bits<1> fixture_bits = first_piece_bits(rules, fixture);
  RemovalOracle<1> oracle(rules, fixture_bits);
  for (std::size_t id = 0; id < alive.size(); id += 7)
    ASSERT_TRUE(oracle.passes_test(alive.state(static_cast<AliveGraph<1>::Id>(id))));

  std::mt19937 random(13);
  int alive_seen = 0;
  int dead_seen = 0;
  int dead_tested = 0;  // dead states the monotone test alone rejects
  for (int walk = 0; walk < 60; ++walk) {
    Bits<1> state = rules.complete_state();
    while (state != fixture_bits) {
      std::vector<Bits<1>> removals;
      rules.for_each_predecessor(state, [&](int, const Bits<1>& before, unsigned) {
        if ((before & fixture_bits) == fixture_bits) removals.push_back(before);
      });
      if (removals.empty()) break;
      state = removals[random() % removals.size()];
      const bool expected = alive.find(state) != AliveGraph<1>::kAbsent;
      ASSERT_EQ(oracle.can_take_down(state), expected);
      EXPECT_TRUE(oracle.may_take_down(state) || !expected);
      if (expected) {
        ++alive_seen;
      } else {
        ++dead_seen;
        if (!oracle.passes_test(state)) ++dead_tested;
      }
    }
  }
  EXPECT_GT(alive_seen, 100);
  EXPECT_GT(dead_seen, 100);
  EXPECT_GT(dead_tested, 0);
  EXPECT_EQ(oracle.status(), RunStatus::Complete);
}

// The 3-ring (167 state bits, 3 words) under rotation: the disassembly's optimum is the
// assembly's from the fixture (rotation is the same either way), the teardown and rebuild twice
// it, both proven in well under a second where the search before ran out of time.
TEST(RemovalOracle, ThreeRingDisassemblyAndTeardownAreProvenUnderRotation) {
  const Structure s = generate::hexagon(3);
  const RuleTables<4> rules(s);
  ASSERT_GT(rules.layout().word_count(), 1);
  const CostEvaluator costs(s, default_facility());
  const CostWeights w = single_term_weights(CostTerm::Rotation);
  RestructurePlanner<4> planner(rules, costs, w);
  const PieceId fixture = planner.default_fixture();
  ASSERT_NE(fixture, kNone);

  CompletionOracle<4> oracle(rules);
  PlanOptions options;
  options.weights = w;
  options.first_piece = fixture;
  options.budget = within(20);
  const PlanResult assembly = plan_assembly(rules, oracle, costs, options);
  ASSERT_EQ(assembly.status, PlanStatus::Optimal);

  const PlanResult d = planner.disassemble(fixture, within(20));
  ASSERT_EQ(d.status, PlanStatus::Optimal) << d.lower_bound << " " << d.upper_bound;
  EXPECT_NEAR(d.objective, assembly.objective, 1e-9);
  EXPECT_EQ(d.tasks.back().piece, fixture);
  EXPECT_EQ(static_cast<int>(d.tasks.size()), s.task_count());
  expect_valid(s, costs, w, d);

  const PlanResult t = planner.teardown_and_rebuild(0, fixture, within(20));
  ASSERT_EQ(t.status, PlanStatus::Optimal) << t.lower_bound << " " << t.upper_bound;
  EXPECT_NEAR(t.objective, 2 * assembly.objective, 1e-9);
  EXPECT_EQ(static_cast<int>(t.tasks.size()), 2 * s.task_count());
  expect_valid(s, costs, w, t);

  // A repair of a strut the fixture does not hold stays below the teardown.
  const PlanResult r = planner.repair(17, fixture, within(20));
  ASSERT_EQ(r.status, PlanStatus::Optimal);
  EXPECT_LE(r.objective, t.objective);
  expect_valid(s, costs, w, r);
}

}  // namespace
}  // namespace trussplan
