// A symmetry of the structure (core/symmetry.hpp) acting on what the engines handle: packed
// states, rules, approach directions and planned tasks.
//
// A state's image is a permutation of its bits: a tetrahedron's or pentahedron's bit goes to its
// image unit's, and an octahedron's face bit at hour h to the image octahedron's at the image of
// h. Since the map keeps the rules, the tasks that apply in the image of a state are the images of
// those that apply in the state, from the image directions; tests/symmetry_test.cpp checks it on
// every state of the small trusses.
#pragma once

#include <map>
#include <utility>
#include <vector>

#include "trussplan/core/symmetry.hpp"
#include "trussplan/search/planner.hpp"
#include "trussplan/search/rules.hpp"

namespace trussplan {

/// The image of a task under `g`: the image piece, from the image direction.
inline PlannedTask image_of(const Symmetry& g, PlannedTask t) {
  t.piece = g.piece_image[static_cast<std::size_t>(t.piece)];
  t.direction = g.image(t.direction);
  return t;
}

template <int W>
class StateSymmetry {
 public:
  StateSymmetry(const RuleTables<W>& rules, Symmetry map) : map_(std::move(map)) {
    const Structure& s = rules.structure();
    const StateLayout& layout = rules.layout();
    bit_image_.assign(static_cast<std::size_t>(layout.bit_count()), -1);
    for (UnitId u = 0; u < static_cast<UnitId>(s.units().size()); ++u) {
      const UnitId image = map_.unit_image[static_cast<std::size_t>(u)];
      if (s.unit(u).kind != UnitKind::Octahedron) {
        bit_image_[static_cast<std::size_t>(layout.offset(u))] = layout.offset(image);
        continue;
      }
      for (const Hour h : kAllHours) {
        bit_image_[static_cast<std::size_t>(layout.offset(u) + h.index())] =
            layout.offset(image) + map_.image(h).index();
      }
    }
    std::map<std::pair<PieceId, TaskRole>, int> rule_of;
    for (int r = 0; r < static_cast<int>(rules.rules().size()); ++r)
      rule_of[{rules.rule(r).piece, rules.rule(r).role}] = r;
    for (const TaskRule<W>& r : rules.rules()) {
      const int image = rule_of.at({map_.piece_image[static_cast<std::size_t>(r.piece)], r.role});
      rule_image_.push_back(image);
      const TaskRule<W>& to = rules.rule(image);
      std::array<int, 6> slots{};
      for (int d = 0; d < r.direction_count; ++d) {
        const Hour h = map_.image(r.directions[static_cast<std::size_t>(d)]);
        int slot = 0;
        while (slot < to.direction_count && to.directions[static_cast<std::size_t>(slot)] != h)
          ++slot;
        slots[static_cast<std::size_t>(d)] = slot;
      }
      slot_image_.push_back(slots);
    }
  }

  const Symmetry& map() const { return map_; }

  Bits<W> image(const Bits<W>& s) const {
    // Bits no unit uses (past the layout, or between an octahedron's fields) are in no state;
    // masks built over whole bytes or words may hold them, and they have no image.
    Bits<W> out;
    s.for_each_set([&](int b) {
      const auto bit = static_cast<std::size_t>(b);
      if (bit < bit_image_.size() && bit_image_[bit] >= 0) out.set(bit_image_[bit]);
    });
    return out;
  }
  int rule_image(int rule) const { return rule_image_[static_cast<std::size_t>(rule)]; }
  /// The slot of the image direction in the image rule's directions.
  int slot_image(int rule, int slot) const {
    return slot_image_[static_cast<std::size_t>(rule)][static_cast<std::size_t>(slot)];
  }
  PlannedTask image(const PlannedTask& t) const { return image_of(map_, t); }
  std::vector<PlannedTask> image(const std::vector<PlannedTask>& tasks) const {
    std::vector<PlannedTask> out;
    for (const PlannedTask& t : tasks)
      out.push_back(image(t));
    return out;
  }

 private:
  Symmetry map_;
  std::vector<int> bit_image_;
  std::vector<int> rule_image_;
  std::vector<std::array<int, 6>> slot_image_;
};

}  // namespace trussplan
