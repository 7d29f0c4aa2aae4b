// The production rules of docs/model.md section 5, precomputed as masks over the packed
// state (packed_state.hpp), so that testing a precondition is a few word operations.
//
// One TaskRule per geometric configuration: a tetrahedron, a peripheral pentahedron, the first
// half P_m of an octahedron (octahedron empty) and the second half P_m (octahedron holding
// P_{m+6}). For a state S a rule applies when
//   (S & unit_mask) == required                    the unit is in the state the task needs,
//   S is empty, or
//     tetrahedron:        S & attach_any != 0      an installed piece holds a shared face,
//     P_m (first/periph): popcount(S & support) >= 2   two of the tetrahedra at m-2, m, m+2,
//     second half:        always attached,
//   and for at least one allowed direction d, S & blocked[d] == 0 (clearance; waived in the
//   empty state). blocked[d] holds the bits of every unit whose cell lies strictly on the robot's
//   side of the line through the task's cell: (x-i)*di + 3*(y-j)*dj > 0.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "trussplan/core/structure.hpp"
#include "trussplan/search/packed_state.hpp"
#include "trussplan/search/rule_kernel.hpp"

namespace trussplan {

/// Where each unit's bits live in a packed state.
class StateLayout {
 public:
  explicit StateLayout(const Structure& structure);

  int bit_count() const { return bit_count_; }
  int word_count() const { return (bit_count_ + 63) / 64; }
  /// First bit of `unit`; an octahedron's six face bits follow, by hour index.
  int offset(UnitId unit) const { return offsets_[static_cast<std::size_t>(unit)]; }

 private:
  std::vector<int> offsets_;
  int bit_count_ = 0;
};

enum class TaskRole : std::uint8_t { Tetrahedron, PeripheralPentahedron, FirstHalf, SecondHalf };
const char* to_string(TaskRole role);

/// The six face bits (by hour index) that half P_m holds: faces m-2, m, m+2.
constexpr unsigned half_face_code(Hour apex) {
  const int k = apex.index();
  return (1u << k) | (1u << floor_mod(k - 1, 6)) | (1u << floor_mod(k + 1, 6));
}

/// Calls f(value, struts) for each value of unit `u`'s state bits that holds struts, with the
/// struts it holds: a tetrahedron's or pentahedron's piece (value 1); an octahedron's whole (63)
/// and each of its six halves (their face codes).
template <typename F>
void for_each_unit_value(const Structure& structure, UnitId u, F&& f) {
  const Unit& unit = structure.units()[static_cast<std::size_t>(u)];
  if (unit.kind != UnitKind::Octahedron) {
    f(1u, structure.piece(structure.piece_of(u, unit.apex)).struts);
    return;
  }
  f(63u, unit.struts);
  for (const Hour h : kAllHours)
    f(half_face_code(h), structure.piece(structure.piece_of(u, h)).struts);
}

/// Apex hour index of the half whose face code this is; -1 for codes that are no half.
inline constexpr std::array<std::int8_t, 64> kApexSlotOfHalfCode = [] {
  std::array<std::int8_t, 64> table{};
  table.fill(-1);
  for (int k = 0; k < 6; ++k)
    table[half_face_code(Hour::from_index(k))] = static_cast<std::int8_t>(k);
  return table;
}();

template <int W>
struct TaskRule {
  PieceId piece = kNone;
  UnitId unit = kNone;
  TaskRole role = TaskRole::Tetrahedron;
  Bits<W> unit_mask;
  Bits<W> required;
  Bits<W> adds;
  Bits<W> attach_any;
  Bits<W> support;
  int direction_count = 0;
  std::array<Hour, 6> directions{};
  std::array<Bits<W>, 6> blocked{};
};

/// Everything the engines need to test a precondition, built once per structure.
template <int W>
class RuleTables {
 public:
  using State = Bits<W>;
  /// `kernel`: the instruction set of the vector rule kernel (rule_kernel.hpp); every kernel
  /// gives the same successors in the same order.
  explicit RuleTables(const Structure& structure, RuleKernel kernel = active_rule_kernel());

  const Structure& structure() const { return *structure_; }
  const StateLayout& layout() const { return layout_; }
  std::span<const TaskRule<W>> rules() const { return rules_; }
  const TaskRule<W>& rule(int index) const { return rules_[static_cast<std::size_t>(index)]; }
  State complete_state() const { return complete_; }
  int task_count() const { return task_count_; }
  RuleKernel kernel() const { return kernel_; }

  /// The indices [first, last) of unit `u`'s rules.
  std::pair<int, int> rules_of(UnitId u) const {
    const auto k = static_cast<std::size_t>(u);
    return {units_[k].first_rule,
            k + 1 < units_.size() ? units_[k + 1].first_rule : static_cast<int>(rules_.size())};
  }
  /// The rules whose attachment or support reads a bit of unit `u`, by increasing index. A task
  /// that changes u can make these begin to apply, and u's own; no other rule, since installing
  /// leaves every other unit as it was, never detaches a rule and never unblocks a direction.
  std::span<const int> rules_reading(UnitId u) const {
    const auto k = static_cast<std::size_t>(u);
    return {readers_.data() + reader_starts_[k],
            static_cast<std::size_t>(reader_starts_[k + 1] - reader_starts_[k])};
  }

  /// Bitmask over rule.directions of the directions in which `rule` may be carried out in `s`;
  /// 0 when it cannot.
  unsigned feasible_directions(const State& s, const TaskRule<W>& rule) const {
    if ((s & rule.unit_mask) != rule.required) return 0;
    if (s.none()) return (1u << rule.direction_count) - 1;
    return attached_feasible_directions(s, rule);
  }

  /// Calls f(rule_index, successor, direction_mask) for every task that applies in `s`.
  ///
  /// The hot loop of every engine. For states of up to kKernelWords words every rule is
  /// evaluated branch-free, eight at a time, over structure-of-arrays masks (rule_kernel.hpp);
  /// wider states walk the units and test only the rules a unit's state allows.
  template <typename F>
  void for_each_successor(const State& s, F&& f) const {
    if (s.none()) {
      for (int r = 0; r < static_cast<int>(rules_.size()); ++r) {
        const TaskRule<W>& rule = rules_[static_cast<std::size_t>(r)];
        if (rule.required.none()) f(r, rule.adds, (1u << rule.direction_count) - 1);
      }
      return;
    }
    if constexpr (W <= kKernelWords) {
      walk_kernel<false>(s, f);
    } else {
      for (const UnitRules& u : units_) {
        if (u.octahedron) {
          const unsigned code = s.field6(u.offset);
          if (code == 63u) continue;
          if (code == 0u) {
            for (int k = 0; k < 6; ++k)
              try_rule(s, u.first_rule + k, f);
          } else {
            try_rule(s, u.first_rule + 6 + second_half_slot(code), f);
          }
        } else if (!s.test(u.offset)) {
          try_rule(s, u.first_rule, f);
        }
      }
    }
  }

  /// Calls f(rule_index, predecessor, direction_mask) for every task whose removal from `s`
  /// leaves a state in which that task applies (the reverse of a feasible installation).
  template <typename F>
  void for_each_predecessor(const State& s, F&& f) const {
    // The kernel tests rules against `s` itself, which is right for a removal only when what
    // remains is not empty (the empty state waives attachment and clearance).
    if constexpr (W <= kKernelWords) {
      if (!is_single_piece(s)) {
        walk_kernel<true>(s, f);
        return;
      }
    }
    for (const UnitRules& u : units_) {
      if (u.octahedron) {
        const unsigned code = s.field6(u.offset);
        if (code == 0u) continue;
        if (code == 63u) {
          for (int k = 0; k < 6; ++k)
            try_removal(s, u.first_rule + 6 + k, f);
        } else {
          try_removal(s, u.first_rule + apex_slot_of_half(code), f);
        }
      } else if (s.test(u.offset)) {
        try_removal(s, u.first_rule, f);
      }
    }
  }

 private:
  struct UnitRules {
    bool octahedron = false;
    int offset = 0;
    int first_rule = 0;  // tetrahedra/pentahedra: their rule; octahedra: 6 first halves, then 6
                         // second halves, each by apex hour index
  };

  /// For an octahedron holding half P_m (code), the slot (apex index) of the completing half.
  static int second_half_slot(unsigned code) { return floor_mod(apex_slot_of_half(code) + 3, 6); }
  static int apex_slot_of_half(unsigned code) { return kApexSlotOfHalfCode[code & 63u]; }

  unsigned attached_feasible_directions(const State& s, const TaskRule<W>& rule) const;

 public:
  /// The widest states the kernel serves (the 3-ring hexagon's 167 bits: 2.1 times faster than
  /// the walk); at 8 words (the 4-ring's 313 bits) it was no faster than the walk, whose cost
  /// follows the units rather than the words.
  static constexpr int kKernelWords = 4;

 private:
  static constexpr int kLanes = kernel::kLanes;
  using Lanes = kernel::Lanes;
  /// W-word states have at most 64 * W units, so at most 64 * W * 12 rules.
  static constexpr std::size_t kMaxBlocks = 64 * W * 12 / kLanes;
  // The kernel's layout (rule_kernel.hpp): tetrahedra (attachment by a face, six directions)
  // and P_m rules (support by two tetrahedra or none, one direction) in blocks apart, so that
  // neither pays for the other's tests.
  using TetrahedronBlock = kernel::TetrahedronBlock<W>;
  using PentahedronBlock = kernel::PentahedronBlock<W>;

  /// Evaluates every block (one call to the kernel of the tables' instruction set), collects
  /// the live lanes in one bit set, so that the only data-dependent branches are the few taken
  /// for rules that apply, then calls f for each.
  template <bool kRemoval, typename F>
  void walk_kernel(const State& s, F& f) const {
    alignas(64) Lanes dirs[kMaxBlocks];
    std::uint64_t live[kMaxBlocks / 8] = {};
    const kernel::Blocks<W> all{tetrahedron_blocks_.data(), tetrahedron_blocks_.size(),
                                pentahedron_blocks_.data(), pentahedron_blocks_.size(),
                                layout_.word_count()};
    (kRemoval ? kernel_functions_->removals : kernel_functions_->installations)(all, s, dirs, live);
    const std::size_t blocks = all.tetrahedron_count + all.pentahedron_count;
    for (std::size_t word = 0; word * 8 < blocks; ++word) {
      for (std::uint64_t bits = live[word]; bits != 0; bits &= bits - 1) {
        const int lane = std::countr_zero(bits);
        const std::size_t at = word * 8 + static_cast<std::size_t>(lane / 8);
        const std::size_t slot = at * kLanes + static_cast<std::size_t>(lane % 8);
        const State next = kRemoval ? s ^ kernel_adds_[slot] : s | kernel_adds_[slot];
        f(kernel_rule_[slot], next, static_cast<unsigned>(dirs[at][lane % 8]));
      }
    }
  }

  /// True when `s` is exactly one first piece (so that removing it leaves the empty state).
  bool is_single_piece(const State& s) const {
    // Most states hold more bits than any first piece: no need to scan the rules.
    if (s.count() > first_piece_bits_) return false;
    for (const TaskRule<W>& r : rules_) {
      if (r.required.none() && r.adds == s) return true;
    }
    return false;
  }

  void build_kernel();
  void build_readers();

  /// Tests one rule in a non-empty state.
  template <typename F>
  void try_rule(const State& s, int index, F& f) const {
    const TaskRule<W>& r = rules_[static_cast<std::size_t>(index)];
    if ((s & r.unit_mask) != r.required) return;
    const unsigned dirs = attached_feasible_directions(s, r);
    if (dirs != 0) f(index, s | r.adds, dirs);
  }

  template <typename F>
  void try_removal(const State& s, int index, F& f) const {
    const TaskRule<W>& r = rules_[static_cast<std::size_t>(index)];
    const State before = s ^ r.adds;
    const unsigned dirs = feasible_directions(before, r);
    if (dirs != 0) f(index, before, dirs);
  }

  const Structure* structure_;
  StateLayout layout_;
  std::vector<TaskRule<W>> rules_;
  std::vector<UnitRules> units_;
  State complete_;
  int task_count_ = 0;
  int first_piece_bits_ = 0;  // the most bits a first piece (a rule that requires nothing) adds
  std::vector<int> reader_starts_;  // unit u's rules_reading: readers_[starts[u] .. starts[u + 1])
  std::vector<int> readers_;

  RuleKernel kernel_;
  std::vector<TetrahedronBlock> tetrahedron_blocks_;  // states of up to kKernelWords words
  std::vector<PentahedronBlock> pentahedron_blocks_;
  const kernel::Functions<W>* kernel_functions_ = nullptr;
  std::vector<int> kernel_rule_;    // rule index of each lane, tetrahedron blocks first
  std::vector<State> kernel_adds_;  // what each lane's rule adds
};

template <int W>
unsigned RuleTables<W>::attached_feasible_directions(const State& s, const TaskRule<W>& r) const {
  switch (r.role) {
    case TaskRole::Tetrahedron:
      if (!s.intersects(r.attach_any)) return 0;
      break;
    case TaskRole::PeripheralPentahedron:
    case TaskRole::FirstHalf:
      if (!s.shares_two(r.support)) return 0;
      break;
    case TaskRole::SecondHalf:
      break;
  }
  unsigned dirs = 0;
  for (int d = 0; d < r.direction_count; ++d) {
    if (!s.intersects(r.blocked[static_cast<std::size_t>(d)])) dirs |= 1u << d;
  }
  return dirs;
}

#define TRUSSPLAN_DECLARE_RULETABLES(W) extern template class RuleTables<W>;
TRUSSPLAN_FOR_EACH_WORD_COUNT(TRUSSPLAN_DECLARE_RULETABLES)
#undef TRUSSPLAN_DECLARE_RULETABLES

}  // namespace trussplan
