// The bi-objective engine against brute force: every complete (piece, direction) sequence
// enumerated with AssemblyReplay and priced with CostEvaluator directly, its Pareto front taken
// by a quadratic dominance test that shares no code with the engine.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "test_files.hpp"
#include "trussplan/core/structure.hpp"
#include "trussplan/costs/cost_model.hpp"
#include "trussplan/io/truss_file.hpp"
#include "trussplan/search/pareto.hpp"
#include "trussplan/search/planner.hpp"
#include "trussplan/search/reference_rules.hpp"

namespace trussplan {
namespace {

using Pair = std::pair<double, double>;

bool close(double x, double y) {
  return std::abs(x - y) <= 1e-9 * std::max(1.0, std::abs(y));
}

/// Every complete sequence of (piece, direction); the totals of two terms of each, reduced to
/// the non-dominated ones by pairwise comparison (with the engine's 1e-9 tolerance for ties).
class BruteForceFront {
 public:
  BruteForceFront(const Structure& s, const CostEvaluator& costs, CostTerm a, CostTerm b)
      : s_(s), costs_(costs), a_(a), b_(b), replay_(s) {}

  std::vector<Pair> run(PieceId first = kNone) {
    first_ = first;
    totals_.clear();
    explore(kNone, Pose{}, 0.0, 0.0);
    // Quadratic filter: a total is kept when no other is at most as costly in both terms and
    // cheaper in one (beyond the tolerance); of near-equal ones the first is kept.
    std::vector<Pair> front;
    for (std::size_t x = 0; x < totals_.size(); ++x) {
      bool dominated = false;
      for (std::size_t y = 0; y < totals_.size() && !dominated; ++y) {
        if (x == y) continue;
        const Pair& p = totals_[x];
        const Pair& q = totals_[y];
        const bool no_worse = q.first <= p.first + 1e-9 * std::max(1.0, std::abs(p.first)) &&
                              q.second <= p.second + 1e-9 * std::max(1.0, std::abs(p.second));
        const bool equal = close(q.first, p.first) && close(q.second, p.second);
        dominated = no_worse && (!equal || y < x);
      }
      if (!dominated) front.push_back(totals_[x]);
    }
    std::sort(front.begin(), front.end());
    return front;
  }
  std::size_t sequences() const { return sequences_; }

 private:
  void explore(PieceId fixture, Pose last, double cost_a, double cost_b) {
    if (replay_.complete()) {
      ++sequences_;
      // Keep only totals not already matched, so the quadratic filter stays small.
      for (const Pair& t : totals_) {
        if (t.first <= cost_a + 1e-9 * std::max(1.0, cost_a) &&
            t.second <= cost_b + 1e-9 * std::max(1.0, cost_b)) {
          return;
        }
      }
      totals_.emplace_back(cost_a, cost_b);
      return;
    }
    const bool empty = replay_.empty();
    // The turntable inertia only enters energy; memoised by state (the DFS revisits states).
    double inertia = 0.0;
    if (a_ == CostTerm::Energy || b_ == CostTerm::Energy) {
      auto it = inertia_.find(replay_.key());
      if (it == inertia_.end()) {
        it = inertia_.emplace(replay_.key(), costs_.structure_inertia(replay_.present_struts()))
                 .first;
      }
      inertia = it->second;
    }
    for (PieceId p = 0; p < static_cast<PieceId>(s_.pieces().size()); ++p) {
      if (empty && first_ != kNone && p != first_) continue;
      const AssemblyReplay::Verdict v = replay_.check(p);
      if (!v.feasible()) continue;
      const int added = static_cast<int>(replay_.struts_added_by(p).size());
      replay_.install(p);
      const PieceId next_fixture = empty ? p : fixture;
      double deflection = 0.0;
      if (!empty && (a_ == CostTerm::Stability || b_ == CostTerm::Stability)) {
        const auto key = std::make_pair(next_fixture, replay_.key());
        auto it = deflection_.find(key);
        if (it == deflection_.end()) {
          const double d =
              costs_.stability(replay_.present_struts(), s_.piece(next_fixture).nodes).cost();
          it = deflection_.emplace(key, d).first;
        }
        deflection = it->second;
      }
      for (Hour d : v.directions) {
        const Pose to{s_.piece(p).cell, d};
        if (!costs_.reachable(to)) continue;
        CostVector step{};
        if (!empty) step = costs_.task_costs(last, to, added, inertia, deflection);
        explore(next_fixture, to, cost_a + step[index_of(a_)], cost_b + step[index_of(b_)]);
      }
      replay_.remove(p);
    }
  }

  const Structure& s_;
  const CostEvaluator& costs_;
  CostTerm a_;
  CostTerm b_;
  AssemblyReplay replay_;
  std::map<std::pair<PieceId, std::string>, double> deflection_;
  std::map<std::string, double> inertia_;
  std::vector<Pair> totals_;
  std::size_t sequences_ = 0;
  PieceId first_ = kNone;
};

ParetoResult engine_front(const Structure& s, const CostEvaluator& costs, CostTerm a, CostTerm b,
                          std::optional<PieceId> first = std::nullopt, bool lexicographic = false) {
  return dispatch_word_count(StateLayout(s).word_count(), [&](auto words) {
    constexpr int W = decltype(words)::value;
    const RuleTables<W> rules(s);
    EnumerationOptions enumeration;
    const LayeredStates<W> backward = enumerate_backward(rules, enumeration);
    ParetoOptions options;
    options.first_term = a;
    options.second_term = b;
    options.first_piece = first;
    options.lexicographic = lexicographic;
    return pareto_front(rules, backward, costs, options);
  });
}

/// The engine's front equals brute force's, and every point's plan replays and costs what the
/// point says, term by term, when recomputed from the plan alone.
void expect_front_matches(const Structure& s, CostTerm a, CostTerm b, PieceId first = kNone) {
  SCOPED_TRACE(s.name() + ": " + to_string(a) + " vs " + to_string(b));
  const CostEvaluator costs(s, default_facility());
  const ParetoResult engine =
      engine_front(s, costs, a, b, first == kNone ? std::nullopt : std::optional<PieceId>(first));
  ASSERT_EQ(engine.run_status, RunStatus::Complete);
  BruteForceFront brute(s, costs, a, b);
  const std::vector<Pair> expected = brute.run(first);
  ASSERT_GT(brute.sequences(), 0u);
  ASSERT_EQ(engine.points.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const ParetoPoint& p = engine.points[k];
    EXPECT_TRUE(close(p.first, expected[k].first))
        << k << ": " << p.first << " vs " << expected[k].first;
    EXPECT_TRUE(close(p.second, expected[k].second))
        << k << ": " << p.second << " vs " << expected[k].second;
    EXPECT_EQ(find_violation(s, p.tasks), std::nullopt);
    if (first != kNone) {
      EXPECT_EQ(p.tasks.front().piece, first);
    }
    CostVector totals{};
    for (const CostVector& c : task_cost_breakdown(s, costs, p.tasks)) {
      for (std::size_t t = 0; t < totals.size(); ++t)
        totals[t] += c[t];
    }
    EXPECT_TRUE(close(totals[index_of(a)], p.first));
    EXPECT_TRUE(close(totals[index_of(b)], p.second));
  }
  // The lexicographic mode finds the front's first point, and a plan that replays.
  const ParetoResult lexicographic = engine_front(
      s, costs, a, b, first == kNone ? std::nullopt : std::optional<PieceId>(first), true);
  ASSERT_EQ(lexicographic.points.size(), 1u);
  EXPECT_TRUE(close(lexicographic.points[0].first, expected.front().first));
  EXPECT_TRUE(close(lexicographic.points[0].second, expected.front().second));
  EXPECT_EQ(find_violation(s, lexicographic.points[0].tasks), std::nullopt);
  // The ends of the front are the single-term optima.
  if (!engine.points.empty()) {
    const PlanResult best_a = dispatch_word_count(StateLayout(s).word_count(), [&](auto words) {
      constexpr int W = decltype(words)::value;
      const RuleTables<W> rules(s);
      const LayeredStates<W> backward = enumerate_backward(rules, EnumerationOptions{});
      PlanOptions options;
      options.method = PlanMethod::DynamicProgramming;
      options.weights = single_term_weights(a);
      if (first != kNone) options.first_piece = first;
      return plan_assembly(rules, backward, costs, options);
    });
    EXPECT_TRUE(close(engine.points.front().first, best_a.objective));
  }
}

Structure data_file(const char* name) {
  return io::read_truss_file(test::kDataDir / name);
}

TEST(ParetoFront, HexagonOneMatchesBruteForceForEveryMotionPair) {
  const Structure s = data_file("hexagon-1.json");
  const CostTerm terms[] = {CostTerm::Rotation, CostTerm::Translation, CostTerm::Time,
                            CostTerm::Energy};
  for (CostTerm a : terms) {
    for (CostTerm b : terms) {
      if (a != b) expect_front_matches(s, a, b);
    }
  }
}

TEST(ParetoFront, RhombusMatchesBruteForce) {
  // Twelve points (4040 sequences of pieces, more with their directions).
  // (Energy, whose inertia grows with the state, is checked on hexagon-1 and generated shapes.)
  expect_front_matches(data_file("rhombus-3x3.json"), CostTerm::Rotation, CostTerm::Translation);
}

TEST(ParetoFront, StabilityAgainstRotationWithFirstPieceFreeAndFixed) {
  const Structure s = data_file("hexagon-1.json");
  expect_front_matches(s, CostTerm::Stability, CostTerm::Rotation);
  expect_front_matches(s, CostTerm::Translation, CostTerm::Stability, 0);
  // Free first piece, planned one piece per orbit of the symmetries keeping both costs.
  expect_front_matches(s, CostTerm::Stability, CostTerm::Translation);
  expect_front_matches(s, CostTerm::Energy, CostTerm::Stability);
}

TEST(ParetoFront, GeneratedShapesMatchBruteForce) {
  expect_front_matches(generate::parallelogram(2, 3), CostTerm::Rotation, CostTerm::Translation);
  expect_front_matches(generate::triangle(3), CostTerm::Rotation, CostTerm::Translation);
  expect_front_matches(generate::trimmed_hexagon(1, 1), CostTerm::Rotation, CostTerm::Energy);
  expect_front_matches(generate::random_hexagon_subset(2, 6, 3), CostTerm::Translation,
                       CostTerm::Time);
}

TEST(ParetoFront, InfeasibleFirstPieceGivesNoPoints) {
  const Structure s = data_file("hexagon-1.json");
  const CostEvaluator costs(s, default_facility());
  // Four of the hexagon's seven first pieces lead nowhere; the brute-force walker finds them.
  int infeasible = 0;
  for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
    BruteForceFront brute(s, costs, CostTerm::Rotation, CostTerm::Time);
    if (!brute.run(p).empty()) continue;
    const ParetoResult r = engine_front(s, costs, CostTerm::Rotation, CostTerm::Time, p);
    EXPECT_EQ(r.run_status, RunStatus::Complete);
    EXPECT_TRUE(r.points.empty());
    EXPECT_FALSE(r.feasible);
    ++infeasible;
  }
  EXPECT_EQ(infeasible, 4);
}

TEST(ParetoFront, NonDominatedKeepsOneOfNearEqualPointsAndDropsInfinities) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Pair> points = {{3, 1},     {1, 3}, {2, 2},   {2, 2 + 1e-13},
                                    {2.5, 2.5}, {1, 4}, {inf, 0}, {0.5, inf}};
  const std::vector<std::size_t> kept = non_dominated(points);
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_EQ(points[kept[0]], (Pair{1, 3}));
  EXPECT_EQ(points[kept[1]].first, 2.0);
  EXPECT_EQ(points[kept[2]], (Pair{3, 1}));
}

TEST(ParetoFront, BudgetsStopCleanly) {
  const Structure s = generate::trimmed_hexagon(2, 2);  // 29 tasks
  const CostEvaluator costs(s, default_facility());
  dispatch_word_count(StateLayout(s).word_count(), [&](auto words) {
    constexpr int W = decltype(words)::value;
    const RuleTables<W> rules(s);
    const LayeredStates<W> backward = enumerate_backward(rules, EnumerationOptions{});
    ParetoOptions options;
    options.first_term = CostTerm::Time;
    options.second_term = CostTerm::Energy;
    options.budget.deadline = std::chrono::steady_clock::now();
    const ParetoResult r = pareto_front(rules, backward, costs, options);
    EXPECT_EQ(r.run_status, RunStatus::OutOfTime);
    EXPECT_TRUE(r.points.empty());
    ParetoOptions tiny = options;
    tiny.budget.deadline.reset();
    tiny.budget.max_memory_bytes = 64 << 10;
    const ParetoResult m = pareto_front(rules, backward, costs, tiny);
    EXPECT_EQ(m.run_status, RunStatus::OutOfMemory);
    EXPECT_TRUE(m.points.empty());
  });
}

}  // namespace
}  // namespace trussplan
