#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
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

TEST(Adjacency, PaperFactsHoldOnTheThreeRingHexagon) {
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
