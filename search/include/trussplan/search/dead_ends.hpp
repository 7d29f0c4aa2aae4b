// A sound, one-sided test for dead ends that needs no enumeration: occupancy only grows during
// an assembly, so a way of finishing a unit whose clearance is already blocked stays blocked.
//
// For every unit a state has not completed, the test asks whether some way of finishing it is
// still clear:
// - a tetrahedron: one of its approach directions d whose blocked cells are all empty, and whose
//   line leaves some face neighbour off the robot's side (the tetrahedron must attach to an
//   installed piece, and one on the robot's side would block d);
// - a peripheral pentahedron: its one direction;
// - an empty octahedron: a split (first half P_m, then P_{m+6}, both approached from hour m+6)
//   whose direction is clear (the second half's clearance is the first's: same cell, same line);
// - a half octahedron: the completing half's direction.
// A unit with none of these can never be finished, so the state is a dead end. The converse does
// not hold (units can block each other in turn), which is why the engines pair this test with
// an exact answer (completion_oracle.hpp); docs/search.md measures how many dead ends it
// catches alone.
#pragma once

#include <cstdint>
#include <vector>

#include "trussplan/search/rules.hpp"

namespace trussplan {

template <int W>
class DeadEndTest {
 public:
  using State = Bits<W>;

  explicit DeadEndTest(const RuleTables<W>& rules) {
    const Structure& s = rules.structure();
    for (std::size_t u = 0; u < s.units().size(); ++u) {
      UnitWays ways;
      ways.octahedron = s.units()[u].kind == UnitKind::Octahedron;
      ways.offset = rules.layout().offset(static_cast<UnitId>(u));
      units_.push_back(ways);
    }
    for (const TaskRule<W>& r : rules.rules()) {
      UnitWays& ways = units_[static_cast<std::size_t>(r.unit)];
      if (r.role == TaskRole::SecondHalf) {
        // Indexed by the code of the half it completes.
        ways.completing[kApexSlotOfHalfCode[(r.required.field6(ways.offset))]] = r.blocked[0];
        continue;
      }
      for (int d = 0; d < r.direction_count; ++d) {
        const Bits<W>& blocked = r.blocked[static_cast<std::size_t>(d)];
        // A tetrahedron whose every face neighbour lies on the robot's side of d could attach
        // only to a piece that blocks d.
        if (r.role == TaskRole::Tetrahedron && !has_bit_outside(r.attach_any, blocked)) continue;
        ways.clear_any.push_back(blocked);
      }
    }
  }

  /// True when `s` provably cannot be completed (some unit has no clear way left).
  bool dead(const State& s) const {
    if (s.none()) return false;
    for (const UnitWays& u : units_) {
      if (u.octahedron) {
        const unsigned code = s.field6(u.offset);
        if (code == 63u) continue;
        if (code != 0u) {
          if (s.intersects(u.completing[kApexSlotOfHalfCode[code]])) return true;
          continue;
        }
      } else if (s.test(u.offset)) {
        continue;
      }
      bool open = false;
      for (const Bits<W>& blocked : u.clear_any) {
        if (!s.intersects(blocked)) {
          open = true;
          break;
        }
      }
      if (!open) return true;
    }
    return false;
  }

 private:
  struct UnitWays {
    bool octahedron = false;
    int offset = 0;
    std::vector<Bits<W>> clear_any;  // the blocked masks of its ways to be (begun and) finished
    std::array<Bits<W>, 6> completing{};  // a half octahedron: its completing half's blocked mask
  };

  static bool has_bit_outside(const Bits<W>& bits, const Bits<W>& outside) {
    for (int k = 0; k < W; ++k) {
      if (bits.w[k] & ~outside.w[k]) return true;
    }
    return false;
  }

  std::vector<UnitWays> units_;
};

}  // namespace trussplan
