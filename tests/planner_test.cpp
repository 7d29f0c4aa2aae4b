#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <thread>

#include "budget_poll.hpp"    // search/src: when the engines poll their budgets
#include "node_symmetry.hpp"  // search/src: the symmetries A* folds by
#include "trussplan/core/structure.hpp"
#include "trussplan/costs/cost_model.hpp"
#include "trussplan/search/completion_oracle.hpp"
#include "trussplan/search/planner.hpp"
#include "trussplan/search/reference_rules.hpp"
#include "trussplan/search/state_symmetry.hpp"

namespace trussplan {
namespace {

/// Branch and bound over every (piece, direction) sequence, with costs from AssemblyReplay and
/// CostEvaluator directly: no rule tables, no alive graph, no cost tables of the engines.
class BruteForceOptimum {
 public:
  BruteForceOptimum(const Structure& s, const CostEvaluator& costs, const CostWeights& weights)
      : s_(s), costs_(costs), weights_(weights), replay_(s) {}

  double run(PieceId first = kNone) {
    best_ = std::numeric_limits<double>::infinity();
    first_ = first;
    explore(-1, Pose{}, 0.0);
    return best_;
  }

 private:
  void explore(PieceId fixture, Pose last, double cost) {
    if (cost >= best_ - 1e-12) return;
    if (replay_.complete()) {
      best_ = cost;
      return;
    }
    const bool empty = replay_.empty();
    const std::vector<StrutId> present = replay_.present_struts();
    const double inertia = costs_.structure_inertia(present);
    for (PieceId p = 0; p < static_cast<PieceId>(s_.pieces().size()); ++p) {
      if (empty && first_ != kNone && p != first_) continue;
      const AssemblyReplay::Verdict v = replay_.check(p);
      if (!v.feasible()) continue;
      const int added = static_cast<int>(replay_.struts_added_by(p).size());
      replay_.install(p);
      const PieceId next_fixture = empty ? p : fixture;
      double deflection = 0.0;
      if (!empty && weights_.uses(CostTerm::Stability)) {
        const auto key = std::make_pair(next_fixture, replay_.key());
        auto it = deflection_.find(key);
        if (it == deflection_.end()) {
          it = deflection_
                   .emplace(key,
                            costs_.stability(replay_.present_struts(), s_.piece(next_fixture).nodes)
                                .cost())
                   .first;
        }
        deflection = it->second;
      }
      for (Hour d : v.directions) {
        const Pose to{s_.piece(p).cell, d};
        if (!costs_.reachable(to)) continue;
        const double step =
            empty ? 0.0 : weights_.combine(costs_.task_costs(last, to, added, inertia, deflection));
        explore(next_fixture, to, cost + step);
      }
      replay_.remove(p);
    }
  }

  const Structure& s_;
  const CostEvaluator& costs_;
  const CostWeights& weights_;
  AssemblyReplay replay_;
  std::map<std::pair<PieceId, std::string>, double> deflection_;
  double best_ = 0.0;
  PieceId first_ = kNone;
};

/// `fold`: A* files one node per orbit of the symmetries that keep the cost (node_symmetry.hpp).
PlanResult plan(const Structure& s, const CostEvaluator& costs, const CostWeights& weights,
                PlanMethod method, std::optional<PieceId> first = std::nullopt,
                const Budget& budget = {}, bool fold = true) {
  return dispatch_word_count(StateLayout(s).word_count(), [&](auto w) {
    constexpr int W = decltype(w)::value;
    const RuleTables<W> rules(s);
    const LayeredStates<W> backward = enumerate_backward(rules, EnumerationOptions{});
    PlanOptions options;
    options.method = method;
    options.weights = weights;
    options.first_piece = first;
    options.budget = budget;
    options.fold_symmetries = fold;
    return plan_assembly(rules, backward, costs, options);
  });
}

/// Recomputes a plan's objective from its tasks alone.
double replayed_objective(const Structure& s, const CostEvaluator& costs,
                          const CostWeights& weights, const PlanResult& r) {
  double total = 0.0;
  for (const CostVector& v : task_cost_breakdown(s, costs, r.tasks))
    total += weights.combine(v);
  return total;
}

void expect_valid(const Structure& s, const CostEvaluator& costs, const CostWeights& weights,
                  const PlanResult& r) {
  const auto violation = find_violation(s, r.tasks);
  EXPECT_FALSE(violation.has_value()) << (violation ? violation->problem : "");
  EXPECT_NEAR(replayed_objective(s, costs, weights, r), r.objective, 1e-6 * (1 + r.objective));
}

// The worked numbers of docs/model.md section 9 (the table names this test).
TEST(Planner, OneRingReferenceRotationAndTranslation) {
  const Structure s = generate::hexagon(1);
  const CostEvaluator costs(s, default_facility());
  for (PlanMethod m : {PlanMethod::DynamicProgramming, PlanMethod::AStar}) {
    const PlanResult rot = plan(s, costs, single_term_weights(CostTerm::Rotation), m);
    EXPECT_EQ(rot.status, PlanStatus::Optimal);
    EXPECT_NEAR(rot.objective, 240.0, 1e-9);
    const PlanResult tr = plan(s, costs, single_term_weights(CostTerm::Translation), m);
    EXPECT_NEAR(tr.objective, 4.0 / std::sqrt(3.0), 1e-6);
    EXPECT_NEAR(tr.objective, 2.309401, 1e-6);
    expect_valid(s, costs, single_term_weights(CostTerm::Rotation), rot);
    expect_valid(s, costs, single_term_weights(CostTerm::Translation), tr);
  }
}

// The worked numbers of docs/model.md section 9 (the table names this test).
TEST(Planner, RhombusReferenceRotationAndTranslation) {
  const Structure s = generate::parallelogram(3, 3);
  const CostEvaluator costs(s, default_facility());
  for (PlanMethod m : {PlanMethod::DynamicProgramming, PlanMethod::AStar}) {
    EXPECT_NEAR(plan(s, costs, single_term_weights(CostTerm::Rotation), m).objective, 180.0, 1e-9);
    EXPECT_NEAR(plan(s, costs, single_term_weights(CostTerm::Translation), m).objective, 3.433938,
                1e-6);
  }
}

std::vector<CostWeights> all_objectives() {
  std::vector<CostWeights> out;
  for (CostTerm t : kAllCostTerms)
    out.push_back(single_term_weights(t));
  out.push_back(parse_cost_expression("1*rotation+0.5*time+2*translation"));
  out.push_back(parse_cost_expression("energy+1000*stability"));
  return out;
}

TEST(Planner, DynamicProgrammingAndAStarEqualBruteForceOnSmallStructures) {
  for (const Structure& s : {generate::hexagon(1), generate::parallelogram(3, 3),
                             generate::triangle(3), generate::hexagon(1, LargeFace::Bottom)}) {
    const CostEvaluator costs(s, default_facility());
    for (const CostWeights& w : all_objectives()) {
      SCOPED_TRACE(s.name() + " / " + w.expression);
      BruteForceOptimum brute(s, costs, w);
      const double expected = brute.run();
      const PlanResult dp = plan(s, costs, w, PlanMethod::DynamicProgramming);
      const PlanResult astar = plan(s, costs, w, PlanMethod::AStar);
      EXPECT_EQ(dp.status, PlanStatus::Optimal);
      EXPECT_EQ(astar.status, PlanStatus::Optimal);
      EXPECT_NEAR(dp.objective, expected, 1e-7 * (1 + expected));
      EXPECT_NEAR(astar.objective, expected, 1e-7 * (1 + expected));
      expect_valid(s, costs, w, dp);
      expect_valid(s, costs, w, astar);
    }
  }
}

TEST(Planner, FirstPieceRestrictionAgreesWithBruteForce) {
  const Structure s = generate::parallelogram(3, 3);
  const CostEvaluator costs(s, default_facility());
  const CostWeights w = parse_cost_expression("rotation+10*translation");
  for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
    SCOPED_TRACE(piece_label(s.piece(p)));
    BruteForceOptimum brute(s, costs, w);
    const double expected = brute.run(p);
    const PlanResult astar = plan(s, costs, w, PlanMethod::AStar, p);
    const PlanResult dp = plan(s, costs, w, PlanMethod::DynamicProgramming, p);
    if (std::isinf(expected)) {
      EXPECT_EQ(astar.status, PlanStatus::Infeasible);
      EXPECT_EQ(dp.status, PlanStatus::Infeasible);
      continue;
    }
    EXPECT_NEAR(astar.objective, expected, 1e-7 * (1 + expected));
    EXPECT_NEAR(dp.objective, expected, 1e-7 * (1 + expected));
    EXPECT_EQ(astar.tasks.front().piece, p);
  }
}

/// Each term's total over a plan's tasks.
CostVector total_costs(const Structure& s, const CostEvaluator& costs,
                       const std::vector<PlannedTask>& tasks) {
  CostVector total{};
  for (const CostVector& v : task_cost_breakdown(s, costs, tasks)) {
    for (std::size_t k = 0; k < total.size(); ++k)
      total[k] += v[k];
  }
  return total;
}

/// The 1-ring hexagon with its turntable axis off the centroid: no symmetry keeps the motions.
Structure hexagon_turning_off_centre() {
  const Structure s = generate::hexagon(1);
  StructureOptions options;
  options.name = "1-ring, turntable off centre";
  options.turntable_origin = std::array<double, 2>{0.7, 0.3};
  return Structure::build(std::vector<Node>(s.nodes().begin(), s.nodes().end()), options);
}

// With stability the first piece is the fixture, and the engines plan one first piece per orbit
// of the symmetries that keep the cost (first_piece_orbits.hpp): the optimum must still be the
// least over every first piece, each planned on its own, and brute force's.
TEST(StabilityOrbits, TheFreeOptimumIsTheLeastFirstPieceOptimum) {
  for (const Structure& s :
       {generate::hexagon(1), generate::parallelogram(3, 3), hexagon_turning_off_centre()}) {
    const CostEvaluator costs(s, default_facility());
    for (const char* expression : {"stability", "stability+0.0001*rotation",
                                   "stability+0.001*translation", "1000*stability+energy"}) {
      const CostWeights w = parse_cost_expression(expression);
      SCOPED_TRACE(s.name() + " / " + w.expression);
      double least = std::numeric_limits<double>::infinity();
      for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
        const PlanResult r = plan(s, costs, w, PlanMethod::DynamicProgramming, p);
        if (r.status == PlanStatus::Optimal) least = std::min(least, r.objective);
      }
      for (PlanMethod m : {PlanMethod::DynamicProgramming, PlanMethod::AStar}) {
        const PlanResult free = plan(s, costs, w, m);
        ASSERT_EQ(free.status, PlanStatus::Optimal) << to_string(m);
        EXPECT_NEAR(free.objective, least, 1e-9 * least) << to_string(m);
        expect_valid(s, costs, w, free);
      }
      EXPECT_NEAR(BruteForceOptimum(s, costs, w).run(), least, 1e-9 * least);
    }
  }
}

TEST(StabilityOrbits, AMappedPlanPassesTheCheckerWithTheSameStabilityTotal) {
  for (const Structure& s : {generate::hexagon(1), generate::hexagon(2)}) {
    const CostEvaluator costs(s, default_facility());
    const CostWeights w = parse_cost_expression("stability+0.0001*rotation+0.001*translation");
    const RuleTables<1> rules(s);
    // The 2-ring from the NASA plans' usual first piece (one DP), the 1-ring from any.
    std::optional<PieceId> start;
    if (s.units().size() > 20) start = s.piece_of(s.unit_at(Cell{1, 1}), Hour::from_clock(12));
    const PlanResult r = plan(s, costs, w, PlanMethod::DynamicProgramming, start);
    ASSERT_EQ(r.status, PlanStatus::Optimal);
    const PieceId first = r.tasks.front().piece;
    const CostVector totals = total_costs(s, costs, r.tasks);
    int mapped_plans = 0;
    for (Symmetry& map : vertical_symmetries(s)) {
      const StateSymmetry<1> g(rules, std::move(map));
      SCOPED_TRACE(s.name() + ": rotation " + std::to_string(g.map().rotation_sixths) +
                   (g.map().reflects ? ", reflected" : ""));
      PlanResult image = r;
      image.tasks = g.image(r.tasks);
      EXPECT_EQ(image.tasks.front().piece, g.map().piece_image[static_cast<std::size_t>(first)]);
      expect_valid(s, costs, w, image);
      const CostVector mapped = total_costs(s, costs, image.tasks);
      for (CostTerm t : kAllCostTerms) {
        EXPECT_NEAR(mapped[index_of(t)], totals[index_of(t)], 1e-9 * totals[index_of(t)])
            << to_string(t);
      }
      ++mapped_plans;
    }
    EXPECT_EQ(mapped_plans, 6);
  }
}

// A* folds its nodes by the truss's symmetries that keep the cost, one node per orbit
// (search/src/node_symmetry.hpp): the same optimum as the unfolded search and DP, a plan that
// replays in the real frame, and far fewer expansions where the group is large.
TEST(SymmetricAStar, EveryHexagonSymmetryKeepsEveryMotionTerm) {
  for (int rings : {1, 2, 3}) {
    const Structure s = generate::hexagon(rings);
    const CostEvaluator costs(s, default_facility());
    dispatch_word_count(StateLayout(s).word_count(), [&](auto w) {
      constexpr int W = decltype(w)::value;
      const RuleTables<W> rules(s);
      for (CostTerm t :
           {CostTerm::Rotation, CostTerm::Translation, CostTerm::Time, CostTerm::Energy}) {
        const detail::TaskCostModel<W> model(rules, costs, single_term_weights(t));
        // Translation once kept only the reflection on the 3-ring: two poses at one lab point
        // were 0 apart in one frame and 1e-16 in another, beyond a purely relative tolerance.
        EXPECT_EQ(detail::cost_keeping_symmetries(rules, {&model}).size(), 6u)
            << rings << "-ring, " << to_string(t);
      }
    });
  }
  const Structure off = hexagon_turning_off_centre();
  const CostEvaluator costs(off, default_facility());
  const RuleTables<1> rules(off);
  const detail::TaskCostModel<1> model(rules, costs, single_term_weights(CostTerm::Translation));
  EXPECT_EQ(detail::cost_keeping_symmetries(rules, {&model}).size(), 1u);
}

/// Whether `g` keeps every weighted motion term between task poses, by comparing every pair of
/// steps through the evaluator's own functions: what TaskCostModel::keeps_motion decides from
/// the turns and the lab points alone.
template <int W>
bool keeps_every_step(const RuleTables<W>& rules, const CostEvaluator& costs, const CostWeights& w,
                      const Symmetry& g) {
  if (w.uses(CostTerm::Energy) && !g.fixes_turntable_axis) return false;
  const Structure& s = rules.structure();
  std::vector<Pose> poses;
  std::vector<Pose> images;
  for (const TaskRule<W>& r : rules.rules()) {
    const Unit& unit = s.unit(r.unit);
    for (int d = 0; d < r.direction_count; ++d) {
      const Hour h = r.directions[static_cast<std::size_t>(d)];
      poses.push_back({unit.cell, h});
      images.push_back(
          {s.unit(static_cast<UnitId>(g.unit_image[static_cast<std::size_t>(r.unit)])).cell,
           g.image(h)});
    }
  }
  const auto step = [&](const Pose& a, const Pose& b) {
    CostVector v{};
    v[index_of(CostTerm::Rotation)] = costs.rotation(a, b);
    v[index_of(CostTerm::Translation)] = costs.translation(a, b);
    v[index_of(CostTerm::Time)] = costs.motion_time(a, b);
    v[index_of(CostTerm::Energy)] = costs.motion_energy(a, b, 0.0) + costs.motion_energy(a, b, 1.0);
    return v;
  };
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (costs.reachable(poses[i]) != costs.reachable(images[i])) return false;
    for (std::size_t j = 0; j < poses.size(); ++j) {
      const CostVector a = step(poses[i], poses[j]);
      const CostVector b = step(images[i], images[j]);
      for (const CostTerm t :
           {CostTerm::Rotation, CostTerm::Translation, CostTerm::Time, CostTerm::Energy}) {
        const double x = a[index_of(t)];
        const double y = b[index_of(t)];
        if (w.uses(t) && x != y && !(std::abs(x - y) <= 1e-9 * (std::abs(x) + 1.0))) return false;
      }
    }
  }
  return true;
}

TEST(SymmetricAStar, TheLabPointCheckKeepsExactlyTheSymmetriesThatKeepEveryStep) {
  // A limit of 100 degrees leaves some headings out of reach; one of 170 reaches all six, but a
  // turn between two of them no longer takes the short way round, which a reflection may change.
  Facility limited = default_facility();
  limited.turntable_travel_limit_degrees = 100.0;
  Facility wide = default_facility();
  wide.turntable_travel_limit_degrees = 170.0;
  int kept = 0;
  int lost = 0;
  for (const Structure& s : {generate::hexagon(1), generate::hexagon(2), generate::hexagon(3),
                             generate::parallelogram(3, 3), generate::parallelogram(2, 6),
                             hexagon_turning_off_centre()}) {
    for (const Facility& f : {default_facility(), limited, wide}) {
      const CostEvaluator costs(s, f);
      dispatch_word_count(StateLayout(s).word_count(), [&](auto words) {
        constexpr int W = decltype(words)::value;
        const RuleTables<W> rules(s);
        for (const char* expression :
             {"rotation", "translation", "time", "energy", "translation+0.01*rotation"}) {
          const CostWeights w = parse_cost_expression(expression);
          const detail::TaskCostModel<W> model(rules, costs, w);
          for (const Symmetry& g : vertical_symmetries(s)) {
            const bool expected = keeps_every_step(rules, costs, w, g);
            EXPECT_EQ(model.keeps_motion(g), expected)
                << s.name() << ", " << expression
                << (f.turntable_travel_limit_degrees ? ", travel limit" : "");
            ++(expected ? kept : lost);
          }
        }
      });
    }
  }
  // Both answers occur: the off-centre axis and the travel limit break symmetries.
  EXPECT_GT(kept, 0);
  EXPECT_GT(lost, 0);
}

TEST(SymmetricAStar, FoldedAndUnfoldedSearchesProveTheSameOptimum) {
  std::uint64_t folded_expansions = 0;
  std::uint64_t unfolded_expansions = 0;
  for (const Structure& s :
       {generate::hexagon(1), generate::hexagon(2), generate::parallelogram(3, 3),
        generate::triangle(3), generate::hexagon(1, LargeFace::Bottom),
        hexagon_turning_off_centre()}) {
    const CostEvaluator costs(s, default_facility());
    for (const char* expression :
         {"rotation", "translation", "time", "energy", "1*rotation+0.5*time+2*translation"}) {
      const CostWeights w = parse_cost_expression(expression);
      SCOPED_TRACE(s.name() + " / " + w.expression);
      // A* under time and energy expands nearly every node of the 2-ring: DP checks those.
      const bool large = s.units().size() > 20;
      if (large && (w.uses(CostTerm::Time) || w.uses(CostTerm::Energy))) continue;
      const PlanResult folded = plan(s, costs, w, PlanMethod::AStar);
      const PlanResult unfolded = plan(s, costs, w, PlanMethod::AStar, std::nullopt, {}, false);
      const PlanResult dp = plan(s, costs, w, PlanMethod::DynamicProgramming);
      ASSERT_EQ(folded.status, PlanStatus::Optimal);
      ASSERT_EQ(unfolded.status, PlanStatus::Optimal);
      EXPECT_NEAR(folded.objective, dp.objective, 1e-7 * (1 + dp.objective));
      EXPECT_NEAR(unfolded.objective, dp.objective, 1e-7 * (1 + dp.objective));
      expect_valid(s, costs, w, folded);
      folded_expansions += folded.stats.states_expanded;
      unfolded_expansions += unfolded.stats.states_expanded;
    }
  }
  // Most orbits of the hexagons' six symmetries have six nodes.
  EXPECT_LT(3 * folded_expansions, unfolded_expansions);
}

TEST(SymmetricAStar, AFoldedSearchKeepsTheFirstPieceAskedFor) {
  const Structure s = generate::hexagon(1);
  const CostEvaluator costs(s, default_facility());
  for (CostTerm t : {CostTerm::Translation, CostTerm::Time}) {
    const CostWeights w = single_term_weights(t);
    for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
      SCOPED_TRACE(piece_label(s.piece(p)) + " / " + w.expression);
      const PlanResult dp = plan(s, costs, w, PlanMethod::DynamicProgramming, p);
      const PlanResult folded = plan(s, costs, w, PlanMethod::AStar, p);
      ASSERT_EQ(folded.status, dp.status);
      if (dp.status != PlanStatus::Optimal) continue;
      EXPECT_NEAR(folded.objective, dp.objective, 1e-7 * (1 + dp.objective));
      EXPECT_EQ(folded.tasks.front().piece, p);
      expect_valid(s, costs, w, folded);
    }
  }
}

TEST(Planner, UnassemblableStructureIsProvenInfeasible) {
  const Structure s = generate::parallelogram(2, 4);
  const CostEvaluator costs(s, default_facility());
  for (PlanMethod m : {PlanMethod::DynamicProgramming, PlanMethod::AStar}) {
    EXPECT_EQ(plan(s, costs, single_term_weights(CostTerm::Rotation), m).status,
              PlanStatus::Infeasible);
  }
  EXPECT_EQ(plan(s, costs, single_term_weights(CostTerm::Rotation), PlanMethod::Greedy).status,
            PlanStatus::DeadEnd);
}

TEST(Planner, GreedyIsValidAndNeverBeatsTheOptimum) {
  for (const Structure& s :
       {generate::hexagon(1), generate::parallelogram(3, 3), generate::hexagon(2)}) {
    const CostEvaluator costs(s, default_facility());
    for (CostTerm t : {CostTerm::Rotation, CostTerm::Translation}) {
      const CostWeights w = single_term_weights(t);
      const PlanResult greedy = plan(s, costs, w, PlanMethod::Greedy);
      const PlanResult best = plan(s, costs, w, PlanMethod::AStar);
      ASSERT_EQ(best.status, PlanStatus::Optimal);
      if (greedy.status == PlanStatus::Feasible) {
        expect_valid(s, costs, w, greedy);
        EXPECT_GE(greedy.objective, best.objective - 1e-9);
      } else {
        EXPECT_EQ(greedy.status, PlanStatus::DeadEnd);
        EXPECT_TRUE(find_violation(s, greedy.tasks).has_value());
      }
    }
  }
}

TEST(Planner, AStarEqualsDynamicProgrammingOnTheNasaTruss) {
  const Structure s = generate::hexagon(2);
  const CostEvaluator costs(s, default_facility());
  // Time and energy: A* bounds are weak there (it expands nearly every node), so they are
  // cross-checked on the small structures above and against brute force instead.
  for (CostTerm t : {CostTerm::Rotation, CostTerm::Translation}) {
    const CostWeights w = single_term_weights(t);
    const PlanResult dp = plan(s, costs, w, PlanMethod::DynamicProgramming);
    const PlanResult astar = plan(s, costs, w, PlanMethod::AStar);
    EXPECT_EQ(dp.status, PlanStatus::Optimal);
    EXPECT_NEAR(astar.objective, dp.objective, 1e-7 * (1 + dp.objective)) << to_string(t);
    expect_valid(s, costs, w, dp);
    expect_valid(s, costs, w, astar);
  }
}

/// A* on the lazy oracle in W-word states, whatever the truss's own width.
template <int W>
PlanResult plan_in_width(const Structure& s, const CostEvaluator& costs,
                         const CostWeights& weights) {
  const RuleTables<W> rules(s);
  CompletionOracle<W> oracle(rules);
  PlanOptions options;
  options.method = PlanMethod::AStar;
  options.weights = weights;
  return plan_assembly(rules, oracle, costs, options);
}

TEST(Planner, EveryCompiledWidthPlansTheSameOptimaAsTheNarrowest) {
  // The wide widths serve trusses of thousands of struts, too slow for a test; here the NASA
  // truss's one-word states run padded with zero words in each width compiled.
  const Structure s = generate::hexagon(2);
  const CostEvaluator costs(s, default_facility());
  for (CostTerm t : {CostTerm::Rotation, CostTerm::Translation}) {
    const CostWeights weights = single_term_weights(t);
    const PlanResult narrow = plan_in_width<1>(s, costs, weights);
    ASSERT_EQ(narrow.status, PlanStatus::Optimal) << to_string(t);
    std::vector<std::pair<int, PlanResult>> wide;
#define TRUSSPLAN_PLAN_IN_WIDTH(W) wide.emplace_back(W, plan_in_width<W>(s, costs, weights));
    TRUSSPLAN_FOR_EACH_WORD_COUNT(TRUSSPLAN_PLAN_IN_WIDTH)
#undef TRUSSPLAN_PLAN_IN_WIDTH
    EXPECT_EQ(wide.back().first, kMaxStateWords);
    for (const auto& [words, r] : wide) {
      SCOPED_TRACE(std::string(to_string(t)) + " in " + std::to_string(words) + " words");
      EXPECT_EQ(r.status, PlanStatus::Optimal);
      EXPECT_EQ(r.objective, narrow.objective);
      expect_valid(s, costs, weights, r);
    }
  }
}

/// A stopped engine reports what it has: A* and DP a feasible plan (the upper bound) and a proven
/// lower bound around the optimum, greedy the best complete run so far (none when it stopped at
/// once).
void expect_stopped_cleanly(const Structure& s, const CostEvaluator& costs, const CostWeights& w,
                            const Budget& budget, RunStatus expected) {
  const PlanResult optimum = plan(s, costs, w, PlanMethod::DynamicProgramming);
  ASSERT_EQ(optimum.status, PlanStatus::Optimal);
  for (PlanMethod m : {PlanMethod::DynamicProgramming, PlanMethod::AStar, PlanMethod::Greedy}) {
    SCOPED_TRACE(std::string(to_string(m)) + " / " + w.expression);
    const PlanResult r = plan(s, costs, w, m, std::nullopt, budget);
    EXPECT_EQ(r.status, PlanStatus::Incomplete);
    EXPECT_EQ(r.run_status, expected);
    if (m == PlanMethod::Greedy) {
      EXPECT_TRUE(r.tasks.empty());
      EXPECT_TRUE(std::isinf(r.objective));
      continue;
    }
    ASSERT_FALSE(r.tasks.empty());
    expect_valid(s, costs, w, r);
    EXPECT_EQ(r.upper_bound, r.objective);
    EXPECT_GE(r.objective, optimum.objective - 1e-9);
    EXPECT_LE(r.lower_bound, optimum.objective + 1e-9);
    EXPECT_GE(r.lower_bound, 0.0);
  }
}

TEST(PlannerBudget, AnInterruptStopsEveryEngineWithWhatItHas) {
  // Large enough that A* is stopped at its first poll of the budget, after 64 expansions.
  const Structure s = generate::parallelogram(4, 4);
  const CostEvaluator costs(s, default_facility());
  const std::atomic<bool> interrupted{true};
  Budget budget;
  budget.interrupt = &interrupted;
  for (const char* cost : {"rotation", "translation", "energy", "1*rotation+0.5*time"}) {
    expect_stopped_cleanly(s, costs, parse_cost_expression(cost), budget, RunStatus::Interrupted);
  }
}

TEST(PlannerBudget, TheMemoryBudgetStopsEveryEngine) {
  const Structure s = generate::parallelogram(4, 4);
  const CostEvaluator costs(s, default_facility());
  Budget budget;
  budget.max_memory_bytes = 1;
  expect_stopped_cleanly(s, costs, parse_cost_expression("translation"), budget,
                         RunStatus::OutOfMemory);
}

TEST(PlannerBudget, APassedDeadlineStopsEveryEngineWithStability) {
  // The stability term: one DP per first piece, each analysis a linear solve.
  const Structure s = generate::parallelogram(3, 3);
  const CostEvaluator costs(s, default_facility());
  Budget budget;
  budget.deadline = std::chrono::steady_clock::now();
  expect_stopped_cleanly(s, costs, parse_cost_expression("stability+rotation"), budget,
                         RunStatus::OutOfTime);
}

// An A* expansion on the 18-ring bounds some 50 nodes (40 ms): polling every 64 expansions
// overran a deadline by 2.4 s. The schedule polls after each slow unit of work and every
// kPollInterval fast ones; the first unit is always done, so that A* has its root's bound.
TEST(PlannerBudget, PollsAfterEverySlowUnitOfWorkAndEvery64FastOnes) {
  detail::PollSchedule poll;
  EXPECT_FALSE(poll.due(1));
  ASSERT_TRUE(poll.due(2));
  std::uint64_t done = 2;
  for (int k = 0; k < 3; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    poll.polled(done);
    EXPECT_TRUE(poll.due(++done)) << k;  // slow units: the next poll is after the next unit
  }
  // Fast units: the interval grows to kPollInterval and stays there.
  for (int k = 0; k < 40; ++k) {
    while (!poll.due(done))
      ++done;
    poll.polled(done);
  }
  const std::uint64_t polled_at = done;
  while (!poll.due(done))
    ++done;
  EXPECT_EQ(done - polled_at, detail::kPollInterval);
}

// Issue 18: ids are 32 bits, and a search that would need more stops as out of memory, with what
// it has, before an id wraps. The budget's id limit stands in for 2^31 - 1 and 2^32 - 1 (it is
// what those guards compare with), set below the ids the run needs.
TEST(PlannerBudget, AStarAndDynamicProgrammingStopAsOutOfMemoryBeforeTheirIdsRunOut) {
  const Structure s = generate::parallelogram(4, 4);
  const CostEvaluator costs(s, default_facility());
  const CostWeights w = single_term_weights(CostTerm::Rotation);
  // Unfolded (every node of each orbit), so that A* generates enough nodes to stop part way.
  const PlanResult astar = plan(s, costs, w, PlanMethod::AStar, std::nullopt, {}, false);
  const PlanResult dp = plan(s, costs, w, PlanMethod::DynamicProgramming);
  ASSERT_EQ(astar.status, PlanStatus::Optimal);
  // A* expands some nodes before it stops: the limit leaves room for several expansions.
  Budget budget;
  budget.max_ids = astar.stats.states_generated / 2;
  ASSERT_GT(budget.max_ids, 4000u);
  const PlanResult stopped_astar =
      plan(s, costs, w, PlanMethod::AStar, std::nullopt, budget, false);
  // The alive graph's registry: DP needs an id per alive state.
  budget.max_ids = dp.stats.alive_states / 2;
  const PlanResult stopped_dp =
      plan(s, costs, w, PlanMethod::DynamicProgramming, std::nullopt, budget);
  for (const PlanResult* r : {&stopped_astar, &stopped_dp}) {
    SCOPED_TRACE(r->method);
    EXPECT_EQ(r->run_status, RunStatus::OutOfMemory);
    EXPECT_EQ(r->status, PlanStatus::Incomplete);
    ASSERT_FALSE(r->tasks.empty());
    expect_valid(s, costs, w, *r);
    EXPECT_GE(r->upper_bound, astar.objective - 1e-9);
    EXPECT_LE(r->lower_bound, astar.objective + 1e-9);
  }
  EXPECT_GT(stopped_astar.stats.states_expanded, 0u);
  EXPECT_LE(stopped_astar.stats.states_generated, astar.stats.states_generated / 2);
}

// A stopped A* reports the greatest f it popped: each was the least of the open list when
// popped, so at most the optimum, and with an inconsistent bound (the translation bound is not
// consistent) a later least f can be smaller. So the reported bound never falls as the search
// is let run longer, and never passes the optimum.
TEST(PlannerBudget, AStarsStoppedBoundNeverFallsAsItRunsLonger) {
  const Structure s = generate::hexagon(2);
  const CostEvaluator costs(s, default_facility());
  const CostWeights w = single_term_weights(CostTerm::Translation);
  // Unfolded: the ids below are where the unfolded search once reported a falling bound.
  const PlanResult full = plan(s, costs, w, PlanMethod::AStar, std::nullopt, {}, false);
  ASSERT_EQ(full.status, PlanStatus::Optimal);
  double before = 0.0;
  // Stops every 97 ids around where the least open f of the old report fell (at 12,961 ids it
  // was below the bound reported at 12,864).
  ASSERT_GT(full.stats.states_generated, 15000u);
  for (std::size_t ids = 11000; ids < 15000; ids += 97) {
    Budget budget;
    budget.max_ids = ids;
    const PlanResult r = plan(s, costs, w, PlanMethod::AStar, std::nullopt, budget, false);
    ASSERT_EQ(r.status, PlanStatus::Incomplete) << ids;
    EXPECT_GE(r.lower_bound, before - 1e-12) << ids << " ids";
    EXPECT_LE(r.lower_bound, full.objective + 1e-9) << ids << " ids";
    before = r.lower_bound;
  }
  EXPECT_GT(before, 0.0);
}

TEST(PlanChecker, RejectsCorruptedPlans) {
  const Structure s = generate::parallelogram(3, 3);
  const CostEvaluator costs(s, default_facility());
  const PlanResult r = plan(s, costs, single_term_weights(CostTerm::Rotation), PlanMethod::AStar);
  ASSERT_FALSE(find_violation(s, r.tasks).has_value());

  auto missing = r.tasks;
  missing.erase(missing.begin() + 4);
  const auto v1 = find_violation(s, missing);
  ASSERT_TRUE(v1.has_value());

  // Swapping the first two pieces: the second needs the first to attach to.
  auto swapped = r.tasks;
  std::swap(swapped[1], swapped[2]);
  bool any_rejected = find_violation(s, swapped).has_value();
  for (std::size_t k = 1; k + 1 < r.tasks.size() && !any_rejected; ++k) {
    auto other = r.tasks;
    std::swap(other[k], other[k + 1]);
    any_rejected = find_violation(s, other).has_value();
  }
  EXPECT_TRUE(any_rejected);

  // A direction the clearance rule forbids for some tetrahedron late in the plan.
  bool clearance_caught = false;
  for (std::size_t k = r.tasks.size() - 1; k > 0 && !clearance_caught; --k) {
    if (!s.piece(r.tasks[k].piece).is_tetrahedron()) continue;
    for (Hour d : kAllHours) {
      auto bad = r.tasks;
      bad[k].direction = d;
      const auto v = find_violation(s, bad);
      if (v && v->problem.find("clearance") != std::string::npos) {
        EXPECT_EQ(v->step, static_cast<int>(k) + 1);
        clearance_caught = true;
        break;
      }
    }
  }
  EXPECT_TRUE(clearance_caught);
}

// A plan's report analyses its steps' stability on several threads (task_cost_breakdown, from
// 128 tasks): each step's value must be the one-by-one analysis of what stands after it.
TEST(PlanCosts, TheReportsParallelStabilityAnalysesEqualTheOneByOneAnalyses) {
  const Structure s = generate::hexagon(4);
  const CostEvaluator costs(s, default_facility());
  const PlanResult optimal = dispatch_word_count(StateLayout(s).word_count(), [&](auto w) {
    constexpr int W = decltype(w)::value;
    const RuleTables<W> rules(s);
    CompletionOracle<W> oracle(rules);
    PlanOptions options;
    options.weights = single_term_weights(CostTerm::Rotation);
    return plan_assembly(rules, oracle, costs, options);
  });
  ASSERT_EQ(optimal.status, PlanStatus::Optimal);
  const std::vector<PlannedTask>& tasks = optimal.tasks;
  ASSERT_GE(tasks.size(), 128u);
  if (std::thread::hardware_concurrency() >= 2) {
    EXPECT_GE(report_threads(tasks.size()), 2u);
  }
  std::uint64_t analyses = 0;
  const std::vector<CostVector> breakdown = task_cost_breakdown(s, costs, tasks, {}, &analyses);
  EXPECT_EQ(analyses, tasks.size() - 1);  // every step but the first pays
  AssemblyReplay replay(s);
  const std::vector<NodeId>& fixed = s.piece(tasks.front().piece).nodes;
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    replay.install(tasks[k].piece);
    const double expected = k == 0 ? 0.0 : costs.stability(replay.present_struts(), fixed).cost();
    EXPECT_EQ(breakdown[k][index_of(CostTerm::Stability)], expected) << "step " << k + 1;
  }
}

}  // namespace
}  // namespace trussplan
