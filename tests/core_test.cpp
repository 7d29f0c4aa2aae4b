#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <set>
#include <vector>

#include "trussplan/core/structure.hpp"

namespace trussplan {
namespace {

int shared_struts(const Structure& s, UnitId a, UnitId b) {
  std::vector<StrutId> out;
  std::set_intersection(s.unit(a).struts.begin(), s.unit(a).struts.end(), s.unit(b).struts.begin(),
                        s.unit(b).struts.end(), std::back_inserter(out));
  return static_cast<int>(out.size());
}

int shared_nodes(const Structure& s, UnitId a, UnitId b) {
  std::vector<NodeId> out;
  std::set_intersection(s.unit(a).nodes.begin(), s.unit(a).nodes.end(), s.unit(b).nodes.begin(),
                        s.unit(b).nodes.end(), std::back_inserter(out));
  return static_cast<int>(out.size());
}

TEST(Hexagon, NodeAndStrutCountsForOneToFourRings) {
  const int nodes[] = {10, 31, 64, 109};
  const int struts[] = {24, 102, 234, 420};
  for (int rings = 1; rings <= 4; ++rings) {
    const Structure s = generate::hexagon(rings);
    EXPECT_EQ(static_cast<int>(s.nodes().size()), nodes[rings - 1]) << rings;
    EXPECT_EQ(static_cast<int>(s.struts().size()), struts[rings - 1]) << rings;
    EXPECT_TRUE(s.has_all_lattice_struts());
    s.check_invariants();
  }
}

// docs/model.md section 9 (on the shipped file: model_doc_test).
TEST(Hexagon, TwoRingUnitsAreTheNasaTruss) {
  const Structure s = generate::hexagon(2);
  EXPECT_EQ(s.count_units(UnitKind::TetrahedronDown), 12);
  EXPECT_EQ(s.count_units(UnitKind::TetrahedronUp), 7);
  EXPECT_EQ(s.count_units(UnitKind::Octahedron), 6);
  EXPECT_EQ(s.count_units(UnitKind::Pentahedron), 6);
  EXPECT_EQ(s.task_count(), 37);
}

TEST(Hexagon, OneRingUnits) {
  const Structure s = generate::hexagon(1);
  EXPECT_EQ(s.count_units(UnitKind::TetrahedronDown), 3);
  EXPECT_EQ(s.count_units(UnitKind::TetrahedronUp), 1);
  EXPECT_EQ(s.count_units(UnitKind::Octahedron), 0);
  EXPECT_EQ(s.count_units(UnitKind::Pentahedron), 3);
  EXPECT_EQ(s.task_count(), 7);
}

// docs/model.md section 3: units that share a strut or a node only.
TEST(Adjacency, StrutAndNodeContactsHoldOnTheThreeRingHexagon) {
  const Structure s = generate::hexagon(3);
  int checked_up = 0;
  int checked_oct = 0;
  for (std::size_t k = 0; k < s.units().size(); ++k) {
    const Unit& u = s.units()[k];
    const auto id = static_cast<UnitId>(k);
    if (u.kind == UnitKind::TetrahedronUp) {
      for (Cell d : {Cell{2, 0}, Cell{-1, -1}, Cell{-1, 1}}) {
        const UnitId other = s.unit_at(u.cell + d);
        if (other == kNone) continue;
        ASSERT_EQ(s.unit(other).kind, UnitKind::TetrahedronDown);
        EXPECT_EQ(shared_struts(s, id, other), 1);
        ++checked_up;
      }
    }
    if (u.kind == UnitKind::Octahedron) {
      const UnitId other = s.unit_at(u.cell + Cell{2, -2});
      if (other == kNone) continue;
      ASSERT_TRUE(s.unit(other).is_tetrahedron());
      EXPECT_EQ(shared_nodes(s, id, other), 1);
      EXPECT_EQ(shared_struts(s, id, other), 0);
      ++checked_oct;
    }
  }
  EXPECT_GT(checked_up, 20);
  EXPECT_GT(checked_oct, 5);
}

TEST(Generators, InvariantsHoldOnEveryShape) {
  for (LargeFace face : {LargeFace::Top, LargeFace::Bottom}) {
    for (int rings = 1; rings <= 4; ++rings)
      generate::hexagon(rings, face).check_invariants();
    for (int w = 2; w <= 6; ++w) {
      for (int l = 2; l <= 6; ++l)
        generate::parallelogram(w, l, face).check_invariants();
    }
    for (int side = 2; side <= 7; ++side)
      generate::triangle(side, face).check_invariants();
  }
}

TEST(Generators, TrimmedHexagonsDropTheirCornerNodes) {
  for (LargeFace face : {LargeFace::Top, LargeFace::Bottom}) {
    for (int rings = 1; rings <= 3; ++rings) {
      const Structure whole = generate::hexagon(rings, face);
      std::size_t nodes = whole.nodes().size();
      std::size_t units = whole.units().size();
      for (int corners = 0; corners <= 6; ++corners) {
        SCOPED_TRACE(std::to_string(rings) + " rings, " + std::to_string(corners) + " corners");
        if (rings == 1 && corners >= 3) {
          // Little or nothing is left of a 1-ring hexagon: a structure or a ModelError.
          try {
            generate::trimmed_hexagon(rings, corners, face).check_invariants();
          } catch (const ModelError&) {
          }
          continue;
        }
        const Structure s = generate::trimmed_hexagon(rings, corners, face);
        s.check_invariants();
        if (corners == 0) {
          EXPECT_EQ(s.struts().size(), whole.struts().size());
        } else {
          EXPECT_LT(s.struts().size(), whole.struts().size());
        }
        EXPECT_LE(s.nodes().size(), nodes);
        EXPECT_LE(s.units().size(), units);
        nodes = s.nodes().size();
        units = s.units().size();
      }
    }
  }
  // Trimming only takes units away: every unit left is one of the hexagon's, of the same kind.
  const Structure whole = generate::hexagon(2);
  const Structure trimmed = generate::trimmed_hexagon(2, 6);
  for (const Unit& u : trimmed.units()) {
    const UnitId w = whole.unit_at(u.cell);
    ASSERT_NE(w, kNone) << unit_label(u);
    EXPECT_EQ(whole.unit(w).kind, u.kind) << unit_label(u);
  }
  EXPECT_THROW(generate::trimmed_hexagon(2, 7), ModelError);
  EXPECT_THROW(generate::trimmed_hexagon(0, 1), ModelError);
}

TEST(Generators, RandomHexagonSubsetsAreConnectedSeededAndValid) {
  for (LargeFace face : {LargeFace::Top, LargeFace::Bottom}) {
    for (int rings = 1; rings <= 3; ++rings) {
      const int available = static_cast<int>(generate::hexagon(rings, face).units().size());
      for (int units : {1, 2, available / 2, available}) {
        for (std::uint64_t seed = 1; seed <= 4; ++seed) {
          const Structure s = generate::random_hexagon_subset(rings, units, seed, face);
          s.check_invariants();
          // Every chosen unit survives; the builder may find a few more among them.
          EXPECT_GE(static_cast<int>(s.units().size()), units);
          EXPECT_LE(static_cast<int>(s.units().size()), available);
          const Structure again = generate::random_hexagon_subset(rings, units, seed, face);
          ASSERT_EQ(again.nodes().size(), s.nodes().size());
          EXPECT_TRUE(std::equal(s.nodes().begin(), s.nodes().end(), again.nodes().begin()));
          EXPECT_TRUE(std::equal(s.struts().begin(), s.struts().end(), again.struts().begin()));
        }
      }
      // The whole hexagon is the only subset of all its units.
      const Structure all = generate::random_hexagon_subset(rings, available, 9, face);
      EXPECT_EQ(all.struts().size(), generate::hexagon(rings, face).struts().size());
    }
  }
  // Different seeds give different shapes (not always, but among eight some differ).
  std::set<std::size_t> strut_counts;
  for (std::uint64_t seed = 0; seed < 8; ++seed)
    strut_counts.insert(generate::random_hexagon_subset(2, 12, seed).struts().size());
  EXPECT_GT(strut_counts.size(), 1u);
  EXPECT_THROW(generate::random_hexagon_subset(2, 0, 1), ModelError);
  EXPECT_THROW(generate::random_hexagon_subset(1, 100, 1), ModelError);
}

// docs/model.md section 9 (on the shipped file: model_doc_test).
TEST(Generators, ThreeByThreeRhombusIsTheReferenceRhombus) {
  const Structure s = generate::parallelogram(3, 3);
  EXPECT_EQ(s.nodes().size(), 12u);
  EXPECT_EQ(s.struts().size(), 31u);
  EXPECT_EQ(s.count_units(UnitKind::TetrahedronDown), 4);
  EXPECT_EQ(s.count_units(UnitKind::TetrahedronUp), 1);
  EXPECT_EQ(s.count_units(UnitKind::Octahedron), 1);
  EXPECT_EQ(s.count_units(UnitKind::Pentahedron), 2);
  EXPECT_EQ(s.task_count(), 9);
}

}  // namespace
}  // namespace trussplan
