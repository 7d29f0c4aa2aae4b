// Every engine keeps to the facility's limits, and `check` holds a plan to them. The facility
// model has one limit, the turntable's travel (docs/facility.md; the carriage and the base have
// no range): with it set, every plan an engine returns passes io::check_plan, which replays each
// task's pose against the facility written in the plan, the first task's included (it pays
// nothing, so its costs could not show an unreachable pose).
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "trussplan/core/structure.hpp"
#include "trussplan/costs/cost_model.hpp"
#include "trussplan/io/plan_check.hpp"
#include "trussplan/io/plan_file.hpp"
#include "trussplan/search/advisor.hpp"
#include "trussplan/search/pareto.hpp"
#include "trussplan/search/planner.hpp"
#include "trussplan/search/reference_rules.hpp"
#include "trussplan/search/repair.hpp"

namespace trussplan {
namespace {

/// The reference facility with a turntable that turns `degrees` either way from its zero.
Facility with_travel_limit(double degrees) {
  Facility f = default_facility();
  f.turntable_travel_limit_degrees = degrees;
  return f;
}

/// 30 degrees leaves two of the six hours (table angles 30 and -30), 90 degrees four.
constexpr double kTravelLimits[] = {30.0, 90.0};

std::vector<Structure> small_trusses() {
  return {generate::parallelogram(2, 2), generate::hexagon(1), generate::parallelogram(3, 3)};
}

/// What `trussplan check` says of `r` written as a plan file: empty when the plan is valid.
std::string check_problem(const Structure& s, const CostEvaluator& costs, const CostWeights& w,
                          const PlanResult& r) {
  const io::PlanVerdict verdict =
      io::check_plan(io::read_plan_string(io::plan_json(s, costs, w, r).dump(), "plan.json"));
  if (!verdict.violation) return "";
  return verdict.violation->where(static_cast<int>(r.tasks.size())) + ": " +
         verdict.violation->problem;
}

/// The first task whose pose the facility cannot reach, 1-based; 0 when every pose is reachable.
int first_unreachable_step(const Structure& s, const CostEvaluator& costs,
                           const std::vector<PlannedTask>& tasks) {
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    if (!costs.reachable({s.piece(tasks[k].piece).cell, tasks[k].direction}))
      return static_cast<int>(k) + 1;
  }
  return 0;
}

/// Calls f(rules, backward) with the rule tables and the backward enumeration of `s`.
template <typename F>
auto with_rules(const Structure& s, F&& f) {
  return dispatch_word_count(StateLayout(s).word_count(), [&](auto w) {
    constexpr int W = decltype(w)::value;
    const RuleTables<W> rules(s);
    const LayeredStates<W> backward = enumerate_backward(rules, EnumerationOptions{});
    return f(rules, backward);
  });
}

PlanResult plan(const Structure& s, const CostEvaluator& costs, const CostWeights& weights,
                PlanMethod method) {
  return with_rules(s, [&](const auto& rules, const auto& backward) {
    PlanOptions options;
    options.method = method;
    options.weights = weights;
    return plan_assembly(rules, backward, costs, options);
  });
}

const std::vector<CostWeights>& objectives() {
  static const std::vector<CostWeights> out = {single_term_weights(CostTerm::Rotation),
                                               single_term_weights(CostTerm::Translation),
                                               parse_cost_expression("rotation+time")};
  return out;
}

TEST(FacilityLimits, GreedyStartsFromADirectionTheTurntableReaches) {
  // Issue 18: greedy took the first piece's direction slot 0 (hour 12, table at 90 degrees)
  // whatever the travel limit, and check accepted the plan.
  const Structure s = generate::parallelogram(2, 2);
  const CostEvaluator costs(s, with_travel_limit(30.0));
  const CostWeights w = single_term_weights(CostTerm::Rotation);
  const PlanResult greedy = plan(s, costs, w, PlanMethod::Greedy);
  ASSERT_FALSE(greedy.tasks.empty());
  EXPECT_EQ(first_unreachable_step(s, costs, greedy.tasks), 0);
  if (greedy.status == PlanStatus::Feasible) {
    EXPECT_EQ(check_problem(s, costs, w, greedy), "");
  }
}

TEST(FacilityLimits, EveryAssemblyEnginePlansWithinTheTravelLimit) {
  for (const Structure& s : small_trusses()) {
    for (double limit : kTravelLimits) {
      const CostEvaluator costs(s, with_travel_limit(limit));
      for (const CostWeights& w : objectives()) {
        SCOPED_TRACE(s.name() + " / " + std::to_string(limit) + " deg / " + w.expression);
        const PlanResult dp = plan(s, costs, w, PlanMethod::DynamicProgramming);
        const PlanResult astar = plan(s, costs, w, PlanMethod::AStar);
        const PlanResult greedy = plan(s, costs, w, PlanMethod::Greedy);
        ASSERT_EQ(dp.status, astar.status);
        if (dp.status == PlanStatus::Optimal) {
          EXPECT_NEAR(dp.objective, astar.objective, 1e-9 * (1 + dp.objective));
          EXPECT_EQ(check_problem(s, costs, w, dp), "");
          EXPECT_EQ(check_problem(s, costs, w, astar), "");
        }
        // A dead end is no plan check accepts, but its poses are the facility's all the same.
        EXPECT_EQ(first_unreachable_step(s, costs, greedy.tasks), 0);
        if (greedy.status == PlanStatus::Feasible) {
          EXPECT_EQ(check_problem(s, costs, w, greedy), "");
          EXPECT_GE(greedy.objective, dp.objective - 1e-9);
        }
      }
    }
  }
}

TEST(FacilityLimits, RestructuringPlansStayWithinTheTravelLimit) {
  for (const Structure& s : small_trusses()) {
    for (double limit : kTravelLimits) {
      SCOPED_TRACE(s.name() + " / " + std::to_string(limit) + " deg");
      const CostEvaluator costs(s, with_travel_limit(limit));
      const CostWeights w = single_term_weights(CostTerm::Rotation);
      // An assembly's first tasks, to resume after.
      const PlanResult assembly = plan(s, costs, w, PlanMethod::AStar);
      with_rules(s, [&]<int W>(const RuleTables<W>& rules, const LayeredStates<W>& backward) {
        RestructurePlanner<W> planner(rules, backward, costs, w);
        const PieceId fixture =
            assembly.tasks.empty() ? planner.default_fixture() : assembly.tasks.front().piece;
        if (fixture == kNone) return 0;
        std::vector<PlanResult> results = {planner.disassemble(fixture, {})};
        for (StrutId strut = 0; strut < static_cast<StrutId>(s.struts().size()); strut += 5)
          results.push_back(planner.repair(strut, fixture, {}));
        if (assembly.tasks.size() > 3) {
          const std::vector<PieceId> installed = {assembly.tasks[0].piece, assembly.tasks[1].piece,
                                                  assembly.tasks[2].piece};
          results.push_back(planner.resume(installed, assembly.tasks[2], fixture, {}));
        }
        for (const PlanResult& r : results) {
          SCOPED_TRACE(to_string(r.scenario.kind));
          EXPECT_EQ(first_unreachable_step(s, costs, r.tasks), 0);
          if (r.status == PlanStatus::Optimal) {
            EXPECT_EQ(check_problem(s, costs, w, r), "");
          }
        }
        return 0;
      });
    }
  }
}

TEST(FacilityLimits, TheAdvisorOffersOnlyReachableTasks) {
  for (const Structure& s : small_trusses()) {
    for (double limit : kTravelLimits) {
      SCOPED_TRACE(s.name() + " / " + std::to_string(limit) + " deg");
      const CostEvaluator costs(s, with_travel_limit(limit));
      const CostWeights w = single_term_weights(CostTerm::Translation);
      const PlanResult optimum = plan(s, costs, w, PlanMethod::DynamicProgramming);
      with_rules(s, [&]<int W>(const RuleTables<W>& rules, const LayeredStates<W>& backward) {
        TaskAdvisor<W> advisor(rules, backward, costs, w);
        std::vector<PlannedTask> offered;
        for (const TaskOption& o : advisor.options({}, {}))
          offered.push_back(o.task);
        for (const PlannedTask& t : offered)
          EXPECT_EQ(first_unreachable_step(s, costs, {t}), 0) << piece_label(s.piece(t.piece));
        const std::vector<PlannedTask> completion = advisor.optimal_completion({}, {});
        EXPECT_EQ(completion.empty(), optimum.status != PlanStatus::Optimal);
        if (!completion.empty()) {
          PlanResult r = optimum;
          r.tasks = completion;
          EXPECT_EQ(check_problem(s, costs, w, r), "");
        }
        return 0;
      });
    }
  }
}

TEST(FacilityLimits, TheParetoFrontStaysWithinTheTravelLimit) {
  for (const Structure& s : small_trusses()) {
    for (double limit : kTravelLimits) {
      SCOPED_TRACE(s.name() + " / " + std::to_string(limit) + " deg");
      const CostEvaluator costs(s, with_travel_limit(limit));
      const CostWeights w = single_term_weights(CostTerm::Rotation);
      const PlanResult optimum = plan(s, costs, w, PlanMethod::DynamicProgramming);
      const ParetoResult front = with_rules(s, [&](const auto& rules, const auto& backward) {
        return pareto_front(rules, backward, costs, ParetoOptions{});
      });
      EXPECT_EQ(front.points.empty(), optimum.status != PlanStatus::Optimal);
      for (const ParetoPoint& p : front.points) {
        // Each point is a rotation plan like the optimum's, at its own rotation.
        PlanResult r = optimum;
        r.tasks = p.tasks;
        r.objective = r.lower_bound = r.upper_bound = p.first;
        EXPECT_EQ(check_problem(s, costs, w, r), "");
      }
    }
  }
}

TEST(FacilityLimits, CheckRejectsAPoseBeyondTheTravelLimit) {
  // A plan for the free turntable, written for one limited to 30 degrees: the first task whose
  // table angle lies beyond the limit is the violation, even when it is the first task.
  const Structure s = generate::parallelogram(3, 3);
  const CostEvaluator free_table(s, default_facility());
  const CostEvaluator limited(s, with_travel_limit(30.0));
  const CostWeights w = single_term_weights(CostTerm::Translation);
  const PlanResult r = plan(s, free_table, w, PlanMethod::AStar);
  const int step = first_unreachable_step(s, limited, r.tasks);
  ASSERT_GT(step, 0) << "the free table's plan happens to keep within 30 degrees";
  const io::PlanVerdict verdict =
      io::check_plan(io::read_plan_string(io::plan_json(s, limited, w, r).dump(), "plan.json"));
  ASSERT_TRUE(verdict.violation);
  EXPECT_EQ(verdict.violation->step, step);
  EXPECT_EQ(verdict.violation->item, "tasks[" + std::to_string(step - 1) + "].direction");
  EXPECT_NE(verdict.violation->problem.find("beyond the facility's travel limit of ±30°"),
            std::string::npos)
      << verdict.violation->problem;
}

}  // namespace
}  // namespace trussplan
