// Packed states' bit counts against std::popcount, and the flat state memo the cost model keeps
// its per-state inertias and deflections in: a value per state, the first one recorded kept, the
// empty state a state like any other, and its memory counted as it grows (the engines' budgets
// read memory_bytes).
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>
#include <vector>

#include "trussplan/search/state_set.hpp"

namespace trussplan {
namespace {

Bits<2> two_word_state(std::uint64_t k) {
  Bits<2> s{};
  s.w[0] = k * 0x9E3779B97F4A7C15ull;
  s.w[1] = k;
  return s;
}

TEST(Bits, CountsAsStdPopcountDoes) {
  std::mt19937_64 random(13);
  for (int round = 0; round < 2000; ++round) {
    Bits<4> a{};
    Bits<4> b{};
    int common = 0;
    for (int k = 0; k < 4; ++k) {
      // Sparse words as often as dense ones: the support tests see one or two common bits.
      a.w[k] = round % 2 ? random() : random() & random() & random() & random();
      b.w[k] = round % 3 ? random() : random() & random() & random();
      common += std::popcount(a.w[k] & b.w[k]);
    }
    ASSERT_EQ(a.count_common(b), common);
    ASSERT_EQ(a.shares_two(b), common >= 2) << round;
    ASSERT_EQ(bit_count(a.w[0]), std::popcount(a.w[0]));
  }
  EXPECT_EQ(bit_count(~std::uint64_t{0}), 64);
  EXPECT_EQ(bit_count(0), 0);
}

TEST(Bits, VisitsTheBitsSetInIncreasingOrderAsTestingEachDoes) {
  std::mt19937_64 random(29);
  for (int round = 0; round < 200; ++round) {
    Bits<4> a{};
    for (int k = 0; k < 4; ++k)
      a.w[k] = round % 2 ? random() : random() & random() & random();
    std::vector<int> visited;
    a.for_each_set([&](int bit) { visited.push_back(bit); });
    std::vector<int> tested;
    for (int bit = 0; bit < 256; ++bit) {
      if (a.test(bit)) tested.push_back(bit);
    }
    ASSERT_EQ(visited, tested) << round;
  }
}

TEST(Bits, SharesTwoAcrossWordsAndWithinOne) {
  Bits<2> a{};
  Bits<2> b{};
  a.set(3);
  b.set(3);
  EXPECT_FALSE(a.shares_two(b));  // one common bit
  a.set(70);
  b.set(70);
  EXPECT_TRUE(a.shares_two(b));  // one in each word
  a.reset(70);
  a.set(5);
  b.set(5);
  EXPECT_TRUE(a.shares_two(b));  // two in the first word
  b.reset(3);
  b.reset(5);
  EXPECT_FALSE(a.shares_two(b));  // b's only bit left is 70, which a no longer has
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
