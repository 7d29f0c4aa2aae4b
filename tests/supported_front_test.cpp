// The supported points of a front (dichotomic search over weighted sums) against the corners of
// the lower convex hull of the exact front, taken by a monotone chain that shares no code with
// the engine: first on point sets solved by brute force (ties broken against the search, stops
// and infeasibility injected), then with A* on the lazy oracle at two state words against the
// exact bi-objective DP on the full backward set.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "test_files.hpp"
#include "trussplan/core/structure.hpp"
#include "trussplan/costs/cost_model.hpp"
#include "trussplan/io/truss_file.hpp"
#include "trussplan/search/completion_oracle.hpp"
#include "trussplan/search/pareto.hpp"
#include "trussplan/search/planner.hpp"
#include "trussplan/search/reference_rules.hpp"
#include "trussplan/search/supported_front.hpp"

namespace trussplan {
namespace {

using Pair = std::pair<double, double>;

bool close(double x, double y) {
  return std::abs(x - y) <= 1e-7 * std::max(1.0, std::abs(y));
}

/// The corners of the lower-left convex hull of a front (non-dominated points by increasing
/// first): a point on or above the segment joining its neighbours on the hull is no corner.
std::vector<Pair> hull_corners(const std::vector<Pair>& front) {
  std::vector<Pair> hull;
  for (const Pair& p : front) {
    while (hull.size() >= 2) {
      const Pair& a = hull[hull.size() - 2];
      const Pair& b = hull.back();
      // b is a corner only if it lies strictly below the segment from a to p.
      const double cross =
          (b.first - a.first) * (p.second - a.second) - (b.second - a.second) * (p.first - a.first);
      const double scale =
          std::max({1.0, std::abs(p.first - a.first) * std::abs(a.second - p.second)});
      if (cross <= 1e-9 * scale) {
        hull.pop_back();
      } else {
        break;
      }
    }
    hull.push_back(p);
  }
  return hull;
}

/// Every corner found, proven Pareto-optimal, and every cut holds for every point of the front.
void expect_corners(const SupportedFront& r, const std::vector<Pair>& front) {
  const std::vector<Pair> corners = hull_corners(front);
  ASSERT_EQ(r.run_status, RunStatus::Complete);
  ASSERT_EQ(r.points.size(), corners.size());
  for (std::size_t k = 0; k < corners.size(); ++k) {
    EXPECT_TRUE(close(r.points[k].first, corners[k].first))
        << k << ": " << r.points[k].first << " against " << corners[k].first;
    EXPECT_TRUE(close(r.points[k].second, corners[k].second))
        << k << ": " << r.points[k].second << " against " << corners[k].second;
    EXPECT_TRUE(r.points[k].pareto_optimal) << k;
  }
  // The two ends and, unless one dominates the other, their two refinements; then a solve that
  // finds each corner that none of those four gave, and one that proves each edge.
  const int k = static_cast<int>(corners.size());
  EXPECT_GE(r.solves, k >= 2 ? 2 * k - 1 : 2);
  EXPECT_LE(r.solves, k >= 2 ? 2 * k + 5 : 4);
  for (const FrontCut& c : r.cuts) {
    for (const Pair& p : front) {
      const double v = c.weight_first * p.first + c.weight_second * p.second;
      EXPECT_GE(v, c.bound - 1e-7 * std::max(1.0, std::abs(c.bound)));
    }
  }
}

/// The one task that stands for point k of a PointSet.
PlannedTask plan_of(std::size_t k) {
  PlannedTask t;
  t.piece = static_cast<PieceId>(k);
  return t;
}

/// A "truss" whose plans are given points: plan k is one task of piece k. Its solver is brute
/// force; of equal weighted sums it returns the point dearest in the second objective, then in
/// the first, so that an end's plan is dominated where it can be.
class PointSet {
 public:
  explicit PointSet(std::vector<Pair> points) : points_(std::move(points)) {}

  PlanResult solve(const CostWeights& w) const {
    const double a = w.weights[index_of(CostTerm::Rotation)];
    const double b = w.weights[index_of(CostTerm::Translation)];
    std::size_t best = 0;
    for (std::size_t k = 1; k < points_.size(); ++k) {
      const double vk = a * points_[k].first + b * points_[k].second;
      const double vb = a * points_[best].first + b * points_[best].second;
      if (vk < vb - 1e-12 ||
          (std::abs(vk - vb) <= 1e-12 && points_[k].second > points_[best].second))
        best = k;
    }
    PlanResult r;
    r.status = PlanStatus::Optimal;
    r.tasks.push_back(plan_of(best));
    r.objective = r.lower_bound = r.upper_bound =
        a * points_[best].first + b * points_[best].second;
    return r;
  }

  Pair objectives(const std::vector<PlannedTask>& tasks) const {
    return points_[static_cast<std::size_t>(tasks.front().piece)];
  }

  /// The non-dominated points by increasing first objective.
  std::vector<Pair> front() const {
    std::vector<Pair> out;
    for (const Pair& p : points_) {
      bool dominated = false;
      for (const Pair& q : points_) {
        dominated = dominated || (q.first <= p.first && q.second <= p.second && q != p);
      }
      if (!dominated && std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
    }
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  std::vector<Pair> points_;
};

SupportedFrontOptions rotation_translation() {
  SupportedFrontOptions options;
  options.first = single_term_weights(CostTerm::Rotation);
  options.second = single_term_weights(CostTerm::Translation);
  return options;
}

SupportedFront run_on(const PointSet& set, const SupportedFrontOptions& options) {
  return supported_front([&](const CostWeights& w, const Budget&) { return set.solve(w); },
                         [&](const std::vector<PlannedTask>& t) { return set.objectives(t); },
                         options);
}

TEST(SupportedFront, FindsTheCornersOfTheHullOfRandomPointSets) {
  std::mt19937 random(7);
  for (int trial = 0; trial < 200; ++trial) {
    // Integer points: ties on either objective, collinear points and duplicates all occur.
    std::uniform_int_distribution<int> coordinate(0, 12);
    std::vector<Pair> points(1 + trial % 40);
    for (Pair& p : points)
      p = {60.0 * coordinate(random), 0.5 * coordinate(random)};
    const PointSet set(points);
    SCOPED_TRACE(trial);
    expect_corners(run_on(set, rotation_translation()), set.front());
  }
}

TEST(SupportedFront, OnePlanCheapestInBothIsTheWholeFront) {
  const PointSet set({{120, 4}, {60, 3}, {60, 5}, {180, 3}, {60, 3.5}});
  const SupportedFront r = run_on(set, rotation_translation());
  ASSERT_EQ(r.points.size(), 1u);
  EXPECT_EQ(r.points[0].first, 60);
  EXPECT_EQ(r.points[0].second, 3);
  EXPECT_TRUE(r.points[0].pareto_optimal);
  EXPECT_EQ(r.solves, 2);
}

TEST(SupportedFront, AStoppedSolveLeavesItsPlanUnprovenItsCutAndTheSegmentOpen) {
  // The corners are (0, 10), (2, 4), (10, 0). The ends and their refinements are solved; the
  // solve below the segment between the ends, whose weights are both far from 0, stops with the
  // plan (3, 5) and the bound 4.
  const PointSet set({{0, 10}, {2, 4}, {10, 0}, {3, 5}});
  const SupportedFront r = supported_front(
      [&](const CostWeights& w, const Budget&) {
        if (std::min(w.weights[index_of(CostTerm::Rotation)],
                     w.weights[index_of(CostTerm::Translation)]) < 0.1) {
          return set.solve(w);
        }
        PlanResult stopped;
        stopped.status = PlanStatus::Feasible;
        stopped.run_status = RunStatus::OutOfTime;
        stopped.tasks.push_back(plan_of(3));
        stopped.lower_bound = 4.0;
        stopped.objective = stopped.upper_bound = 100.0;
        return stopped;
      },
      [&](const std::vector<PlannedTask>& t) { return set.objectives(t); }, rotation_translation());
  EXPECT_EQ(r.run_status, RunStatus::OutOfTime);
  EXPECT_EQ(r.solves, 5);
  ASSERT_EQ(r.points.size(), 3u);
  EXPECT_EQ(r.points[1].first, 3);
  EXPECT_FALSE(r.points[1].pareto_optimal);  // a stopped solve's plan
  // The refinements weigh both objectives, so their plans, the ends, are Pareto-optimal.
  EXPECT_TRUE(r.points[0].pareto_optimal);
  EXPECT_TRUE(r.points[2].pareto_optimal);
  ASSERT_EQ(r.cuts.size(), 5u);
  EXPECT_FALSE(r.cuts[4].tight);
  EXPECT_EQ(r.cuts[4].bound, 4.0);
  EXPECT_TRUE(r.cuts[2].tight);
}

TEST(SupportedFront, AnEndsPlanDearInTheOtherObjectiveIsReplacedByItsRefinement) {
  // Least rotation 60 has plans of translation 9, 5 and 3; the solve of rotation alone keeps
  // the dearest (PointSet breaks ties so). The third solve, the end's refinement, finds the
  // cheapest, (60, 3), Pareto-optimal; every solve after it stops. (Below the segment between
  // the ends the least weighted sum is (100, 1.2): without the refinement, the third solve would
  // have found that point and (60, 3) not at all.)
  const PointSet set({{60, 9}, {60, 5}, {60, 3}, {240, 1}, {100, 1.2}});
  int calls = 0;
  const SupportedFront r = supported_front(
      [&](const CostWeights& w, const Budget&) {
        if (++calls <= 3) return set.solve(w);
        PlanResult stopped;
        stopped.status = PlanStatus::Incomplete;
        stopped.run_status = RunStatus::OutOfTime;
        return stopped;
      },
      [&](const std::vector<PlannedTask>& t) { return set.objectives(t); }, rotation_translation());
  EXPECT_EQ(r.run_status, RunStatus::OutOfTime);
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_EQ(r.points[0].first, 60);
  EXPECT_EQ(r.points[0].second, 3);
  EXPECT_TRUE(r.points[0].pareto_optimal);
  EXPECT_EQ(r.points[1].first, 240);
  EXPECT_FALSE(r.points[1].pareto_optimal);  // no edge beside it was proven
}

TEST(SupportedFront, AnInterruptEndsTheSearchAndNoPlanMeansInfeasible) {
  const SupportedFront interrupted = supported_front(
      [&](const CostWeights&, const Budget&) {
        PlanResult r;
        r.status = PlanStatus::Incomplete;
        r.run_status = RunStatus::Interrupted;
        return r;
      },
      [&](const std::vector<PlannedTask>&) {
        return Pair{0, 0};
      },
      rotation_translation());
  EXPECT_EQ(interrupted.run_status, RunStatus::Interrupted);
  EXPECT_EQ(interrupted.solves, 1);
  EXPECT_TRUE(interrupted.points.empty());

  const SupportedFront infeasible =
      supported_front([&](const CostWeights&, const Budget&) { return PlanResult{}; },
                      [&](const std::vector<PlannedTask>&) {
                        return Pair{0, 0};
                      },
                      rotation_translation());
  EXPECT_TRUE(infeasible.infeasible);
  EXPECT_EQ(infeasible.run_status, RunStatus::Complete);
  EXPECT_EQ(infeasible.solves, 1);
}

TEST(SupportedFront, WeightedSumsReadBackAsTheirWeights) {
  const CostWeights w = weighted_sum(0.1, single_term_weights(CostTerm::Rotation), 1.0 / 3.0,
                                     single_term_weights(CostTerm::Time));
  const CostWeights parsed = parse_cost_expression(w.expression);
  EXPECT_EQ(parsed.weights, w.weights) << w.expression;
  EXPECT_EQ(w.weights[index_of(CostTerm::Rotation)], 0.1);
  EXPECT_EQ(w.weights[index_of(CostTerm::Time)], 1.0 / 3.0);
  EXPECT_EQ(weighted_sum(1.0, single_term_weights(CostTerm::Energy), 0.0,
                         single_term_weights(CostTerm::Time))
                .expression,
            "1*energy");
}

/// A* on the lazy oracle at two state words (the path past one word) against the corners of the
/// exact front of the bi-objective DP at one.
void expect_engines_agree(const Structure& s, CostTerm a, CostTerm b) {
  SCOPED_TRACE(s.name() + ": " + to_string(a) + ", " + to_string(b));
  const CostEvaluator costs(s, default_facility());
  ASSERT_EQ(StateLayout(s).word_count(), 1);
  const RuleTables<1> one_word(s);
  const LayeredStates<1> backward = enumerate_backward(one_word, EnumerationOptions{});
  ParetoOptions exact;
  exact.first_term = a;
  exact.second_term = b;
  const ParetoResult dp = pareto_front(one_word, backward, costs, exact);
  ASSERT_EQ(dp.run_status, RunStatus::Complete);
  ASSERT_TRUE(dp.feasible);
  std::vector<Pair> front;
  for (const ParetoPoint& p : dp.points)
    front.emplace_back(p.first, p.second);

  const RuleTables<2> rules(s);
  CompletionOracle<2> oracle(rules);  // lazy: no backward set
  SupportedFrontOptions options;
  options.first = single_term_weights(a);
  options.second = single_term_weights(b);
  const SupportedFront r = supported_front(
      [&](const CostWeights& w, const Budget& budget) {
        PlanOptions plan;
        plan.method = PlanMethod::AStar;
        plan.weights = w;
        plan.budget = budget;
        return plan_assembly(rules, oracle, costs, plan);
      },
      [&](const std::vector<PlannedTask>& tasks) {
        EXPECT_EQ(find_violation(s, tasks), std::nullopt);
        CostVector totals{};
        for (const CostVector& c : task_cost_breakdown(s, costs, tasks)) {
          for (std::size_t t = 0; t < totals.size(); ++t)
            totals[t] += c[t];
        }
        return Pair{totals[index_of(a)], totals[index_of(b)]};
      },
      options);
  expect_corners(r, front);
}

Structure data_file(const char* name) {
  return io::read_truss_file(test::kDataDir / name);
}

TEST(SupportedFront, AStarPastOneWordGivesTheCornersOfTheExactFrontOnTheShippedTrusses) {
  const CostTerm terms[] = {CostTerm::Rotation, CostTerm::Translation, CostTerm::Time,
                            CostTerm::Energy};
  for (const char* name : {"hexagon-1.json", "rhombus-3x3.json"}) {
    const Structure s = data_file(name);
    for (CostTerm a : terms) {
      for (CostTerm b : terms) {
        if (a != b) expect_engines_agree(s, a, b);
      }
    }
  }
  const Structure nasa = data_file("nasa-102.json");
  expect_engines_agree(nasa, CostTerm::Rotation, CostTerm::Translation);
  expect_engines_agree(nasa, CostTerm::Translation, CostTerm::Time);
}

TEST(SupportedFront, AStarPastOneWordGivesTheCornersOfTheExactFrontOnGeneratedShapes) {
  expect_engines_agree(generate::parallelogram(2, 3), CostTerm::Rotation, CostTerm::Translation);
  expect_engines_agree(generate::triangle(3), CostTerm::Rotation, CostTerm::Time);
  expect_engines_agree(generate::trimmed_hexagon(1, 1), CostTerm::Rotation, CostTerm::Energy);
  expect_engines_agree(generate::random_hexagon_subset(2, 12, 1), CostTerm::Translation,
                       CostTerm::Energy);
}

}  // namespace
}  // namespace trussplan
