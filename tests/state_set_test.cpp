// The flat state memo the cost model keeps its per-state inertias and deflections in: a value
// per state, the first one recorded kept, the empty state a state like any other, and its memory
// counted as it grows (the engines' budgets read memory_bytes).
#include <gtest/gtest.h>

#include <cstdint>

#include "trussplan/search/state_set.hpp"

namespace trussplan {
namespace {

Bits<2> two_word_state(std::uint64_t k) {
  Bits<2> s{};
  s.w[0] = k * 0x9E3779B97F4A7C15ull;
  s.w[1] = k;
  return s;
}

TEST(FlatStateMemo, FindsWhatWasRecordedAndNothingElse) {
  FlatStateMemo<2, double> memo;
  EXPECT_EQ(memo.find(two_word_state(0)), nullptr);  // the empty state, before it is recorded
  for (std::uint64_t k = 0; k < 5000; ++k)
    memo.insert(two_word_state(k), 0.5 * static_cast<double>(k));
  ASSERT_EQ(memo.size(), 5000u);
  for (std::uint64_t k = 0; k < 5000; ++k) {
    const double* value = memo.find(two_word_state(k));
    ASSERT_NE(value, nullptr) << k;
    EXPECT_EQ(*value, 0.5 * static_cast<double>(k));
  }
  EXPECT_EQ(memo.find(two_word_state(5000)), nullptr);
}

TEST(FlatStateMemo, KeepsTheFirstValueOfAState) {
  FlatStateMemo<1, double> memo;
  Bits<1> s{};
  s.set(3);
  memo.insert(s, 1.0);
  memo.insert(s, 2.0);
  EXPECT_EQ(memo.size(), 1u);
  EXPECT_EQ(*memo.find(s), 1.0);
}

TEST(FlatStateMemo, CountsItsMemoryAsItGrows) {
  FlatStateMemo<1, double> memo;
  const std::size_t empty = memo.memory_bytes();
  Bits<1> s{};
  for (int bit = 0; bit < 64; ++bit) {
    s.set(bit);
    memo.insert(s, bit);
  }
  // Each entry holds a state, a value and at least two table slots.
  EXPECT_GE(memo.memory_bytes() - empty, 64 * (sizeof(Bits<1>) + sizeof(double) + 8));
}

}  // namespace
}  // namespace trussplan
