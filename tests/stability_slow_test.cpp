// The NASA truss under stability with the first piece free: the engines plan one first piece per
// orbit of its six symmetries (first_piece_orbits.hpp); the optimum must be the least of the
// optima with each first piece fixed, each planned on its own. Slow (some forty plans): labelled
// `slow` in ctest.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "test_files.hpp"
#include "trussplan/costs/cost_model.hpp"
#include "trussplan/io/truss_file.hpp"
#include "trussplan/search/planner.hpp"

namespace trussplan {
namespace {

TEST(StabilitySlow, NasaFreeOptimumIsTheLeastFirstPieceOptimum) {
  const Structure s = io::read_truss_file(test::kDataDir / "nasa-102.json");
  const CostEvaluator costs(s, default_facility());
  const RuleTables<1> rules(s);
  const LayeredStates<1> backward = enumerate_backward(rules, EnumerationOptions{});
  PlanOptions options;
  options.method = PlanMethod::DynamicProgramming;
  options.weights = single_term_weights(CostTerm::Stability);
  options.threads = 2;
  const PlanResult free = plan_assembly(rules, backward, costs, options);
  ASSERT_EQ(free.status, PlanStatus::Optimal);
  double least = std::numeric_limits<double>::infinity();
  int feasible = 0;
  for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
    options.first_piece = p;
    const PlanResult r = plan_assembly(rules, backward, costs, options);
    if (r.status != PlanStatus::Optimal) continue;
    ++feasible;
    least = std::min(least, r.objective);
    EXPECT_GE(r.objective, free.objective * (1 - 1e-9)) << piece_label(s.piece(p));
  }
  EXPECT_EQ(feasible, 42);  // the first pieces that can start a complete assembly
  EXPECT_NEAR(free.objective, least, 1e-9 * least);
}

}  // namespace
}  // namespace trussplan
