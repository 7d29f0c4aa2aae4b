// compare past one state word, on a truss small enough that every engine finishes: the front's
// supported points against the exact front of the bi-objective DP at the same width, and the rows
// of the front's terms, which take its refined ends.
#include <gtest/gtest.h>

#include <cmath>

#include "term_comparison.hpp"
#include "trussplan/core/structure.hpp"
#include "trussplan/costs/cost_model.hpp"
#include "trussplan/search/pareto.hpp"
#include "trussplan/search/reference_rules.hpp"

namespace trussplan::apps {
namespace {

bool close(double x, double y) {
  return std::abs(x - y) <= 1e-7 * std::max(1.0, std::abs(y));
}

TEST(TermComparison, PastOneWordTheRowsOfTheFrontsTermsAreItsRefinedEnds) {
  // 25 units of the 3-ring, 35 tasks in two state words: the path of the 3-ring.
  const Structure s = generate::random_hexagon_subset(3, 25, 2);
  ASSERT_EQ(StateLayout(s).word_count(), 2);
  const CostEvaluator costs(s, default_facility());
  ComparisonRequest request;
  request.terms = {CostTerm::Rotation, CostTerm::Translation};
  const TermComparison c = compare_terms(s, costs, request);
  ASSERT_EQ(c.status, RunStatus::Complete) << c.text;
  const nlohmann::ordered_json& front = c.json["pareto"];
  EXPECT_EQ(front["method"], "supported points (A* on weighted sums)");
  EXPECT_EQ(front["status"], "complete");

  // The exact front at the same width, on the whole backward set.
  const RuleTables<2> rules(s);
  const LayeredStates<2> backward = enumerate_backward(rules, EnumerationOptions{});
  ParetoOptions exact;
  exact.first_term = CostTerm::Rotation;
  exact.second_term = CostTerm::Translation;
  const ParetoResult dp = pareto_front(rules, backward, costs, exact);
  ASSERT_EQ(dp.run_status, RunStatus::Complete);
  ASSERT_GE(dp.points.size(), 2u);
  // Its ends are the lexicographic optima, the supported points' ends, and the rows.
  const nlohmann::ordered_json& points = front["points"];
  ASSERT_GE(points.size(), 2u);
  for (const nlohmann::ordered_json& p : points)
    EXPECT_TRUE(p["pareto_optimal"].get<bool>());
  EXPECT_TRUE(close(points.front()["rotation"].get<double>(), dp.points.front().first));
  EXPECT_TRUE(close(points.front()["translation"].get<double>(), dp.points.front().second));
  EXPECT_TRUE(close(points.back()["rotation"].get<double>(), dp.points.back().first));
  EXPECT_TRUE(close(points.back()["translation"].get<double>(), dp.points.back().second));
  ASSERT_EQ(c.plans.size(), 2u);
  const CostVector& rotation_row = c.plans[0].totals;
  EXPECT_TRUE(close(rotation_row[index_of(CostTerm::Rotation)], dp.points.front().first));
  EXPECT_TRUE(close(rotation_row[index_of(CostTerm::Translation)], dp.points.front().second))
      << rotation_row[index_of(CostTerm::Translation)] << " against " << dp.points.front().second;
  const CostVector& translation_row = c.plans[1].totals;
  EXPECT_TRUE(close(translation_row[index_of(CostTerm::Translation)], dp.points.back().second));
  EXPECT_TRUE(close(translation_row[index_of(CostTerm::Rotation)], dp.points.back().first))
      << translation_row[index_of(CostTerm::Rotation)] << " against " << dp.points.back().first;
  // Each row's plan replays to its totals.
  for (const OptimalPlan& row : c.plans)
    EXPECT_EQ(find_violation(s, row.result.tasks), std::nullopt);
}

}  // namespace
}  // namespace trussplan::apps
