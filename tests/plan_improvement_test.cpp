// The pass that moves and reorders blocks of tasks in a stopped search's plan
// (search/src/plan_improvement.hpp) against the plan checker: from random complete assemblies,
// under each motion term and a sum, every improved plan replays (each task applies where it lands,
// the truss is complete), costs what the pass says it costs (the checker recomputes every step),
// keeps its first task, is never dearer than the plan it started from and never cheaper than the
// proven optimum; most are cheaper. Where one window of the exact reorder spans the plan, the pass
// ends at the optimum that keeps the first task. A plan that weighs stability is returned as it is.
#include <gtest/gtest.h>

#include <array>
#include <map>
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

/// The cheapest completion of `s` with the last task at `pose`, by a search over every sequence
/// of tasks (memoised on the state and the pose): the optimum of the plans that keep their first
/// task, priced as the improver prices them.
double cheapest_rest(const RuleTables<1>& rules, detail::TaskCostModel<1>& model, const Bits<1>& s,
                     int pose, std::map<std::pair<std::uint64_t, int>, double>& memo) {
  if (s == rules.complete_state()) return 0.0;
  const auto key = std::make_pair(s.w[0], pose);
  if (const auto it = memo.find(key); it != memo.end()) return it->second;
  double best = detail::kInfinity;
  const double inertia = model.inertia(s);
  rules.for_each_successor(s, [&](int rule, const Bits<1>& next, unsigned dirs) {
    const double install = model.install(model.struts_added(model.present(s), rule));
    for (int d = 0; d < rules.rule(rule).direction_count; ++d) {
      const int q = model.pose_of(rule, d);
      if (!(dirs & (1u << d)) || !model.reachable(q)) continue;
      best = std::min(best, install + model.motion(pose, q, inertia) +
                                cheapest_rest(rules, model, next, q, memo));
    }
  });
  return memo[key] = best;
}

TEST(PlanImprovement, AWindowOverTheWholePlanFindsTheOptimumThatKeepsTheFirstTask) {
  // Up to 15 tasks, the first window reorders every task after the first: whatever random plan
  // it starts from, the pass ends at the cheapest plan with the same first task (block moves
  // alone stop short of it on some of these).
  for (const Structure& s : {io::read_truss_file(test::kDataDir / "hexagon-1.json"),
                             io::read_truss_file(test::kDataDir / "rhombus-3x3.json"),
                             generate::triangle(4), generate::parallelogram(3, 4)}) {
    SCOPED_TRACE(s.name());
    const CostEvaluator costs(s, default_facility());
    const RuleTables<1> rules(s);
    CompletionOracle<1> oracle(rules);
    std::mt19937 rng(20261225);
    for (const char* cost : kCosts) {
      SCOPED_TRACE(cost);
      detail::TaskCostModel<1> model(rules, costs, parse_cost_expression(cost));
      for (int k = 0; k < 3; ++k) {
        const std::vector<PlannedTask> tasks = random_assembly(rules, oracle, model, rng);
        ASSERT_FALSE(tasks.empty());
        ASSERT_LE(tasks.size(), 1u + PlanImprover<1>::kReorderWindow);
        const Completion plan{tasks, checked(s, costs, model.weights(), tasks, 0.0).objective};
        const Completion out = PlanImprover<1>(rules, model)
                                   .improve(plan, std::chrono::steady_clock::time_point::max());
        int first = -1;
        int first_slot = -1;
        rules.for_each_successor(Bits<1>{}, [&](int rule, const Bits<1>&, unsigned dirs) {
          for (int d = 0; d < rules.rule(rule).direction_count; ++d) {
            if ((dirs & (1u << d)) && rules.rule(rule).piece == tasks.front().piece &&
                rules.rule(rule).directions[static_cast<std::size_t>(d)] ==
                    tasks.front().direction) {
              first = rule;
              first_slot = d;
            }
          }
        });
        ASSERT_GE(first, 0);
        std::map<std::pair<std::uint64_t, int>, double> memo;
        const double best = cheapest_rest(rules, model, rules.rule(first).adds,
                                          model.pose_of(first, first_slot), memo);
        EXPECT_NEAR(out.cost, best, 1e-9 * std::max(1.0, best));
      }
    }
  }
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
