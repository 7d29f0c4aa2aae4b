// A mechanism is neither infeasibility nor a dead end (docs/plan-format.md, "Mechanisms"): a
// plan through a state whose struts cannot carry their weight is feasible, its stability +infinity
// at that step. Where every plan passes through one, the engines return a plan with an infinite
// objective, and `check` accepts it and names the steps.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "trussplan/core/structure.hpp"
#include "trussplan/costs/cost_model.hpp"
#include "trussplan/io/plan_check.hpp"
#include "trussplan/io/plan_file.hpp"
#include "trussplan/search/planner.hpp"
#include "trussplan/search/reference_rules.hpp"
#include "trussplan/search/repair.hpp"

namespace trussplan {
namespace {

PieceId piece_named(const Structure& s, const std::string& label) {
  for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
    if (piece_label(s.piece(p)) == label) return p;
  }
  ADD_FAILURE() << "no piece " << label;
  return kNone;
}

/// `check`'s verdict on `r` written as a plan file.
io::PlanVerdict checked(const Structure& s, const CostEvaluator& costs, const CostWeights& w,
                        const PlanResult& r) {
  return io::check_plan(io::read_plan_string(io::plan_json(s, costs, w, r).dump(), "plan.json"));
}

/// The steps whose state the replay finds a mechanism.
std::vector<int> mechanism_steps(const Structure& s, const CostEvaluator& costs,
                                 const PlanResult& r) {
  std::vector<int> steps;
  const std::vector<CostVector> breakdown = task_cost_breakdown(s, costs, r.tasks, r.scenario);
  for (std::size_t k = 0; k < breakdown.size(); ++k) {
    if (std::isinf(breakdown[k][index_of(CostTerm::Stability)]))
      steps.push_back(static_cast<int>(k) + 1);
  }
  return steps;
}

/// A complete, valid plan through a mechanism: an infinite objective, accepted by `check`, which
/// names the same steps the replay finds.
void expect_a_plan_through_a_mechanism(const Structure& s, const CostEvaluator& costs,
                                       const CostWeights& w, const PlanResult& r) {
  ASSERT_FALSE(r.tasks.empty());
  EXPECT_TRUE(std::isinf(r.objective)) << r.objective;
  const io::PlanVerdict verdict = checked(s, costs, w, r);
  EXPECT_FALSE(verdict.violation) << verdict.violation->problem;
  EXPECT_TRUE(std::isinf(verdict.objective));
  EXPECT_FALSE(verdict.mechanism_steps.empty());
  EXPECT_EQ(verdict.mechanism_steps, mechanism_steps(s, costs, r));
}

TEST(Mechanisms, AResumptionWhoseEveryCompletionIsAMechanismIsAPlanWithInfiniteCost) {
  // The complete 1-ring truss flexes with a tetrahedron's nodes fixed (costs_test
  // OneRingHexagonFlexes), so with T^(0,0) the fixture every completion ends in a mechanism.
  // Before issue 18 the planner pruned those paths and called the resumption infeasible.
  const Structure s = generate::hexagon(1);
  const CostEvaluator costs(s, default_facility());
  const PieceId fixture = piece_named(s, "T^(0,0)");
  const std::vector<PieceId> installed = {piece_named(s, "P12(-2,0)"), fixture};
  for (const char* cost : {"stability", "rotation+stability"}) {
    SCOPED_TRACE(cost);
    const CostWeights w = parse_cost_expression(cost);
    dispatch_word_count(StateLayout(s).word_count(), [&](auto words) {
      constexpr int W = decltype(words)::value;
      const RuleTables<W> rules(s);
      const LayeredStates<W> backward = enumerate_backward(rules, EnumerationOptions{});
      RestructurePlanner<W> planner(rules, backward, costs, w);
      const PlanResult r = planner.resume(installed, std::nullopt, fixture, {});
      EXPECT_EQ(r.status, PlanStatus::Optimal);
      expect_a_plan_through_a_mechanism(s, costs, w, r);
      // The same state held by the pentahedron instead: a finite plan, preferred as ever.
      const PlanResult stiff =
          planner.resume(installed, std::nullopt, piece_named(s, "P12(-2,0)"), {});
      EXPECT_EQ(stiff.status, PlanStatus::Optimal);
      EXPECT_TRUE(std::isfinite(stiff.objective));
      return 0;
    });
  }
}

}  // namespace
}  // namespace trussplan
