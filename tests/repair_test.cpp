// Disassembly, repair and resumption: the engine against a brute force over every removal and
// installation sequence, and the checker on the plans it produces.
#include <gtest/gtest.h>

#include <iostream>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <tuple>

#include "restructure_oracle.hpp"
#include "trussplan/core/structure.hpp"
#include "trussplan/costs/cost_model.hpp"
#include "trussplan/search/reference_rules.hpp"
#include "trussplan/search/repair.hpp"

namespace trussplan {
namespace {

using oracle::BruteForceRestructure;

/// The engine on one structure, with the backward enumeration it needs.
template <int W>
struct Engine {
  explicit Engine(const Structure& s, const CostEvaluator& costs, const CostWeights& weights)
      : rules(s),
        backward(enumerate_backward(rules, EnumerationOptions{})),
        planner(rules, backward, costs, weights) {}
  RuleTables<W> rules;
  LayeredStates<W> backward;
  RestructurePlanner<W> planner;
};
using SmallEngine = Engine<1>;

/// The plan is valid under its scenario and its costs, recomputed, give its objective.
void expect_valid(const Structure& s, const CostEvaluator& costs, const CostWeights& w,
                  const PlanResult& r) {
  const auto violation = find_violation(s, r.tasks, r.scenario);
  EXPECT_FALSE(violation.has_value())
      << (violation ? "step " + std::to_string(violation->step) + ": " + violation->problem : "");
  if (violation) {
    for (const PlannedTask& t : r.tasks)
      std::cerr << to_string(t.action) << " " << piece_label(s.piece(t.piece)) << " "
                << to_string(t.role) << " from " << to_string(t.direction) << "\n";
  }
  double total = w.combine(replacement_costs(costs, r.scenario));
  for (const CostVector& v : task_cost_breakdown(s, costs, r.tasks, r.scenario))
    total += w.combine(v);
  EXPECT_NEAR(total, r.objective, 1e-7 * (1 + r.objective));
}

std::vector<Structure> small_structures() {
  return {generate::hexagon(1), generate::parallelogram(3, 3), generate::triangle(3)};
}

std::vector<CostWeights> objectives() {
  return {single_term_weights(CostTerm::Rotation),
          single_term_weights(CostTerm::Translation),
          single_term_weights(CostTerm::Time),
          single_term_weights(CostTerm::Energy),
          single_term_weights(CostTerm::Stability),
          parse_cost_expression("1*rotation+0.5*time+2*translation")};
}

TEST(Restructure, DisassemblyEqualsBruteForceForEveryFixture) {
  for (const Structure& s : small_structures()) {
    const CostEvaluator costs(s, default_facility());
    for (const CostWeights& w : objectives()) {
      SmallEngine e(s, costs, w);
      BruteForceRestructure brute(s, costs, w);
      int feasible = 0;
      for (PieceId f = 0; f < static_cast<PieceId>(s.pieces().size()); ++f) {
        if (!e.planner.can_start_assembly(f)) continue;
        SCOPED_TRACE(s.name() + " / " + w.expression + " / fixture " + piece_label(s.piece(f)));
        const double expected =
            brute.run(BruteForceRestructure::Job::Disassemble, s.complete_piece_list(), f);
        const PlanResult r = e.planner.disassemble(f, Budget{});
        ASSERT_EQ(r.status, PlanStatus::Optimal);
        EXPECT_NEAR(r.objective, expected, 1e-7 * (1 + expected));
        EXPECT_EQ(r.tasks.back().piece, f);
        EXPECT_EQ(static_cast<int>(r.tasks.size()), s.task_count());
        expect_valid(s, costs, w, r);
        ++feasible;
      }
      EXPECT_GT(feasible, 0);
    }
  }
}

TEST(Restructure, TheDefaultFixtureIsTheNearestPieceThatCanStartAnAssembly) {
  // default_fixture asks the pieces nearest first and stops at the nearest that can start; here
  // every piece is asked, in id order, and the first of the nearest kept.
  for (const Structure& s : small_structures()) {
    SCOPED_TRACE(s.name());
    const CostEvaluator costs(s, default_facility());
    SmallEngine e(s, costs, single_term_weights(CostTerm::Rotation));
    const auto [ox, oy] = s.turntable_origin();
    PieceId nearest = kNone;
    double nearest_distance = std::numeric_limits<double>::infinity();
    int startable = 0;
    for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
      if (!e.planner.can_start_assembly(p)) continue;
      ++startable;
      const Cell c = s.piece(p).cell;
      const double d = std::hypot(s.geometry().x_of(c) - ox, s.geometry().y_of(c) - oy);
      if (d < nearest_distance - 1e-9) {
        nearest_distance = d;
        nearest = p;
      }
    }
    EXPECT_LT(startable, static_cast<int>(s.pieces().size()));  // some piece cannot start
    EXPECT_EQ(e.planner.default_fixture(), nearest);
  }
}

TEST(Restructure, RepairOfEveryStrutEqualsBruteForce) {
  for (const Structure& s : small_structures()) {
    const CostEvaluator costs(s, default_facility());
    for (const CostWeights& w : {single_term_weights(CostTerm::Rotation),
                                 parse_cost_expression("translation+0.01*time+100*stability")}) {
      SmallEngine e(s, costs, w);
      BruteForceRestructure brute(s, costs, w);
      const PieceId fixture = e.planner.default_fixture();
      ASSERT_NE(fixture, kNone);
      for (StrutId strut = 0; strut < static_cast<StrutId>(s.struts().size()); ++strut) {
        SCOPED_TRACE(s.name() + " / " + w.expression + " / strut " + std::to_string(strut));
        const double expected =
            brute.run(BruteForceRestructure::Job::Repair, s.complete_piece_list(), fixture, strut);
        const PlanResult r = e.planner.repair(strut, fixture, Budget{});
        ASSERT_EQ(r.status, PlanStatus::Optimal);
        EXPECT_NEAR(r.objective, expected, 1e-7 * (1 + expected));
        expect_valid(s, costs, w, r);
        const int removed = PlanScenario::removals_before_install(r.tasks);
        EXPECT_GE(removed, 1);
        EXPECT_EQ(static_cast<int>(r.tasks.size()), 2 * removed);
        // A strut of the fixture: everything comes off.
        const auto& held = s.piece(fixture).struts;
        if (std::find(held.begin(), held.end(), strut) != held.end()) {
          EXPECT_EQ(removed, s.task_count());
        }

        const double teardown_expected = brute.run(BruteForceRestructure::Job::Teardown,
                                                   s.complete_piece_list(), fixture, strut);
        const PlanResult teardown = e.planner.teardown_and_rebuild(strut, fixture, Budget{});
        ASSERT_EQ(teardown.status, PlanStatus::Optimal);
        EXPECT_NEAR(teardown.objective, teardown_expected, 1e-7 * (1 + teardown_expected));
        EXPECT_LE(r.objective, teardown.objective + 1e-9);
        expect_valid(s, costs, w, teardown);
      }
    }
  }
}

/// Every state, reachable or not (a hand-built structure need not be): each unit empty or
/// installed, an octahedron empty, one of six halves or full; as pieces in an installable order.
std::vector<std::vector<PieceId>> every_state(const Structure& s) {
  std::vector<std::vector<PieceId>> out{{}};
  for (std::size_t u = 0; u < s.units().size(); ++u) {
    const Unit& unit = s.units()[u];
    std::vector<std::vector<PieceId>> options{{}};
    if (unit.kind != UnitKind::Octahedron) {
      options.push_back({s.piece_of(static_cast<UnitId>(u), unit.apex)});
    } else {
      for (int k = 0; k < 6; ++k)
        options.push_back({s.piece_of(static_cast<UnitId>(u), Hour::from_index(k))});
      options.push_back({s.piece_of(static_cast<UnitId>(u), Hour::from_index(0)),
                         s.piece_of(static_cast<UnitId>(u), Hour::from_index(3))});
    }
    std::vector<std::vector<PieceId>> next;
    for (const auto& state : out) {
      for (const auto& option : options) {
        next.push_back(state);
        next.back().insert(next.back().end(), option.begin(), option.end());
      }
    }
    out = std::move(next);
  }
  return out;
}

TEST(Restructure, ResumptionEscapesDeadEndsAtLeastCost) {
  int escaped = 0;
  for (const Structure& s : {generate::hexagon(1), generate::parallelogram(3, 3)}) {
    const CostEvaluator costs(s, default_facility());
    const CostWeights w = parse_cost_expression("rotation+20*translation+0.1*time");
    SmallEngine e(s, costs, w);
    BruteForceRestructure brute(s, costs, w);
    for (const std::vector<PieceId>& installed : every_state(s)) {
      if (installed.empty()) continue;
      // The fixture: an installed piece an assembly can start with, else the first one.
      PieceId fixture = installed.front();
      for (PieceId p : installed) {
        if (e.planner.can_start_assembly(p)) {
          fixture = p;
          break;
        }
      }
      std::string listed;
      for (PieceId p : installed)
        listed += piece_label(s.piece(p)) + " ";
      SCOPED_TRACE(s.name() + " / state " + listed + "/ fixture " + piece_label(s.piece(fixture)));
      const bool dead = !e.planner.completable(installed);
      const double expected = brute.run(BruteForceRestructure::Job::Resume, installed, fixture);
      const PlanResult r = e.planner.resume(installed, std::nullopt, fixture, Budget{});
      if (std::isinf(expected)) {
        EXPECT_TRUE(dead);
        EXPECT_EQ(r.status, PlanStatus::Infeasible);
        continue;
      }
      ASSERT_EQ(r.status, PlanStatus::Optimal);
      EXPECT_NEAR(r.objective, expected, 1e-7 * (1 + expected));
      expect_valid(s, costs, w, r);
      const int removed = PlanScenario::removals_before_install(r.tasks);
      if (dead) {
        ++escaped;
        EXPECT_GE(removed, 1) << "a dead end must lose pieces";
      } else {
        EXPECT_EQ(removed, 0) << "a completable state needs no removal";
      }
    }
  }
  EXPECT_GT(escaped, 10);
}

TEST(Restructure, ResumptionAfterAPreviousTaskPaysTheMotionFromIt) {
  const Structure s = generate::hexagon(1);
  const CostEvaluator costs(s, default_facility());
  const CostWeights w = single_term_weights(CostTerm::Rotation);
  SmallEngine e(s, costs, w);
  BruteForceRestructure brute(s, costs, w);
  // Half of an optimal assembly, resumed where it stopped.
  const PlanResult full = e.planner.resume({}, std::nullopt, kNone, Budget{});
  ASSERT_EQ(full.status, PlanStatus::Optimal);
  EXPECT_NEAR(full.objective, 240.0, 1e-9);  // docs/model.md section 9
  std::vector<PieceId> done;
  for (std::size_t k = 0; k < 3; ++k)
    done.push_back(full.tasks[k].piece);
  const PlannedTask last = full.tasks[2];
  const PlanResult rest = e.planner.resume(done, last, done.front(), Budget{});
  ASSERT_EQ(rest.status, PlanStatus::Optimal);
  const double expected = brute.run(BruteForceRestructure::Job::Resume, done, done.front(), kNone,
                                    Pose{s.piece(last.piece).cell, last.direction});
  EXPECT_NEAR(rest.objective, expected, 1e-9);
  expect_valid(s, costs, w, rest);
}

TEST(Restructure, CheckerRejectsBrokenRepairPlans) {
  const Structure s = generate::parallelogram(3, 3);
  const CostEvaluator costs(s, default_facility());
  const CostWeights w = single_term_weights(CostTerm::Translation);
  SmallEngine e(s, costs, w);
  const PieceId fixture = e.planner.default_fixture();
  StrutId strut = kNone;
  PlanResult r;
  for (StrutId k = 0; k < static_cast<StrutId>(s.struts().size()); ++k) {
    r = e.planner.repair(k, fixture, Budget{});
    if (r.status == PlanStatus::Optimal && PlanScenario::removals_before_install(r.tasks) >= 2) {
      strut = k;
      break;
    }
  }
  ASSERT_NE(strut, kNone) << "no strut whose repair takes two pieces off";
  ASSERT_FALSE(find_violation(s, r.tasks, r.scenario).has_value());

  // Replace the strut after one removal only: it is still held.
  std::vector<PlannedTask> early = r.tasks;
  early.erase(early.begin() + 1);
  early.erase(early.begin() + static_cast<std::ptrdiff_t>(early.size()) - 1);
  EXPECT_TRUE(find_violation(s, early, r.scenario).has_value());

  // The fixture taken off.
  std::vector<PlannedTask> off = r.tasks;
  PlannedTask fixture_removal{fixture, TaskRole::Tetrahedron, Hour::from_index(0),
                              TaskAction::Remove};
  off.insert(off.begin(), fixture_removal);
  const auto v = find_violation(s, off, r.scenario);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->step, 1);

  // A removal whose reinstallation the clearance rule forbids: remove in the wrong order.
  std::vector<PlannedTask> swapped = r.tasks;
  std::swap(swapped[0], swapped[1]);
  std::vector<PlannedTask> redirected = r.tasks;
  redirected[0].direction = redirected[0].direction.plus(6);
  EXPECT_TRUE(find_violation(s, swapped, r.scenario).has_value() ||
              find_violation(s, redirected, r.scenario).has_value());

  // An installation before the last removal.
  std::vector<PlannedTask> mixed = r.tasks;
  std::rotate(mixed.begin(), mixed.begin() + 1, mixed.end());
  EXPECT_TRUE(find_violation(s, mixed, r.scenario).has_value());

  // A disassembly that stops early.
  const PlanResult d = e.planner.disassemble(fixture, Budget{});
  ASSERT_EQ(d.status, PlanStatus::Optimal);
  std::vector<PlannedTask> short_of = d.tasks;
  short_of.pop_back();
  const auto ends = find_violation(s, short_of, d.scenario);
  ASSERT_TRUE(ends.has_value());
  EXPECT_EQ(ends->step, static_cast<int>(short_of.size()) + 1);
}

TEST(Restructure, NasaTrussRepairsAndDisassembles) {
  const Structure s = generate::hexagon(2);
  const CostEvaluator costs(s, default_facility());
  const CostWeights w = single_term_weights(CostTerm::Rotation);
  SmallEngine e(s, costs, w);
  const PieceId fixture = e.planner.default_fixture();
  ASSERT_NE(fixture, kNone);
  const PlanResult d = e.planner.disassemble(fixture, Budget{});
  ASSERT_EQ(d.status, PlanStatus::Optimal);
  expect_valid(s, costs, w, d);
  for (StrutId strut : {StrutId{0}, StrutId{50}, StrutId{101}}) {
    const PlanResult r = e.planner.repair(strut, fixture, Budget{});
    if (r.status == PlanStatus::Infeasible) continue;
    ASSERT_EQ(r.status, PlanStatus::Optimal);
    expect_valid(s, costs, w, r);
  }
}

// Issue 18: the restructuring search's node ids stop as out of memory before they run out, with
// a proven lower bound (it keeps no incumbent). The budget's id limit stands in for 2^31 - 1.
TEST(Restructure, RepairStopsAsOutOfMemoryBeforeItsNodeIdsRunOut) {
  const Structure s = generate::parallelogram(4, 4);
  const CostEvaluator costs(s, default_facility());
  const CostWeights w = single_term_weights(CostTerm::Rotation);
  SmallEngine e(s, costs, w);
  const PieceId fixture = e.planner.default_fixture();
  ASSERT_NE(fixture, kNone);
  // The repair that needs the most nodes among struts the fixture does not hold.
  const auto& held = s.piece(fixture).struts;
  PlanResult hardest;
  StrutId strut = kNone;
  for (StrutId k = 0; k < static_cast<StrutId>(s.struts().size()); ++k) {
    if (std::find(held.begin(), held.end(), k) != held.end()) continue;
    PlanResult r = e.planner.repair(k, fixture, Budget{});
    if (strut == kNone || r.stats.states_generated > hardest.stats.states_generated) {
      hardest = std::move(r);
      strut = k;
    }
  }
  ASSERT_EQ(hardest.status, PlanStatus::Optimal);
  Budget budget;
  budget.max_ids = hardest.stats.states_generated / 2;
  ASSERT_GT(budget.max_ids, 1000u);
  const PlanResult stopped = e.planner.repair(strut, fixture, budget);
  EXPECT_EQ(stopped.run_status, RunStatus::OutOfMemory);
  EXPECT_EQ(stopped.status, PlanStatus::Incomplete);
  EXPECT_GT(stopped.stats.states_expanded, 0u);
  EXPECT_LE(stopped.stats.states_generated, budget.max_ids);
  EXPECT_GT(stopped.lower_bound, 0.0);
  EXPECT_LE(stopped.lower_bound, hardest.objective + 1e-9);
  // The same planner, the limit lifted, still finds the optimum.
  EXPECT_NEAR(e.planner.repair(strut, fixture, Budget{}).objective, hardest.objective, 1e-9);
}

}  // namespace
}  // namespace trussplan
