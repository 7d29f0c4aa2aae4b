// The advisor's menus: every feasible task offered, each option's immediate cost recomputed from
// the plan alone, its cost-to-go against a memoised brute force over every installation order,
// and the dead-end marks against that brute force's verdict.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <string_view>
#include <tuple>

#include "restructure_oracle.hpp"
#include "trussplan/core/structure.hpp"
#include "trussplan/search/advisor.hpp"
#include "trussplan/search/reference_rules.hpp"

namespace trussplan {
namespace {

using oracle::BruteForceRestructure;

std::vector<CostWeights> objectives() {
  std::vector<CostWeights> out;
  for (CostTerm t : kAllCostTerms)
    out.push_back(single_term_weights(t));
  out.push_back(parse_cost_expression("1*rotation+0.5*time+2*translation"));
  return out;
}

struct Advised {
  Advised(const Structure& s, const CostEvaluator& costs, const CostWeights& weights)
      : rules(s),
        backward(enumerate_backward(rules, EnumerationOptions{})),
        advisor(rules, backward, costs, weights) {}
  RuleTables<1> rules;
  LayeredStates<1> backward;
  TaskAdvisor<1> advisor;
};

/// The feasible (piece, direction) pairs after `done`, by AssemblyReplay, at reachable poses.
std::set<std::pair<PieceId, int>> feasible_tasks(const Structure& s, const CostEvaluator& costs,
                                                 const std::vector<PlannedTask>& done) {
  AssemblyReplay replay(s);
  for (const PlannedTask& t : done)
    replay.install(t.piece);
  std::set<std::pair<PieceId, int>> out;
  for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
    for (Hour d : replay.check(p).directions) {
      if (costs.reachable(Pose{s.piece(p).cell, d})) out.emplace(p, d.index());
    }
  }
  return out;
}

std::vector<PieceId> pieces_of(const std::vector<PlannedTask>& tasks) {
  std::vector<PieceId> out;
  for (const PlannedTask& t : tasks)
    out.push_back(t.piece);
  return out;
}

/// Walks the menus from the empty state, checking every option, and follows random choices
/// (dead ends included) to the end; `walks` times.
void check_menus(const Structure& s, const CostWeights& weights, int walks) {
  const CostEvaluator costs(s, default_facility());
  Advised a(s, costs, weights);
  BruteForceRestructure brute(s, costs, weights);
  std::mt19937 random(7);
  for (int walk = 0; walk < walks; ++walk) {
    std::vector<PlannedTask> done;
    while (true) {
      const std::vector<TaskOption> menu = a.advisor.options(done);
      std::set<std::pair<PieceId, int>> offered;
      for (const TaskOption& o : menu)
        offered.emplace(o.task.piece, o.task.direction.index());
      ASSERT_EQ(offered, feasible_tasks(s, costs, done)) << "after " << done.size() << " tasks";
      ASSERT_EQ(offered.size(), menu.size());
      if (menu.empty()) break;
      for (std::size_t k = 0; k < menu.size(); ++k) {
        const TaskOption& o = menu[k];
        std::vector<PlannedTask> next = done;
        next.push_back(o.task);
        const double immediate = weights.combine(task_cost_breakdown(s, costs, next).back());
        EXPECT_NEAR(o.immediate, immediate, 1e-9 * (1 + immediate));
        const PieceId fixture = next.front().piece;
        const double expected = brute.completion(
            pieces_of(next), fixture, Pose{s.piece(o.task.piece).cell, o.task.direction});
        EXPECT_EQ(o.dead_end, std::isinf(expected));
        if (!std::isinf(expected)) {
          EXPECT_NEAR(o.cost_to_go, expected, 1e-7 * (1 + expected));
        }
        if (k > 0) {
          const TaskOption& before = menu[k - 1];
          EXPECT_TRUE(before.dead_end <= o.dead_end);
          if (!o.dead_end) {
            EXPECT_LE(before.total(), o.total() + 1e-12);
          }
        }
      }
      if (a.advisor.completable(done)) {
        EXPECT_NEAR(a.advisor.cost_to_go(done), menu.front().total(), 1e-12);
      } else {
        EXPECT_TRUE(std::isinf(a.advisor.cost_to_go(done)));
      }
      done.push_back(
          menu[std::uniform_int_distribution<std::size_t>(0, menu.size() - 1)(random)].task);
    }
    EXPECT_EQ(a.advisor.complete(done), a.advisor.completable(done));
  }
}

TEST(Advisor, MenusEqualBruteForceOnSmallStructures) {
  for (const Structure& s : {generate::hexagon(1), generate::parallelogram(3, 3)}) {
    for (const CostWeights& w : objectives()) {
      SCOPED_TRACE(s.name() + " / " + w.expression);
      check_menus(s, w, 6);
    }
  }
}

TEST(Advisor, FollowingTheOptimumGivesTheOptimalPlan) {
  for (const Structure& s : {generate::hexagon(1), generate::triangle(3)}) {
    const CostEvaluator costs(s, default_facility());
    for (const CostWeights& w : objectives()) {
      SCOPED_TRACE(s.name() + " / " + w.expression);
      Advised a(s, costs, w);
      const std::vector<PlannedTask> plan = a.advisor.optimal_completion({});
      ASSERT_FALSE(plan.empty());
      EXPECT_FALSE(find_violation(s, plan).has_value());
      double total = 0.0;
      for (const CostVector& v : task_cost_breakdown(s, costs, plan))
        total += w.combine(v);
      const double expected = a.advisor.cost_to_go({});
      EXPECT_NEAR(total, expected, 1e-7 * (1 + expected));
      PlanOptions options;
      options.method = PlanMethod::DynamicProgramming;
      options.weights = w;
      const PlanResult dp = plan_assembly(a.rules, a.backward, costs, options);
      EXPECT_NEAR(dp.objective, expected, 1e-7 * (1 + expected));
      // Part-way: the completion of any prefix of the optimum is optimal from there.
      const std::vector<PlannedTask> prefix(plan.begin(), plan.begin() + 3);
      const std::vector<PlannedTask> rest = a.advisor.optimal_completion(prefix);
      EXPECT_EQ(rest.size(), plan.size() - 3);
    }
  }
}

TEST(Advisor, ReferenceOneRingRotation) {
  // docs/model.md section 9: the 1-ring hexagon's minimum rotation is 240 degrees.
  const Structure s = generate::hexagon(1);
  const CostEvaluator costs(s, default_facility());
  Advised a(s, costs, single_term_weights(CostTerm::Rotation));
  EXPECT_NEAR(a.advisor.cost_to_go({}), 240.0, 1e-9);
}

TEST(Advisor, ALoneTetrahedronIsMarkedADeadEnd) {
  const Structure s = generate::hexagon(1);
  const CostEvaluator costs(s, default_facility());
  Advised a(s, costs, single_term_weights(CostTerm::Rotation));
  int tetrahedra = 0;
  for (const TaskOption& o : a.advisor.options({})) {
    if (o.task.role != TaskRole::Tetrahedron) continue;
    ++tetrahedra;
    EXPECT_TRUE(o.dead_end);
    EXPECT_TRUE(std::isinf(o.cost_to_go));
    EXPECT_FALSE(a.advisor.completable({o.task}));
    EXPECT_TRUE(a.advisor.optimal_completion({o.task}).empty());
  }
  EXPECT_GT(tetrahedra, 0);
}

TEST(Advisor, RejectsSequencesTheRulesForbid) {
  const Structure s = generate::hexagon(1);
  const CostEvaluator costs(s, default_facility());
  Advised a(s, costs, single_term_weights(CostTerm::Rotation));
  const std::vector<PlannedTask> plan = a.advisor.optimal_completion({});
  // The same piece twice.
  std::vector<PlannedTask> twice = {plan[0], plan[1], plan[1]};
  const auto v = a.advisor.find_violation(twice);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->step, 3);
  EXPECT_THROW(a.advisor.options(twice), std::invalid_argument);
  // A direction the rules do not allow: a pentahedron's approach is fixed.
  for (std::size_t k = 0; k < plan.size(); ++k) {
    if (plan[k].role == TaskRole::Tetrahedron) continue;
    std::vector<PlannedTask> turned(plan.begin(),
                                    plan.begin() + static_cast<std::ptrdiff_t>(k) + 1);
    turned.back().direction = Hour::from_index((plan[k].direction.index() + 1) % 6);
    const auto w = a.advisor.find_violation(turned);
    ASSERT_TRUE(w.has_value());
    EXPECT_EQ(w->step, static_cast<int>(k) + 1);
    break;
  }
  EXPECT_FALSE(a.advisor.find_violation(plan).has_value());
  EXPECT_TRUE(a.advisor.complete(plan));
  EXPECT_TRUE(a.advisor.options(plan).empty());
  EXPECT_EQ(a.advisor.cost_to_go(plan), 0.0);
}

// Past one state word the advisor searches each value (a completion by installations alone)
// instead of reading a table; on trusses where both run, the menus agree option by option, along
// random walks, under every objective (stability too: each search's fixture is the first piece).
TEST(Advisor, SearchedValuesEqualTheTable) {
  for (const Structure& s : {generate::hexagon(1), generate::parallelogram(3, 3)}) {
    const CostEvaluator costs(s, default_facility());
    for (const CostWeights& w : objectives()) {
      SCOPED_TRACE(s.name() + " / " + w.expression);
      Advised table(s, costs, w);
      TaskAdvisor<1> searched(table.rules, costs, w);
      // The optimal completion is one search, not a search per menu: its plan is optimal.
      const std::vector<PlannedTask> plan = searched.optimal_completion({});
      ASSERT_FALSE(plan.empty());
      EXPECT_FALSE(find_violation(s, plan).has_value());
      double total = 0.0;
      for (const CostVector& v : task_cost_breakdown(s, costs, plan))
        total += w.combine(v);
      const double optimum = table.advisor.cost_to_go({});
      EXPECT_NEAR(total, optimum, 1e-7 * (1 + optimum));
      const std::vector<PlannedTask> prefix(plan.begin(), plan.begin() + 2);
      EXPECT_EQ(searched.optimal_completion(prefix).size(), plan.size() - 2);
      std::mt19937 random(11);
      for (int walk = 0; walk < 3; ++walk) {
        std::vector<PlannedTask> done;
        while (true) {
          const std::vector<TaskOption> expected = table.advisor.options(done);
          const std::vector<TaskOption> got = searched.options(done);
          ASSERT_EQ(got.size(), expected.size()) << "after " << done.size() << " tasks";
          if (expected.empty()) break;
          std::map<std::pair<PieceId, int>, const TaskOption*> by_task;
          for (const TaskOption& o : got)
            by_task[{o.task.piece, o.task.direction.index()}] = &o;
          for (const TaskOption& o : expected) {
            const TaskOption* g = by_task[{o.task.piece, o.task.direction.index()}];
            ASSERT_NE(g, nullptr);
            EXPECT_EQ(g->dead_end, o.dead_end);
            EXPECT_NEAR(g->immediate, o.immediate, 1e-9 * (1 + o.immediate));
            if (std::isfinite(o.cost_to_go)) {
              EXPECT_NEAR(g->cost_to_go, o.cost_to_go, 1e-7 * (1 + o.cost_to_go))
                  << "after " << done.size() << " tasks";
            } else {
              EXPECT_FALSE(std::isfinite(g->cost_to_go));
            }
          }
          // Mostly the best option, sometimes any: the walk meets dead ends too.
          const std::size_t pick = random() % 3 == 0 ? random() % expected.size() : std::size_t{0};
          if (expected[pick].dead_end) break;
          done.push_back(expected[pick].task);
        }
      }
    }
  }
}

TEST(Advisor, ABudgetStopsTheTableWithItsStatus) {
  const Structure s = generate::hexagon(2);
  const CostEvaluator costs(s, default_facility());
  const CostWeights w = single_term_weights(CostTerm::Stability);
  Advised a(s, costs, w);
  std::atomic<bool> stop{true};
  Budget budget;
  budget.interrupt = &stop;
  try {
    a.advisor.options({}, budget);
    FAIL() << "no stop";
  } catch (const AdvisorStopped& e) {
    EXPECT_EQ(e.status(), RunStatus::Interrupted);
  }
}

// A searched value whose time ran out is the best completion found and a proven bound: against
// the table's exact values on trusses where both run, bound <= exact <= best along walks, with
// the time already spent (each search then stops at its first poll), and the bounds of the
// state (cost_to_go_bounds) the least over its options.
TEST(Advisor, AValueUnprovenInOneAnswerIsSearchedAgainInALaterOne) {
  // The NASA truss's first menu under translation, first with no time (every search stopped),
  // then come back to with time enough: the values kept from the first answer are searched
  // again, and proven, rather than shown as they were.
  const Structure s = generate::hexagon(2);
  const CostEvaluator costs(s, default_facility());
  const CostWeights w = single_term_weights(CostTerm::Translation);
  Advised table(s, costs, w);
  TaskAdvisor<1> searched(table.rules, costs, w);
  Budget spent;
  spent.deadline = std::chrono::steady_clock::now();
  std::size_t unproven = 0;
  for (const TaskOption& o : searched.options({}, spent))
    unproven += o.proven() ? 0 : 1;
  EXPECT_GT(unproven, 0u);
  Budget later;
  later.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  std::map<std::pair<PieceId, int>, double> exact;
  for (const TaskOption& o : table.advisor.options({}))
    exact[{o.task.piece, o.task.direction.index()}] = o.cost_to_go;
  for (const TaskOption& o : searched.options({}, later)) {
    const double value = exact[{o.task.piece, o.task.direction.index()}];
    EXPECT_TRUE(o.proven());
    EXPECT_EQ(o.dead_end, !(value < std::numeric_limits<double>::infinity()));
    if (!o.dead_end) EXPECT_NEAR(o.cost_to_go, value, 1e-7);
  }
}

TEST(Advisor, SearchesOutOfTimeGiveTheirBestCompletionAndAProvenBound) {
  for (const Structure& s : {generate::hexagon(1), generate::hexagon(2)}) {
    const CostEvaluator costs(s, default_facility());
    for (const CostWeights& w :
         {single_term_weights(CostTerm::Translation), single_term_weights(CostTerm::Time),
          single_term_weights(CostTerm::Energy)}) {
      SCOPED_TRACE(s.name() + " / " + w.expression);
      Advised table(s, costs, w);
      TaskAdvisor<1> searched(table.rules, costs, w);
      Budget spent;
      spent.deadline = std::chrono::steady_clock::now();
      std::size_t unproven = 0;
      std::vector<PlannedTask> done;
      while (!table.advisor.complete(done) && done.size() < 6) {
        const std::vector<TaskOption> exact = table.advisor.options(done);
        const std::vector<TaskOption> bounded = searched.options(done, spent);
        ASSERT_EQ(bounded.size(), exact.size());
        std::map<std::pair<PieceId, int>, const TaskOption*> by_task;
        for (const TaskOption& o : exact)
          by_task[{o.task.piece, o.task.direction.index()}] = &o;
        double least_best = std::numeric_limits<double>::infinity();
        double least_bound = least_best;
        for (const TaskOption& o : bounded) {
          const TaskOption* e = by_task[{o.task.piece, o.task.direction.index()}];
          ASSERT_NE(e, nullptr);
          EXPECT_EQ(o.dead_end, e->dead_end);
          if (e->dead_end) continue;
          const double tolerance = 1e-7 * (1 + e->cost_to_go);
          EXPECT_LE(o.cost_to_go_bound, e->cost_to_go + tolerance) << "after " << done.size();
          EXPECT_GE(o.cost_to_go, e->cost_to_go - tolerance) << "after " << done.size();
          if (o.proven()) {
            EXPECT_NEAR(o.cost_to_go, e->cost_to_go, tolerance);
          }
          unproven += o.proven() ? 0 : 1;
          least_best = std::min(least_best, o.total());
          least_bound = std::min(least_bound, o.total_bound());
        }
        const CostToGoBounds state = searched.cost_to_go_bounds(done, spent);
        EXPECT_EQ(state.best, least_best);
        EXPECT_EQ(state.bound, least_bound);
        done.push_back(exact.front().task);
      }
      if (s.name() == "hexagon-2") {
        EXPECT_GT(unproven, 0u) << "no search was stopped";
      }
      // A completion out of time is a whole plan, marked unproven where it is.
      const AdvisedCompletion c = searched.best_completion(done, spent);
      EXPECT_FALSE(find_violation(s,
                                  [&] {
                                    std::vector<PlannedTask> all = done;
                                    all.insert(all.end(), c.tasks.begin(), c.tasks.end());
                                    return all;
                                  }())
                       .has_value());
      if (!c.proven) {
        EXPECT_THROW(searched.optimal_completion(done, spent), AdvisorStopped);
      }
    }
  }
}

// Past one word a menu's searches stop at its budget's time with what they have: the 3-ring's
// first menu (one search per orbit of its first tasks, each of which alone takes seconds under
// translation to prove) comes within a 1-second budget, every live option with a completion and
// a proven bound below it. (Before, the first search the time stopped ended the menu.)
TEST(Advisor, TheSearchesOfAMenuShareItsTime) {
  const Structure s = generate::hexagon(3);
  const CostEvaluator costs(s, default_facility());
  const CostWeights w = single_term_weights(CostTerm::Translation);
  const RuleTables<4> rules(s);
  TaskAdvisor<4> advisor(rules, costs, w);
  // The menu's searches are a phase of one unit each for the progress bar.
  struct Recorder final : ProgressObserver {
    std::vector<std::string> phases;
    std::uint64_t total = 0;
    std::vector<std::uint64_t> done;
    int ended = 0;
    void begin(std::string_view phase, std::uint64_t n) override {
      phases.emplace_back(phase);
      total = n;
    }
    void advance(std::uint64_t d) override { done.push_back(d); }
    void end() override { ++ended; }
  } recorder;
  advisor.set_progress(&recorder);
  Budget budget;
  const auto started = std::chrono::steady_clock::now();
  budget.deadline = started + std::chrono::seconds(1);
  const std::vector<TaskOption> menu = advisor.options({}, budget);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_LT(seconds, 6.0);
  ASSERT_FALSE(menu.empty());
  std::size_t live = 0;
  for (const TaskOption& o : menu) {
    if (o.dead_end) continue;
    ++live;
    EXPECT_LE(o.cost_to_go_bound, o.cost_to_go);
    EXPECT_TRUE(std::isfinite(o.cost_to_go));
  }
  EXPECT_GT(live, 0u);
  EXPECT_FALSE(menu.front().proven());  // its translation optimum takes some 14 s to prove
  EXPECT_EQ(recorder.phases, std::vector<std::string>{"cost-to-go"});
  EXPECT_GT(recorder.total, 1u);
  ASSERT_EQ(recorder.done.size(), recorder.total);  // one search per orbit of first tasks
  for (std::size_t k = 0; k < recorder.done.size(); ++k)
    EXPECT_EQ(recorder.done[k], k + 1);
  EXPECT_EQ(recorder.ended, 1);
  // A second look at the same menu is the values kept: no search, no phase.
  (void)advisor.options({}, budget);
  EXPECT_EQ(recorder.phases.size(), 1u);
}

}  // namespace
}  // namespace trussplan
