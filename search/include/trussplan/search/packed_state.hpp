// Assembly states as packed bitsets.
//
// Encoding (see StateLayout): every tetrahedron and every peripheral pentahedron has one bit,
// set when it is installed. Every octahedron has six bits, one per lateral face (by hour index),
// set when an installed piece holds that face: empty = 000000, half P_m = the three faces
// m-2, m, m+2, full = 111111. The six half states are distinct and a full octahedron is one
// value whichever split built it, so equal states have equal bits and no canonicalisation is
// needed. A unit's cell is occupied exactly when any of its bits is set, so the clearance rule
// and the attachment rules are masks over these same bits (search/rules.hpp).
//
// Bits<W> holds W 64-bit words; the engines are templates on W and `dispatch_word_count`
// picks the smallest supported W for a structure (the 102-strut truss needs 61 bits: one word).
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace trussplan {

/// The set bits of a word: std::popcount where the target has the instruction, else a
/// branch-free count inline. The portable build's baseline is x86-64 without POPCNT, where GCC
/// turns std::popcount into a call to __popcountdi2: 16 % of a 6-ring plan's time.
constexpr int bit_count(std::uint64_t x) {
#if defined(__POPCNT__) || !defined(__x86_64__)
  return std::popcount(x);
#else
  x = x - ((x >> 1) & 0x5555555555555555ULL);
  x = (x & 0x3333333333333333ULL) + ((x >> 2) & 0x3333333333333333ULL);
  x = (x + (x >> 4)) & 0x0f0f0f0f0f0f0f0fULL;
  return static_cast<int>((x * 0x0101010101010101ULL) >> 56);
#endif
}

template <int W>
struct Bits {
  static constexpr int kWords = W;
  std::array<std::uint64_t, W> w{};

  constexpr bool any() const {
    std::uint64_t acc = 0;
    for (int k = 0; k < W; ++k)
      acc |= w[k];
    return acc != 0;
  }
  constexpr bool none() const { return !any(); }
  constexpr bool intersects(const Bits& o) const {
    std::uint64_t acc = 0;
    for (int k = 0; k < W; ++k)
      acc |= w[k] & o.w[k];
    return acc != 0;
  }
  constexpr int count() const {
    int n = 0;
    for (int k = 0; k < W; ++k)
      n += bit_count(w[k]);
    return n;
  }
  constexpr int count_common(const Bits& o) const {
    int n = 0;
    for (int k = 0; k < W; ++k)
      n += bit_count(w[k] & o.w[k]);
    return n;
  }
  /// count_common(o) >= 2 without counting: a word with two common bits, or two words with one.
  /// The attachment rules ask it of every support test.
  constexpr bool shares_two(const Bits& o) const {
    std::uint64_t two = 0;   // a word so far with two common bits, or a second word with one
    std::uint64_t seen = 0;  // the common bits of the words so far
    for (int k = 0; k < W; ++k) {
      const std::uint64_t x = w[k] & o.w[k];
      two |= (x & (x - 1)) | (seen != 0 ? x : 0);
      seen |= x;
    }
    return two != 0;
  }
  constexpr bool test(int bit) const { return (w[bit >> 6] >> (bit & 63)) & 1u; }
  constexpr void set(int bit) { w[bit >> 6] |= std::uint64_t{1} << (bit & 63); }
  constexpr void reset(int bit) { w[bit >> 6] &= ~(std::uint64_t{1} << (bit & 63)); }
  /// f(bit) for each bit set, in increasing order, a word at a time (testing each of the 8,192
  /// bits of the 18-ring's masks one by one was a second of its setup).
  template <typename F>
  constexpr void for_each_set(F&& f) const {
    for (int k = 0; k < W; ++k) {
      for (std::uint64_t b = w[k]; b != 0; b &= b - 1)
        f(64 * k + std::countr_zero(b));
    }
  }
  /// Six bits starting at `bit` (never straddling a word: the layout aligns them).
  constexpr unsigned field6(int bit) const {
    return static_cast<unsigned>((w[bit >> 6] >> (bit & 63)) & 63u);
  }

  constexpr Bits operator&(const Bits& o) const {
    Bits r;
    for (int k = 0; k < W; ++k)
      r.w[k] = w[k] & o.w[k];
    return r;
  }
  constexpr Bits operator|(const Bits& o) const {
    Bits r;
    for (int k = 0; k < W; ++k)
      r.w[k] = w[k] | o.w[k];
    return r;
  }
  constexpr Bits operator^(const Bits& o) const {
    Bits r;
    for (int k = 0; k < W; ++k)
      r.w[k] = w[k] ^ o.w[k];
    return r;
  }
  constexpr Bits& operator|=(const Bits& o) {
    for (int k = 0; k < W; ++k)
      w[k] |= o.w[k];
    return *this;
  }
  // Written out: the defaulted comparison of std::array compiles to a memcmp call.
  friend constexpr bool operator==(const Bits& a, const Bits& b) {
    std::uint64_t diff = 0;
    for (int k = 0; k < W; ++k)
      diff |= a.w[k] ^ b.w[k];
    return diff == 0;
  }
  /// An arbitrary total order (word-wise), for sorting and determinism.
  friend constexpr bool operator<(const Bits& a, const Bits& b) {
    for (int k = W - 1; k >= 0; --k) {
      if (a.w[k] != b.w[k]) return a.w[k] < b.w[k];
    }
    return false;
  }

  /// A well-mixed 64-bit hash (splitmix64 finaliser over the words).
  constexpr std::uint64_t hash() const {
    std::uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (int k = 0; k < W; ++k) {
      std::uint64_t z = w[k] + h;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      h = z ^ (z >> 31);
    }
    return h;
  }
};

/// Largest number of words supported: 16,384 bits. The 25-ring hexagon (15,296 bits) fits, the
/// 26-ring needs 16,576; the 10-ring (2,670 struts), 2,368.
inline constexpr int kMaxStateWords = 256;

/// Applies X(W) to every supported word count: the one list for the explicit instantiations of
/// the engines. dispatch_word_count below picks among exactly these.
#define TRUSSPLAN_FOR_EACH_WORD_COUNT(X) X(1) X(2) X(4) X(8) X(16) X(32) X(64) X(128) X(256)

/// A structure whose packed state is wider than kMaxStateWords words: an input limit, not a bug.
class StateTooWide : public std::length_error {
 public:
  explicit StateTooWide(int words)
      : std::length_error("the truss is too large: its assembly state needs " +
                          std::to_string(words * 64) + " bits, more than the supported " +
                          std::to_string(kMaxStateWords * 64) +
                          " (one bit per tetrahedron and pentahedron, six per octahedron)") {}
};

/// Calls f(std::integral_constant<int, W>{}) with the smallest supported W >= words.
template <typename F>
decltype(auto) dispatch_word_count(int words, F&& f) {
  if (words <= 1) return f(std::integral_constant<int, 1>{});
  if (words <= 2) return f(std::integral_constant<int, 2>{});
  if (words <= 4) return f(std::integral_constant<int, 4>{});
  if (words <= 8) return f(std::integral_constant<int, 8>{});
  if (words <= 16) return f(std::integral_constant<int, 16>{});
  if (words <= 32) return f(std::integral_constant<int, 32>{});
  if (words <= 64) return f(std::integral_constant<int, 64>{});
  if (words <= 128) return f(std::integral_constant<int, 128>{});
  if (words <= kMaxStateWords) return f(std::integral_constant<int, kMaxStateWords>{});
  throw StateTooWide(words);
}

}  // namespace trussplan
