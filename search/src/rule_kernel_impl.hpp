// The body of the rule kernel, compiled once per instruction set: rule_kernel_baseline.cpp,
// rule_kernel_avx2.cpp and rule_kernel_avx512.cpp each include it with their own -march and
// namespace (TRUSSPLAN_KERNEL_NAMESPACE), so that no inline function compiled for one set can be
// linked into another's callers. It uses nothing but GCC vector operations and intrinsics.
#pragma once

#include <immintrin.h>

#include "trussplan/search/rule_kernel.hpp"

#ifndef TRUSSPLAN_KERNEL_NAMESPACE
#error "define TRUSSPLAN_KERNEL_NAMESPACE before including rule_kernel_impl.hpp"
#endif

namespace trussplan::kernel::TRUSSPLAN_KERNEL_NAMESPACE {
namespace {

// The widest vector the target has. GCC splits a wider generic vector into pieces, but not every
// operation: comparisons of 512-bit vectors on an AVX2 target went lane by lane through scalar
// code, five times slower. So each block's eight lanes are evaluated in pieces of this width.
#if defined(__AVX512F__)
using Vector = Lanes;
#elif defined(__AVX2__)
using Vector = std::uint64_t __attribute__((vector_size(32)));
#else
using Vector = std::uint64_t __attribute__((vector_size(16)));
#endif
constexpr int kPieces = sizeof(Lanes) / sizeof(Vector);
constexpr int kPieceLanes = kLanes / kPieces;

/// Loads and stores that assume no more than 8-byte alignment: a vector type's alignment is the
/// target's (16 bytes without AVX), so the blocks' memory is 64-byte aligned only because the
/// block types say so, and the compiler must not assume more where it cannot see that.
using UnalignedVector = std::uint64_t __attribute__((vector_size(sizeof(Vector)), aligned(8)));

inline Vector piece(const Lanes& lanes, int k) {
  return reinterpret_cast<const UnalignedVector*>(&lanes)[k];
}

/// All-ones lanes where x is zero.
inline Vector is_zero(const Vector& x) {
#if defined(__AVX2__)
  return x == 0;
#else
  // SSE2 has no 64-bit compare: both 32-bit halves zero.
  using Halves = std::uint32_t __attribute__((vector_size(16)));
  const Halves h = reinterpret_cast<Halves>(x) == 0;
  return reinterpret_cast<Vector>(h & __builtin_shufflevector(h, h, 1, 0, 3, 2));
#endif
}
inline Vector is_nonzero(const Vector& x) {
  return ~is_zero(x);
}

/// Bit k set when lane k of the piece is non-zero; every lane below 2^63 (a direction mask), so
/// that without AVX-512 the sign of its negation says so: one operation, not a comparison and
/// its negation.
inline unsigned nonzero_lanes(const Vector& v) {
#if defined(__AVX512F__)
  return _mm512_test_epi64_mask(reinterpret_cast<__m512i>(v), reinterpret_cast<__m512i>(v));
#elif defined(__AVX2__)
  return static_cast<unsigned>(_mm256_movemask_pd(reinterpret_cast<__m256d>(Vector{} - v)));
#else
  return static_cast<unsigned>(_mm_movemask_pd(reinterpret_cast<__m128d>(Vector{} - v)));
#endif
}

// Comparisons give all-ones lanes for true. The removal form asks whether the rule installed
// its piece last: the unit must hold what the rule adds, and attachment, support and clearance
// are tested in `s` itself, which is the same as testing them in the state before (none of those
// masks contains the rule's own unit). `s` holds each state word broadcast to every lane; each
// test ORs its words together before comparing. Only the first kWords words are read (the
// layout's: Blocks::words).
template <int W, int kWords, bool kRemoval>
inline Vector evaluate(const TetrahedronBlock<W>& b, int p, const Vector (&s)[W]) {
  const Vector one = Vector{} + 1;
  Vector own{}, attach{};
  Vector blocked[6] = {};
  for (int k = 0; k < kWords; ++k) {
    own |= s[k] & piece(b.unit_mask[k], p);
    attach |= s[k] & piece(b.attach[k], p);
    for (int d = 0; d < 6; ++d)
      blocked[d] |= s[k] & piece(b.blocked[d][k], p);
  }
  const Vector ok = (kRemoval ? is_nonzero(own) : is_zero(own)) & is_nonzero(attach);
  Vector dirs{};
  for (int d = 0; d < 6; ++d)
    dirs |= is_zero(blocked[d]) & (one << d);
  return dirs & ok;
}

template <int W, int kWords, bool kRemoval>
inline Vector evaluate(const PentahedronBlock<W>& b, int p, const Vector (&s)[W]) {
  // Two support bits or more: two in the OR of the words, or one place set in two words (which
  // the OR merges). One test for both, rather than one per word; and the unit and clearance are
  // one test too (PentahedronBlock::tested).
  Vector any{}, collide{}, mismatch{};
  for (int k = 0; k < kWords; ++k) {
    const Vector x = s[k] & piece(b.support[k], p);
    collide |= any & x;
    any |= x;
    mismatch |=
        (s[k] & piece(b.tested[k], p)) ^ piece(kRemoval ? b.required_after[k] : b.required[k], p);
  }
  const Vector unsupported = is_zero((any & (any - 1)) | collide) & piece(b.needs_support, p);
  return is_zero(mismatch) & ~unsupported & 1;
}

template <int W, int kWords, bool kRemoval, typename Block>
inline void evaluate_block(const Block& b, const Vector (&s)[W], Lanes& dirs, std::uint64_t* live,
                           std::size_t block) {
  unsigned mask = 0;
  for (int p = 0; p < kPieces; ++p) {
    const Vector d = evaluate<W, kWords, kRemoval>(b, p, s);
    reinterpret_cast<UnalignedVector*>(&dirs)[p] = d;
    mask |= nonzero_lanes(d) << (p * kPieceLanes);
  }
  live[block / 8] |= std::uint64_t{mask} << (8 * (block % 8));
}

/// Evaluates the blocks on the first kWords words of the state, or on fewer where the layout
/// has fewer (the 3-ring hexagon's 167 bits in a 4-word table): a word no rule uses costs every
/// block a load and an operation or two per mask and piece, and changes nothing. Compiled for
/// every word count above W / 2, the only layouts dispatch_word_count gives a W-word table.
template <int W, bool kRemoval, int kWords = W>
void evaluate_blocks(const Blocks<W>& blocks, const Bits<W>& s, Lanes* dirs, std::uint64_t* live) {
  if constexpr (kWords - 1 > W / 2) {
    if (blocks.words < kWords) {
      evaluate_blocks<W, kRemoval, kWords - 1>(blocks, s, dirs, live);
      return;
    }
  }
  // The words through a plain pointer: std::array's operator[] is an inline function, and a copy
  // of it compiled here must not be what the rest of the program links.
  const std::uint64_t* words = reinterpret_cast<const std::uint64_t*>(&s);
  Vector state[W];
  for (int k = 0; k < kWords; ++k)
    state[k] = Vector{} + words[k];
  std::size_t block = 0;
  for (std::size_t t = 0; t < blocks.tetrahedron_count; ++t, ++block)
    evaluate_block<W, kWords, kRemoval>(blocks.tetrahedra[t], state, dirs[block], live, block);
  for (std::size_t p = 0; p < blocks.pentahedron_count; ++p, ++block)
    evaluate_block<W, kWords, kRemoval>(blocks.pentahedra[p], state, dirs[block], live, block);
}

}  // namespace

template <int W>
const Functions<W>& functions() {
  static constexpr Functions<W> kFunctions{&evaluate_blocks<W, false>, &evaluate_blocks<W, true>};
  return kFunctions;
}

template const Functions<1>& functions<1>();
template const Functions<2>& functions<2>();
template const Functions<3>& functions<3>();
template const Functions<4>& functions<4>();

}  // namespace trussplan::kernel::TRUSSPLAN_KERNEL_NAMESPACE
