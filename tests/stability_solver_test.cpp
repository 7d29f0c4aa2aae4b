// The stability solver (block LDL', truss_solver.hpp) against the reference CHOLMOD solve
// (CostEvaluator::stability_reference) on the states a search really asks for: every reachable
// state of the small trusses with each first piece fixed, random assembly walks on the NASA
// truss, random unions of pieces, and random strut subsets (mostly mechanisms). Both must give the
// same mechanism verdict and free DOFs, and deflections equal to 1e-9 relative.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <span>
#include <string>
#include <unordered_set>
#include <vector>

#include "task_cost_model.hpp"
#include "trussplan/core/structure.hpp"
#include "trussplan/costs/cost_model.hpp"
#include "trussplan/io/truss_file.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/rules.hpp"

namespace trussplan {
namespace {

using State = Bits<1>;

Structure truss_file(const std::string& name) {
  return io::read_truss_file(std::string(TRUSSPLAN_DATA_DIR) + "/" + name + ".json");
}

/// How many of the compared states were mechanisms and how many stiff.
struct Verdicts {
  int mechanisms = 0;
  int stiff = 0;
};

/// Compares the two solvers on one state; counts the verdict.
void expect_same_as_reference(const CostEvaluator& costs, const std::vector<StrutId>& installed,
                              const std::vector<NodeId>& fixed, Verdicts& verdicts,
                              const std::string& what) {
  const StabilityResult fast = costs.stability(installed, fixed);
  const StabilityResult reference = costs.stability_reference(installed, fixed);
  EXPECT_EQ(fast.mechanism, reference.mechanism) << what;
  EXPECT_EQ(fast.free_dofs, reference.free_dofs) << what;
  if (fast.mechanism || reference.mechanism) {
    EXPECT_EQ(fast.max_deflection, 0.0) << what;
  } else {
    EXPECT_NEAR(fast.max_deflection, reference.max_deflection, 1e-9 * reference.max_deflection)
        << what;
  }
  (reference.mechanism ? verdicts.mechanisms : verdicts.stiff) += 1;
}

/// The struts and the rule tables of one truss's states.
class StateStruts {
 public:
  explicit StateStruts(const Structure& s)
      : rules_(s), costs_(s, default_facility()), model_(rules_, costs_, weights_) {}

  const RuleTables<1>& rules() const { return rules_; }
  std::vector<StrutId> struts(const State& state) const {
    return detail::TaskCostModel<1>::ids_of(model_.present(state));
  }

 private:
  const RuleTables<1> rules_;
  const CostEvaluator costs_;
  const CostWeights weights_ = parse_cost_expression("stability");
  const detail::TaskCostModel<1> model_;
};

/// Every state reachable after `first`, the first piece, breadth first.
std::vector<State> reachable_states(const RuleTables<1>& rules, PieceId first) {
  std::vector<State> states = {first_piece_state(rules, first)};
  std::unordered_set<State, detail::StateHash<1>> seen(states.begin(), states.end());
  for (std::size_t k = 0; k < states.size(); ++k) {
    const State s = states[k];  // a copy: push_back below may move the vector's elements
    rules.for_each_successor(s, [&](int, const State& next, unsigned) {
      if (seen.insert(next).second) states.push_back(next);
    });
  }
  return states;
}

/// The states of one random assembly walk from `first`, until no task applies.
std::vector<State> random_walk(const RuleTables<1>& rules, PieceId first, std::mt19937& random) {
  std::vector<State> walk = {first_piece_state(rules, first)};
  for (;;) {
    std::vector<State> next;
    rules.for_each_successor(
        walk.back(), [&](int, const State& successor, unsigned) { next.push_back(successor); });
    if (next.empty()) return walk;
    walk.push_back(next[random() % next.size()]);
  }
}

std::vector<StrutId> union_of_pieces(const Structure& s, std::span<const PieceId> pieces) {
  std::vector<StrutId> struts;
  for (const PieceId p : pieces) {
    struts.insert(struts.end(), s.piece(p).struts.begin(), s.piece(p).struts.end());
  }
  return struts;
}

void expect_every_reachable_state_matches(const Structure& s, const std::string& name) {
  const StateStruts states(s);
  const CostEvaluator costs(s, default_facility());
  Verdicts verdicts;
  int compared = 0;
  for (PieceId first = 0; first < static_cast<PieceId>(s.pieces().size()); ++first) {
    for (const State& state : reachable_states(states.rules(), first)) {
      const std::string where = name + ", first " + piece_label(s.piece(first)) + ", state " +
                                std::to_string(state.hash());
      std::vector<StrutId> struts = states.struts(state);
      expect_same_as_reference(costs, struts, s.piece(first).nodes, verdicts, where);
      // Every piece is held by a face, so reachable states are stiff; without their first strut
      // many are mechanisms.
      struts.erase(struts.begin());
      expect_same_as_reference(costs, struts, s.piece(first).nodes, verdicts,
                               where + " less its first strut");
      ++compared;
    }
  }
  // Every first piece starts a state.
  EXPECT_GT(compared, static_cast<int>(s.pieces().size()));
  EXPECT_GT(verdicts.stiff, 0) << name;
  EXPECT_GT(verdicts.mechanisms, 0) << name;
}

TEST(StabilitySolver, MatchesTheReferenceOnEveryStateOfTheOneRingHexagon) {
  expect_every_reachable_state_matches(truss_file("hexagon-1"), "hexagon-1.json");
  expect_every_reachable_state_matches(generate::hexagon(1, LargeFace::Bottom),
                                       "hexagon(1) bottom");
}

TEST(StabilitySolver, MatchesTheReferenceOnEveryStateOfTheRhombus) {
  expect_every_reachable_state_matches(truss_file("rhombus-3x3"), "rhombus-3x3.json");
}

TEST(StabilitySolver, MatchesTheReferenceOnRandomWalksOfTheNasaTruss) {
  const Structure s = truss_file("nasa-102");
  const StateStruts states(s);
  const CostEvaluator costs(s, default_facility());
  std::mt19937 random(20261218);
  Verdicts verdicts;
  int compared = 0;
  for (int walk = 0; compared < 3000; ++walk) {
    const auto first = static_cast<PieceId>(random() % s.pieces().size());
    for (const State& state : random_walk(states.rules(), first, random)) {
      expect_same_as_reference(
          costs, states.struts(state), s.piece(first).nodes, verdicts,
          "walk " + std::to_string(walk) + ", first " + piece_label(s.piece(first)));
      ++compared;
    }
  }
  // The assembly rules keep every state of the NASA truss stiff; the other tests meet mechanisms.
  EXPECT_GE(verdicts.stiff, 3000);
}

TEST(StabilitySolver, MatchesTheReferenceOnRandomUnionsOfPieces) {
  for (const Structure& s : {truss_file("nasa-102"), generate::hexagon(2), generate::hexagon(3)}) {
    const CostEvaluator costs(s, default_facility());
    std::mt19937 random(7);
    Verdicts verdicts;
    for (int trial = 0; trial < 300; ++trial) {
      std::vector<PieceId> pieces(s.pieces().size());
      std::iota(pieces.begin(), pieces.end(), 0);
      std::shuffle(pieces.begin(), pieces.end(), random);
      pieces.resize(1 + random() % pieces.size());
      const PieceId fixture = pieces[random() % pieces.size()];
      expect_same_as_reference(costs, union_of_pieces(s, pieces), s.piece(fixture).nodes, verdicts,
                               s.name() + ", trial " + std::to_string(trial));
    }
    EXPECT_GT(verdicts.stiff, 10) << s.name();
    EXPECT_GT(verdicts.mechanisms, 10) << s.name();
  }
}

TEST(StabilitySolver, MatchesTheReferenceOnRandomStrutSubsets) {
  // Random strut subsets are mostly mechanisms: dangling nodes, planar stars, floating parts.
  for (const Structure& s : {truss_file("nasa-102"), generate::hexagon(3)}) {
    const CostEvaluator costs(s, default_facility());
    std::mt19937 random(99);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    Verdicts verdicts;
    for (int trial = 0; trial < 400; ++trial) {
      const double keep = 0.6 + 0.4 * uniform(random);
      std::vector<StrutId> installed;
      for (StrutId id = 0; id < static_cast<StrutId>(s.struts().size()); ++id) {
        if (uniform(random) < keep) installed.push_back(id);
      }
      const std::vector<NodeId>& fixed =
          s.piece(static_cast<PieceId>(random() % s.pieces().size())).nodes;
      expect_same_as_reference(costs, installed, fixed, verdicts,
                               s.name() + ", trial " + std::to_string(trial));
    }
    EXPECT_GT(verdicts.mechanisms, 100) << s.name();
    EXPECT_GT(verdicts.stiff, 10) << s.name();
  }
}

}  // namespace
}  // namespace trussplan
