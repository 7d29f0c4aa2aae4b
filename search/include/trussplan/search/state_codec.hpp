// States held in as few words as the truss needs, for the stores that keep millions of them.
//
// The engines compute on Bits<W> (packed_state.hpp): W is a compiled width, the smallest of
// 1, 2, 4, ... 128 words that holds the layout, and an octahedron takes six bits there, one per
// face, so that the rules are masks. A stored state needs neither. An octahedron's six face bits
// take only eight values (empty, one of the six halves, full), so three bits hold it; every other
// unit keeps its one bit; and the words are as many as those bits need, a number chosen at run
// time. The 3-ring's 163 bits, four words in the engines, pack into 109 bits: two words. This is
// Fast Downward's idea of a state registry that packs each variable into the bits its values need.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "trussplan/core/structure.hpp"
#include "trussplan/search/packed_state.hpp"
#include "trussplan/search/rules.hpp"

namespace trussplan {

namespace detail {

/// The three-bit value of each six-bit face pattern: 0 empty, 1 + the apex slot of a half, 7
/// full. Patterns that no state holds map to 0; StateCodec::pack is given states only.
inline constexpr std::array<std::uint8_t, 64> kOctahedronValueOfFaces = [] {
  std::array<std::uint8_t, 64> table{};
  for (unsigned faces = 0; faces < 64; ++faces) {
    if (kApexSlotOfHalfCode[faces] >= 0) table[faces] = 1 + kApexSlotOfHalfCode[faces];
  }
  table[63] = 7;
  return table;
}();

/// The six-bit face pattern of each three-bit value.
inline constexpr std::array<std::uint8_t, 8> kFacesOfOctahedronValue = [] {
  std::array<std::uint8_t, 8> table{};
  for (unsigned faces = 0; faces < 64; ++faces) {
    if (kApexSlotOfHalfCode[faces] >= 0) table[1 + kApexSlotOfHalfCode[faces]] = faces;
  }
  table[7] = 63;
  return table;
}();

/// `count` (1 to 64) bits of `words` from bit `bit`.
inline std::uint64_t read_bits(const std::uint64_t* words, int bit, int count) {
  const int shift = bit & 63;
  std::uint64_t x = words[bit >> 6] >> shift;
  if (shift + count > 64) x |= words[(bit >> 6) + 1] << (64 - shift);
  return count == 64 ? x : x & ((std::uint64_t{1} << count) - 1);
}

/// ORs the low `count` (1 to 64) bits of `x`, the others clear, into `words` at bit `bit`.
inline void write_bits(std::uint64_t* words, int bit, std::uint64_t x, int count) {
  const int shift = bit & 63;
  words[bit >> 6] |= x << shift;
  if (shift + count > 64) words[(bit >> 6) + 1] |= x >> (64 - shift);
}

}  // namespace detail

/// Packs the states of one structure into `words()` words each, and back. Equal states pack to
/// equal words, so a store compares packed states as they are.
template <int W>
class StateCodec {
 public:
  StateCodec(const Structure& structure, const StateLayout& layout) {
    int singles = 0;
    int single_end = 0;
    single_begin_ = layout.bit_count();
    for (std::size_t k = 0; k < structure.units().size(); ++k) {
      const int offset = layout.offset(static_cast<UnitId>(k));
      if (structure.units()[k].kind == UnitKind::Octahedron) {
        octahedron_offsets_.push_back(offset);
      } else {
        ++singles;
        single_begin_ = std::min(single_begin_, offset);
        single_end = std::max(single_end, offset + 1);
      }
    }
    single_count_ = singles;
    if (singles > 0 && single_end - single_begin_ != singles)
      throw std::logic_error("StateCodec: the one-bit units' bits are not contiguous");
    const int bits = 3 * static_cast<int>(octahedron_offsets_.size()) + single_count_;
    words_ = std::max(1, (bits + 63) / 64);
  }

  explicit StateCodec(const RuleTables<W>& rules) : StateCodec(rules.structure(), rules.layout()) {}

  /// The words one packed state takes: at most W.
  int words() const { return words_; }

  /// `s` in words() words at `out`.
  void pack(const Bits<W>& s, std::uint64_t* out) const {
    for (int k = 0; k < words_; ++k)
      out[k] = 0;
    int at = 0;
    for (const int offset : octahedron_offsets_) {
      detail::write_bits(out, at, detail::kOctahedronValueOfFaces[s.field6(offset)], 3);
      at += 3;
    }
    copy_run(s.w.data(), single_begin_, out, at);
  }

  /// The state packed at `in`.
  Bits<W> unpack(const std::uint64_t* in) const {
    Bits<W> s;
    int at = 0;
    for (const int offset : octahedron_offsets_) {
      const auto value = static_cast<unsigned>(detail::read_bits(in, at, 3));
      detail::write_bits(s.w.data(), offset, detail::kFacesOfOctahedronValue[value], 6);
      at += 3;
    }
    copy_run(in, at, s.w.data(), single_begin_);
    return s;
  }

 private:
  /// Copies the single_count_ one-bit units' bits from bit `from` of `in` to bit `to` of `out`
  /// (whose bits there are clear).
  void copy_run(const std::uint64_t* in, int from, std::uint64_t* out, int to) const {
    for (int done = 0; done < single_count_; done += 64) {
      const int count = std::min(64, single_count_ - done);
      detail::write_bits(out, to + done, detail::read_bits(in, from + done, count), count);
    }
  }

  std::vector<int> octahedron_offsets_;  // each octahedron's first face bit, in packing order
  int single_begin_ = 0;                 // the one-bit units' bits are contiguous from here
  int single_count_ = 0;
  int words_ = 1;
};

}  // namespace trussplan
