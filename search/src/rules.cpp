#include "trussplan/search/rules.hpp"

#include <algorithm>
#include <bit>

namespace trussplan {

const char* to_string(TaskRole role) {
  switch (role) {
    case TaskRole::Tetrahedron:
      return "tetrahedron";
    case TaskRole::PeripheralPentahedron:
      return "peripheral pentahedron";
    case TaskRole::FirstHalf:
      return "first half";
    case TaskRole::SecondHalf:
      return "second half";
  }
  return "?";
}

StateLayout::StateLayout(const Structure& structure) {
  offsets_.resize(structure.units().size());
  // Octahedra first, six-bit aligned so that no face field straddles a word; then one bit each.
  int bit = 0;
  for (std::size_t k = 0; k < structure.units().size(); ++k) {
    if (structure.units()[k].kind != UnitKind::Octahedron) continue;
    if ((bit & 63) > 58) bit = (bit | 63) + 1;
    offsets_[k] = bit;
    bit += 6;
  }
  for (std::size_t k = 0; k < structure.units().size(); ++k) {
    if (structure.units()[k].kind == UnitKind::Octahedron) continue;
    offsets_[k] = bit++;
  }
  bit_count_ = bit;
}

namespace {

template <int W>
void set_unit_bits(Bits<W>& b, const Structure& s, const StateLayout& layout, UnitId unit) {
  const int width = s.unit(unit).kind == UnitKind::Octahedron ? 6 : 1;
  for (int k = 0; k < width; ++k)
    b.set(layout.offset(unit) + k);
}

template <int W>
Bits<W> unit_bits(const Structure& s, const StateLayout& layout, UnitId unit) {
  Bits<W> b;
  set_unit_bits(b, s, layout, unit);
  return b;
}

template <int W>
Bits<W> face_bits(const StateLayout& layout, UnitId octahedron, unsigned code) {
  Bits<W> b;
  for (int k = 0; k < 6; ++k) {
    if (code & (1u << k)) b.set(layout.offset(octahedron) + k);
  }
  return b;
}

/// Bits of every unit strictly on the robot's side of the line through `c` facing `d`.
template <int W>
Bits<W> blocked_mask(const Structure& s, const StateLayout& layout, Cell c, Hour d) {
  const Cell dir = clock_offset(d);
  Bits<W> b;
  for (std::size_t k = 0; k < s.units().size(); ++k) {
    const Cell x = s.units()[k].cell;
    // Set in place: OR-ing a whole-width mask per unit made the 18-ring's 22,000 masks a pass
    // over 2,863 masks of 1 KB each.
    if ((x.i - c.i) * dir.i + 3 * (x.j - c.j) * dir.j > 0)
      set_unit_bits(b, s, layout, static_cast<UnitId>(k));
  }
  return b;
}

/// Tetrahedra at hours m-2, m, m+2 around an octahedral cell.
template <int W>
Bits<W> support_mask(const Structure& s, const StateLayout& layout, UnitId unit, Hour apex) {
  Bits<W> b;
  for (int dh : {-2, 0, 2}) {
    const UnitId t = s.tetrahedron_at_hour(unit, apex.plus(dh));
    if (t != kNone) b.set(layout.offset(t));
  }
  return b;
}

}  // namespace

template <int W>
RuleTables<W>::RuleTables(const Structure& structure, RuleKernel kernel)
    : structure_(&structure), layout_(structure), kernel_(kernel) {
  if (layout_.word_count() > W) throw std::length_error("RuleTables: too few words for structure");
  task_count_ = structure.task_count();
  const auto& units = structure.units();
  // Reserved, twelve rules an octahedron and one another unit: at 128 words a rule is 11 KB,
  // and growing copied them all.
  std::size_t rule_count = 0;
  for (const Unit& u : units)
    rule_count += u.kind == UnitKind::Octahedron ? 12 : 1;
  rules_.reserve(rule_count);
  for (std::size_t k = 0; k < units.size(); ++k) {
    const Unit& u = units[k];
    const auto uid = static_cast<UnitId>(k);
    const Bits<W> mask = unit_bits<W>(structure, layout_, uid);
    complete_ |= mask;
    UnitRules ur;
    ur.octahedron = u.kind == UnitKind::Octahedron;
    ur.offset = layout_.offset(uid);
    ur.first_rule = static_cast<int>(rules_.size());
    units_.push_back(ur);

    auto single_direction = [&](TaskRule<W>& r, Hour d) {
      r.direction_count = 1;
      r.directions[0] = d;
      r.blocked[0] = blocked_mask<W>(structure, layout_, u.cell, d);
    };
    if (u.is_tetrahedron()) {
      TaskRule<W> r;
      r.piece = structure.piece_of(uid);
      r.unit = uid;
      r.role = TaskRole::Tetrahedron;
      r.unit_mask = mask;
      r.adds = mask;
      for (const Structure::FaceNeighbour& f : structure.face_neighbours(uid)) {
        if (structure.unit(f.unit).kind == UnitKind::Octahedron) {
          r.attach_any.set(layout_.offset(f.unit) + f.hour.index());
        } else {
          r.attach_any.set(layout_.offset(f.unit));
        }
      }
      r.direction_count = 6;
      for (Hour d : kAllHours) {
        r.directions[static_cast<std::size_t>(d.index())] = d;
        r.blocked[static_cast<std::size_t>(d.index())] =
            blocked_mask<W>(structure, layout_, u.cell, d);
      }
      rules_.push_back(r);
    } else if (u.kind == UnitKind::Pentahedron) {
      TaskRule<W> r;
      r.piece = structure.piece_of(uid, u.apex);
      r.unit = uid;
      r.role = TaskRole::PeripheralPentahedron;
      r.unit_mask = mask;
      r.adds = mask;
      r.support = support_mask<W>(structure, layout_, uid, u.apex);
      single_direction(r, u.apex.opposite());
      rules_.push_back(r);
    } else {
      for (Hour m : kAllHours) {
        TaskRule<W> r;
        r.piece = structure.piece_of(uid, m);
        r.unit = uid;
        r.role = TaskRole::FirstHalf;
        r.unit_mask = mask;
        r.adds = face_bits<W>(layout_, uid, half_face_code(m));
        r.support = support_mask<W>(structure, layout_, uid, m);
        single_direction(r, m.opposite());
        rules_.push_back(r);
      }
      for (Hour m : kAllHours) {
        TaskRule<W> r;
        r.piece = structure.piece_of(uid, m);
        r.unit = uid;
        r.role = TaskRole::SecondHalf;
        r.unit_mask = mask;
        r.required = face_bits<W>(layout_, uid, half_face_code(m.opposite()));
        r.adds = face_bits<W>(layout_, uid, half_face_code(m));
        single_direction(r, m);
        rules_.push_back(r);
      }
    }
  }
  for (const TaskRule<W>& r : rules_) {
    if (r.required.none()) first_piece_bits_ = std::max(first_piece_bits_, r.adds.count());
  }
  build_kernel();
  build_readers();
}

template <int W>
void RuleTables<W>::build_readers() {
  const std::size_t unit_count = units_.size();
  std::vector<int> unit_of_bit(static_cast<std::size_t>(layout_.bit_count()), -1);
  for (std::size_t u = 0; u < unit_count; ++u) {
    const int width = units_[u].octahedron ? 6 : 1;
    for (int b = 0; b < width; ++b)
      unit_of_bit[static_cast<std::size_t>(units_[u].offset + b)] = static_cast<int>(u);
  }
  std::vector<std::vector<int>> readers(unit_count);
  for (int r = 0; r < static_cast<int>(rules_.size()); ++r) {
    const State read = rules_[static_cast<std::size_t>(r)].attach_any |
                       rules_[static_cast<std::size_t>(r)].support;
    read.for_each_set([&](int bit) {
      const int unit = unit_of_bit[static_cast<std::size_t>(bit)];
      auto& list = readers[static_cast<std::size_t>(unit)];
      if (list.empty() || list.back() != r) list.push_back(r);
    });
  }
  reader_starts_.assign(1, 0);
  for (const auto& list : readers) {
    readers_.insert(readers_.end(), list.begin(), list.end());
    reader_starts_.push_back(static_cast<int>(readers_.size()));
  }
}

template <int W>
void RuleTables<W>::build_kernel() {
  if constexpr (W <= kKernelWords) {
    constexpr std::uint64_t kAll = ~std::uint64_t{0};
    std::vector<int> tetrahedra;
    std::vector<int> pentahedra;
    for (int r = 0; r < static_cast<int>(rules_.size()); ++r) {
      (rules_[static_cast<std::size_t>(r)].role == TaskRole::Tetrahedron ? tetrahedra : pentahedra)
          .push_back(r);
    }
    tetrahedron_blocks_.assign((tetrahedra.size() + kLanes - 1) / kLanes, TetrahedronBlock{});
    pentahedron_blocks_.assign((pentahedra.size() + kLanes - 1) / kLanes, PentahedronBlock{});
    if (tetrahedron_blocks_.size() + pentahedron_blocks_.size() > kMaxBlocks) {
      throw std::length_error("RuleTables: too many rules for the kernel");
    }
    kernel_rule_.assign((tetrahedron_blocks_.size() + pentahedron_blocks_.size()) * kLanes, -1);
    kernel_adds_.assign(kernel_rule_.size(), State{});
    for (std::size_t k = 0; k < tetrahedron_blocks_.size() * kLanes; ++k) {
      TetrahedronBlock& b = tetrahedron_blocks_[k / kLanes];
      const int lane = static_cast<int>(k % kLanes);
      if (k >= tetrahedra.size()) {
        for (int w = 0; w < W; ++w)
          b.unit_mask[w][lane] = kAll;  // never vacant
        continue;
      }
      const TaskRule<W>& rule = rules_[static_cast<std::size_t>(tetrahedra[k])];
      kernel_rule_[k] = tetrahedra[k];
      kernel_adds_[k] = rule.adds;
      for (int w = 0; w < W; ++w) {
        b.unit_mask[w][lane] = rule.unit_mask.w[w];
        b.attach[w][lane] = rule.attach_any.w[w];
        for (int d = 0; d < 6; ++d)
          b.blocked[d][w][lane] = rule.blocked[static_cast<std::size_t>(d)].w[w];
      }
    }
    const std::size_t first_pentahedron_lane = tetrahedron_blocks_.size() * kLanes;
    for (std::size_t k = 0; k < pentahedron_blocks_.size() * kLanes; ++k) {
      PentahedronBlock& b = pentahedron_blocks_[k / kLanes];
      const int lane = static_cast<int>(k % kLanes);
      if (k >= pentahedra.size()) {
        b.required[0][lane] = kAll;  // never matches
        b.required_after[0][lane] = kAll;
        continue;
      }
      const TaskRule<W>& rule = rules_[static_cast<std::size_t>(pentahedra[k])];
      kernel_rule_[first_pentahedron_lane + k] = pentahedra[k];
      kernel_adds_[first_pentahedron_lane + k] = rule.adds;
      const State after = rule.required | rule.adds;
      if ((rule.unit_mask & rule.blocked[0]).any() || (after & rule.unit_mask) != after) {
        throw std::logic_error("RuleTables: a P_m rule's clearance overlaps its unit");
      }
      for (int w = 0; w < W; ++w) {
        b.tested[w][lane] = (rule.unit_mask | rule.blocked[0]).w[w];
        b.required[w][lane] = rule.required.w[w];
        b.required_after[w][lane] = after.w[w];
        b.support[w][lane] = rule.support.w[w];
      }
      b.needs_support[lane] = rule.role == TaskRole::SecondHalf ? 0 : kAll;
    }
    kernel_functions_ = &kernel::functions<W>(kernel_);
  }
}

#define TRUSSPLAN_DEFINE_RULETABLES(W) template class RuleTables<W>;
TRUSSPLAN_FOR_EACH_WORD_COUNT(TRUSSPLAN_DEFINE_RULETABLES)
#undef TRUSSPLAN_DEFINE_RULETABLES

}  // namespace trussplan
