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

#include <algorithm>
#include <bit>
#include <cstdint>
#include <utility>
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
    index_ways(rules);
  }

  /// What dead_after needs of a state: which ways its pieces block, the units still to begin
  /// (neither complete nor half built) and the half-built octahedra (prepare fills it).
  struct Context {
    std::vector<std::uint64_t> closed;    // [way slot][unit word]: the ways the state blocks
    std::vector<std::uint64_t> to_begin;  // [unit word]
    std::vector<std::pair<std::uint16_t, std::uint8_t>> halves;  // unit, its completing slot
  };

  /// Fills `c` for state `s` (reusing its storage): once per state whose successors are tested.
  void prepare(const State& s, Context& c) const {
    c.closed.assign(slots_ * unit_words_, 0);
    s.for_each_set([&](int bit) {
      const std::uint64_t* by_bit =
          &closed_by_bit_[static_cast<std::size_t>(bit) * c.closed.size()];
      for (std::size_t i = 0; i < c.closed.size(); ++i)
        c.closed[i] |= by_bit[i];
    });
    c.to_begin.assign(unit_words_, 0);
    c.halves.clear();
    for (std::size_t u = 0; u < units_.size(); ++u) {
      const UnitWays& ways = units_[u];
      const unsigned code =
          ways.octahedron ? s.field6(ways.offset) : (s.test(ways.offset) ? 63u : 0u);
      if (code == 0u) {
        c.to_begin[u / 64] |= std::uint64_t{1} << (u % 64);
      } else if (code != 63u) {
        c.halves.emplace_back(static_cast<std::uint16_t>(u),
                              static_cast<std::uint8_t>(kApexSlotOfHalfCode[code]));
      }
    }
  }

  /// dead(next) for `next`, the state that task `rule_index` makes of the state `before` was
  /// prepared for, in a few word operations rather than a pass over every unit's ways (which
  /// was a fifth of an A* search's time on the 3-ring): the task blocks the ways its pieces
  /// meet, and changes only its own unit.
  bool dead_after(const Context& before, int rule_index) const {
    const std::size_t stride = slots_ * unit_words_;
    const std::uint64_t* blocks = &closed_by_rule_[static_cast<std::size_t>(rule_index) * stride];
    const RuleEffect& effect = effects_[static_cast<std::size_t>(rule_index)];
    for (std::size_t k = 0; k < unit_words_; ++k) {
      std::uint64_t open = 0;
      for (std::size_t j = 0; j < begin_slots_; ++j) {
        const std::size_t at = j * unit_words_ + k;
        open |= has_way_[at] & ~(before.closed[at] | blocks[at]);
      }
      std::uint64_t to_begin = before.to_begin[k];
      if (k == effect.unit / 64) to_begin &= ~(std::uint64_t{1} << (effect.unit % 64));
      if ((to_begin & ~open) != 0) return true;
    }
    const auto completing_closed = [&](std::size_t u, std::size_t slot) {
      const std::size_t at = (begin_slots_ + slot) * unit_words_ + u / 64;
      return (((before.closed[at] | blocks[at]) >> (u % 64)) & 1u) != 0;
    };
    for (const auto& [u, slot] : before.halves) {
      if (u != effect.unit && completing_closed(u, slot)) return true;
    }
    return effect.half_slot >= 0 &&
           completing_closed(effect.unit, static_cast<std::size_t>(effect.half_slot));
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

  /// Numbers every way: slot j < begin_slots_ of a unit is its j-th way to be begun and
  /// finished, slot begin_slots_ + m a half octahedron's completing way from apex slot m; each
  /// slot is a bit set over the units. Tabulates the ways each state bit and each task blocks.
  void index_ways(const RuleTables<W>& rules) {
    unit_words_ = (units_.size() + 63) / 64;
    begin_slots_ = 0;
    for (const UnitWays& ways : units_)
      begin_slots_ = std::max(begin_slots_, ways.clear_any.size());
    slots_ = begin_slots_ + 6;
    const std::size_t stride = slots_ * unit_words_;
    has_way_.assign(stride, 0);
    closed_by_bit_.assign(static_cast<std::size_t>(W) * 64 * stride, 0);
    const auto mark = [&](std::size_t u, std::size_t slot, const Bits<W>& blocked) {
      const std::size_t at = slot * unit_words_ + u / 64;
      const std::uint64_t bit = std::uint64_t{1} << (u % 64);
      has_way_[at] |= bit;
      blocked.for_each_set(
          [&](int b) { closed_by_bit_[static_cast<std::size_t>(b) * stride + at] |= bit; });
    };
    for (std::size_t u = 0; u < units_.size(); ++u) {
      for (std::size_t j = 0; j < units_[u].clear_any.size(); ++j)
        mark(u, j, units_[u].clear_any[j]);
      if (!units_[u].octahedron) continue;
      for (std::size_t m = 0; m < 6; ++m)
        mark(u, begin_slots_ + m, units_[u].completing[m]);
    }
    for (const TaskRule<W>& r : rules.rules()) {
      std::vector<std::uint64_t> blocks(stride, 0);
      r.adds.for_each_set([&](int b) {
        for (std::size_t i = 0; i < stride; ++i)
          blocks[i] |= closed_by_bit_[static_cast<std::size_t>(b) * stride + i];
      });
      closed_by_rule_.insert(closed_by_rule_.end(), blocks.begin(), blocks.end());
      const UnitWays& ways = units_[static_cast<std::size_t>(r.unit)];
      const int half_slot =
          r.role == TaskRole::FirstHalf ? kApexSlotOfHalfCode[r.adds.field6(ways.offset)] : -1;
      effects_.push_back({static_cast<std::size_t>(r.unit), half_slot});
    }
  }

  static bool has_bit_outside(const Bits<W>& bits, const Bits<W>& outside) {
    for (int k = 0; k < W; ++k) {
      if (bits.w[k] & ~outside.w[k]) return true;
    }
    return false;
  }

  std::vector<UnitWays> units_;
  // The ways as bits (index_ways): [way slot][unit word], per state bit and per task.
  struct RuleEffect {
    std::size_t unit;
    int half_slot;  // a first half: the slot of the half that completes its octahedron; else -1
  };
  std::size_t unit_words_ = 0;
  std::size_t begin_slots_ = 0;
  std::size_t slots_ = 0;
  std::vector<std::uint64_t> has_way_;         // [slot][unit word]: the unit has that way
  std::vector<std::uint64_t> closed_by_bit_;   // [state bit][slot][unit word]: the ways it blocks
  std::vector<std::uint64_t> closed_by_rule_;  // [rule][slot][unit word]: the ways its adds block
  std::vector<RuleEffect> effects_;            // [rule]
};

}  // namespace trussplan
