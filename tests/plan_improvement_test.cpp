// The pass that moves blocks of tasks in a stopped search's plan (search/src/plan_improvement.hpp)
// against the plan checker: from random complete assemblies, under each motion term and a sum,
// every improved plan replays (each task applies where it lands, the truss is complete), costs
// what the pass says it costs (the checker recomputes every step), keeps its first task, is never
// dearer than the plan it started from and never cheaper than the proven optimum; most are
// cheaper. A plan that weighs stability is returned as it is.
#include <gtest/gtest.h>

#include <array>
#include <random>

#include "plan_improvement.hpp"  // search/src
#include "test_files.hpp"
#include "trussplan/core/structure.hpp"
#include "trussplan/costs/cost_expression.hpp"
#include "trussplan/io/plan_check.hpp"
#include "trussplan/io/plan_file.hpp"
#include "trussplan/io/truss_file.hpp"
#include "trussplan/search/completion_oracle.hpp"
#include "trussplan/search/planner.hpp"

namespace trussplan {
namespace {

using detail::Completion;
using detail::PlanImprover;

/// A complete assembly drawn at random: each task uniformly among those that leave a state the
/// oracle can complete, in a random reachable direction.
template <int W>
std::vector<PlannedTask> random_assembly(const RuleTables<W>& rules, CompletionOracle<W>& oracle,
                                         const detail::TaskCostModel<W>& model, std::mt19937& rng) {
  std::vector<PlannedTask> tasks;
  Bits<W> s{};
  while (s != rules.complete_state()) {
    std::vector<std::pair<int, int>> options;  // (rule, direction slot)
    rules.for_each_successor(s, [&](int rule, const Bits<W>& next, unsigned dirs) {
      if (!oracle.can_complete(next)) return;
      for (int d = 0; d < rules.rule(rule).direction_count; ++d) {
        if ((dirs & (1u << d)) && model.reachable(model.pose_of(rule, d)))
          options.emplace_back(rule, d);
      }
    });
    if (options.empty()) return {};
    const auto [rule, slot] =
        options[std::uniform_int_distribution<std::size_t>(0, options.size() - 1)(rng)];
    tasks.push_back(detail::planned_task(rules.rule(rule), slot));
    s |= rules.rule(rule).adds;
  }
  return tasks;
}

/// The checker's verdict on `tasks` claimed to cost `objective` under `weights`.
io::PlanVerdict checked(const Structure& s, const CostEvaluator& costs, const CostWeights& weights,
                        const std::vector<PlannedTask>& tasks, double objective) {
  PlanResult r;
  r.status = PlanStatus::Incomplete;
  r.run_status = RunStatus::OutOfTime;
  r.method = "astar";
  r.tasks = tasks;
  r.objective = r.upper_bound = objective;
  r.lower_bound = 0.0;
  return io::check_plan(
      io::read_plan_string(io::plan_json(s, costs, weights, r).dump(), "plan.json"));
}

template <int W>
double optimum(const RuleTables<W>& rules, CompletionOracle<W>& oracle, const CostEvaluator& costs,
               const CostWeights& weights) {
  PlanOptions options;
  options.weights = weights;
  options.method = PlanMethod::AStar;
  const PlanResult r = plan_assembly(rules, oracle, costs, options);
  EXPECT_EQ(r.status, PlanStatus::Optimal);
  return r.objective;
}

constexpr const char* kCosts[] = {"rotation", "translation", "time", "energy",
                                  "1*rotation+0.5*time"};

/// Improves `plans_per_cost` random assemblies of `s` under each of kCosts, checking each; adds
/// to `improved[c]` the plans that got cheaper under kCosts[c].
template <int W>
void expect_improvements_check(const Structure& s, int plans_per_cost,
                               std::array<int, std::size(kCosts)>& improved) {
  const CostEvaluator costs(s, default_facility());
  const RuleTables<W> rules(s);
  CompletionOracle<W> oracle(rules);
  std::mt19937 rng(20261224);
  for (std::size_t c = 0; c < std::size(kCosts); ++c) {
    SCOPED_TRACE(kCosts[c]);
    const CostWeights weights = parse_cost_expression(kCosts[c]);
    detail::TaskCostModel<W> model(rules, costs, weights);
    const double best = optimum(rules, oracle, costs, weights);
    for (int k = 0; k < plans_per_cost; ++k) {
      const std::vector<PlannedTask> tasks = random_assembly(rules, oracle, model, rng);
      ASSERT_FALSE(tasks.empty());
      const io::PlanVerdict start = checked(s, costs, weights, tasks, 0.0);
      const Completion plan{tasks, start.objective};
      PlanImprover<W> improver(rules, model);
      const Completion out = improver.improve(plan, std::chrono::steady_clock::time_point::max());
      const io::PlanVerdict verdict = checked(s, costs, weights, out.tasks, out.cost);
      ASSERT_FALSE(verdict.violation.has_value()) << verdict.violation->problem;
      EXPECT_NEAR(verdict.objective, out.cost, 1e-9 * std::max(1.0, out.cost));
      EXPECT_EQ(out.tasks.size(), tasks.size());
      EXPECT_EQ(out.tasks.front().piece, tasks.front().piece);
      EXPECT_EQ(out.tasks.front().direction, tasks.front().direction);
      EXPECT_LE(out.cost, plan.cost);
      EXPECT_GE(out.cost, best - 1e-9 * std::max(1.0, best));
      EXPECT_EQ(improver.moves() > 0, out.cost < plan.cost);
      improved[c] += out.cost < plan.cost ? 1 : 0;
    }
  }
}

TEST(PlanImprovement, MovedBlocksReplayCostWhatTheCheckerSaysAndNeverPassTheOptimum) {
  std::array<int, std::size(kCosts)> improved{};
  expect_improvements_check<1>(io::read_truss_file(test::kDataDir / "hexagon-1.json"), 4, improved);
  expect_improvements_check<1>(io::read_truss_file(test::kDataDir / "rhombus-3x3.json"), 4,
                               improved);
  expect_improvements_check<1>(io::read_truss_file(test::kDataDir / "nasa-102.json"), 3, improved);
  // 11 random plans under each cost: random orders are far from optimal, so most improve (and
  // a pass that priced a term wrongly would give up on every plan of that cost).
  for (std::size_t c = 0; c < std::size(kCosts); ++c)
    EXPECT_GE(improved[c], 7) << kCosts[c];
}

TEST(PlanImprovement, AStabilityPlanIsLeftAsItIs) {
  const Structure s = io::read_truss_file(test::kDataDir / "hexagon-1.json");
  const CostEvaluator costs(s, default_facility());
  const RuleTables<1> rules(s);
  CompletionOracle<1> oracle(rules);
  const CostWeights weights = parse_cost_expression("translation+1000*stability");
  detail::TaskCostModel<1> model(rules, costs, weights);
  std::mt19937 rng(7);
  const std::vector<PlannedTask> tasks = random_assembly(rules, oracle, model, rng);
  const Completion plan{tasks, checked(s, costs, weights, tasks, 0.0).objective};
  PlanImprover<1> improver(rules, model);
  const Completion out = improver.improve(plan, std::chrono::steady_clock::time_point::max());
  EXPECT_EQ(out.cost, plan.cost);
  EXPECT_EQ(improver.moves(), 0u);
}

}  // namespace
}  // namespace trussplan
