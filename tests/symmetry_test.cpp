// The symmetries of a truss under gravity (core/symmetry.hpp) and their action on states
// (search/state_symmetry.hpp): found independently in floating point, they keep the rules and
// every deflection.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <tuple>

#include "trussplan/core/symmetry.hpp"
#include "trussplan/costs/cost_model.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/reference_rules.hpp"
#include "trussplan/search/state_symmetry.hpp"

namespace trussplan {
namespace {

/// The isometries among the twelve candidates that send every node's position onto a node of the
/// same layer, tried in floating point on the positions (not the cells): (rotation, reflects).
std::set<std::pair<int, bool>> symmetries_by_positions(const Structure& s) {
  double cx = 0.0;
  double cy = 0.0;
  for (NodeId n = 0; n < static_cast<NodeId>(s.nodes().size()); ++n) {
    cx += s.position(n)[0];
    cy += s.position(n)[1];
  }
  cx /= static_cast<double>(s.nodes().size());
  cy /= static_cast<double>(s.nodes().size());
  std::set<std::pair<int, bool>> out;
  for (const bool reflects : {false, true}) {
    for (int k = 0; k < 6; ++k) {
      const double angle = k * std::numbers::pi / 3;
      bool all = true;
      for (NodeId n = 0; n < static_cast<NodeId>(s.nodes().size()) && all; ++n) {
        const auto p = s.position(n);
        const double x = p[0] - cx;
        const double y = reflects ? cy - p[1] : p[1] - cy;
        const double ix = cx + std::cos(angle) * x - std::sin(angle) * y;
        const double iy = cy + std::sin(angle) * x + std::cos(angle) * y;
        bool found = false;
        for (NodeId m = 0; m < static_cast<NodeId>(s.nodes().size()) && !found; ++m) {
          const auto q = s.position(m);
          found = std::hypot(q[0] - ix, q[1] - iy) < 1e-9 && std::abs(q[2] - p[2]) < 1e-12;
        }
        all = found;
      }
      if (all) out.insert({k, reflects});
    }
  }
  return out;
}

std::set<std::pair<int, bool>> found(const std::vector<Symmetry>& symmetries) {
  std::set<std::pair<int, bool>> out;
  for (const Symmetry& g : symmetries)
    out.insert({g.rotation_sixths, g.reflects});
  return out;
}

TEST(Symmetry, TheModelsSymmetriesAreThoseOfTheNodePositions) {
  for (const Structure& s :
       {generate::hexagon(1), generate::hexagon(2), generate::hexagon(3),
        generate::hexagon(2, LargeFace::Bottom), generate::parallelogram(3, 3),
        generate::parallelogram(2, 5), generate::triangle(3), generate::trimmed_hexagon(2, 1),
        generate::random_hexagon_subset(2, 20, 7)}) {
    SCOPED_TRACE(s.name());
    const std::vector<Symmetry> symmetries = vertical_symmetries(s);
    ASSERT_FALSE(symmetries.empty());
    EXPECT_TRUE(symmetries.front().is_identity());
    EXPECT_EQ(found(symmetries), symmetries_by_positions(s));
  }
  // Three rotations and three reflections; a turn by 60 degrees would swap the layers' patterns.
  for (int rings : {1, 2, 3})
    EXPECT_EQ(vertical_symmetries(generate::hexagon(rings)).size(), 6u);
  // The rhombus: itself and the reflection in its long diagonal.
  EXPECT_EQ(vertical_symmetries(generate::parallelogram(3, 3)).size(), 2u);
}

TEST(Symmetry, EveryMapIsABijectionThatKeepsStrutsAndPieces) {
  const Structure s = generate::hexagon(2);
  for (const Symmetry& g : vertical_symmetries(s)) {
    std::set<PieceId> pieces(g.piece_image.begin(), g.piece_image.end());
    EXPECT_EQ(pieces.size(), s.pieces().size());
    for (StrutId k = 0; k < static_cast<StrutId>(s.struts().size()); ++k) {
      const Strut& a = s.strut(k);
      const Strut& b = s.strut(g.strut_image[static_cast<std::size_t>(k)]);
      const std::set<NodeId> ends = {g.node_image[static_cast<std::size_t>(a.a)],
                                     g.node_image[static_cast<std::size_t>(a.b)]};
      EXPECT_EQ(ends, (std::set<NodeId>{b.a, b.b}));
    }
    for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
      std::set<NodeId> nodes;
      for (NodeId n : s.piece(p).nodes)
        nodes.insert(g.node_image[static_cast<std::size_t>(n)]);
      const auto& image = s.piece(g.piece_image[static_cast<std::size_t>(p)]).nodes;
      EXPECT_EQ(nodes, std::set<NodeId>(image.begin(), image.end()));
    }
  }
}

using Task = std::tuple<int, unsigned, std::uint64_t>;  // rule, direction mask, successor

/// The tasks that apply in `state`, each mapped through `g`.
std::set<Task> mapped_successors(const RuleTables<1>& rules, const StateSymmetry<1>& g,
                                 const Bits<1>& state) {
  std::set<Task> out;
  rules.for_each_successor(state, [&](int rule, const Bits<1>& next, unsigned dirs) {
    unsigned mapped = 0;
    for (int d = 0; d < rules.rule(rule).direction_count; ++d) {
      if (dirs & (1u << d)) mapped |= 1u << g.slot_image(rule, d);
    }
    out.insert({g.rule_image(rule), mapped, g.image(next).w[0]});
  });
  return out;
}

std::set<Task> successors(const RuleTables<1>& rules, const Bits<1>& state) {
  std::set<Task> out;
  rules.for_each_successor(state, [&](int rule, const Bits<1>& next, unsigned dirs) {
    out.insert({rule, dirs, next.w[0]});
  });
  return out;
}

TEST(StateSymmetry, TheTasksOfAnImageStateAreTheImagesOfTheTasks) {
  for (const Structure& s : {generate::hexagon(1), generate::hexagon(2)}) {
    SCOPED_TRACE(s.name());
    const RuleTables<1> rules(s);
    const LayeredStates<1> backward = enumerate_backward(rules, EnumerationOptions{});
    std::size_t checked = 0;
    for (Symmetry& map : vertical_symmetries(s)) {
      const StateSymmetry<1> g(rules, std::move(map));
      for (std::size_t layer = 0; layer < backward.layers.size(); ++layer) {
        // Every completable state of the 1-ring; every 17th of the NASA-sized 2-ring.
        const std::size_t stride = s.units().size() > 20 ? 17 : 1;
        for (std::size_t k = 0; k < backward.layers[layer].size(); k += stride) {
          const Bits<1>& state = backward.layers[layer][k];
          ASSERT_EQ(g.image(state).count(), state.count());
          EXPECT_EQ(successors(rules, g.image(state)), mapped_successors(rules, g, state));
          ++checked;
        }
      }
    }
    EXPECT_GE(checked, 500u);
  }
}

TEST(StateSymmetry, ImageStatesWithTheImageFixtureSagTheSame) {
  const Structure s = generate::hexagon(2);
  const CostEvaluator costs(s, default_facility());
  const RuleTables<1> rules(s);
  const std::vector<Symmetry> maps = vertical_symmetries(s);
  std::mt19937_64 random(5);
  int compared = 0;
  int mechanisms = 0;
  for (int walk = 0; walk < 40; ++walk) {
    // A random assembly walk; at every state its strut set against each image's.
    std::vector<PieceId> done;
    AssemblyReplay at(s);
    while (!at.complete()) {
      std::vector<PieceId> feasible;
      for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
        if (at.check(p).feasible()) feasible.push_back(p);
      }
      if (feasible.empty()) break;
      const PieceId p = feasible[random() % feasible.size()];
      at.install(p);
      done.push_back(p);
      // The state's struts, and every other time one of them taken out (often a mechanism).
      std::vector<StrutId> struts = at.present_struts();
      if (done.size() % 2 == 0) struts.erase(struts.begin() + random() % struts.size());
      const PieceId fixture = done.front();
      const StabilityResult own = costs.stability(struts, s.piece(fixture).nodes);
      for (const Symmetry& g : maps) {
        std::vector<StrutId> image;
        for (StrutId k : struts)
          image.push_back(g.strut_image[static_cast<std::size_t>(k)]);
        std::sort(image.begin(), image.end());
        const StabilityResult mapped =
            costs.stability(image, s.piece(g.piece_image[static_cast<std::size_t>(fixture)]).nodes);
        ASSERT_EQ(mapped.mechanism, own.mechanism);
        EXPECT_EQ(mapped.free_dofs, own.free_dofs);
        EXPECT_NEAR(mapped.max_deflection, own.max_deflection, 1e-9 * own.max_deflection);
        ++compared;
        mechanisms += own.mechanism ? 1 : 0;
      }
    }
  }
  EXPECT_GT(compared, 2000);
  EXPECT_GT(mechanisms, 0);
}

}  // namespace
}  // namespace trussplan
