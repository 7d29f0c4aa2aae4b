// The packed form the searches store their nodes' states in (state_codec.hpp,
// packed_state_store.hpp): every state a truss can be in comes back as it went in, distinct
// states pack to distinct words, and a 3-ring state takes two words, not the engines' four.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <random>
#include <set>
#include <vector>

#include "packed_state_store.hpp"  // search/src
#include "trussplan/core/structure.hpp"
#include "trussplan/io/truss_file.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/rules.hpp"
#include "trussplan/search/state_codec.hpp"

namespace trussplan {
namespace {

template <int W>
std::vector<std::uint64_t> packed(const StateCodec<W>& codec, const Bits<W>& s) {
  std::vector<std::uint64_t> words(static_cast<std::size_t>(codec.words()));
  codec.pack(s, words.data());
  return words;
}

/// Every completable state of `structure` packs and unpacks to itself, and no two pack alike.
template <int W>
void expect_every_completable_state_round_trips(const Structure& structure) {
  const RuleTables<W> rules(structure);
  ASSERT_LE(rules.layout().word_count(), W);
  const StateCodec<W> codec(rules);
  EXPECT_LE(codec.words(), rules.layout().word_count());
  const LayeredStates<W> states = enumerate_backward(rules, EnumerationOptions{});
  std::set<std::vector<std::uint64_t>> seen;
  std::size_t count = 0;
  for (const auto& layer : states.layers) {
    for (const Bits<W>& s : layer) {
      const std::vector<std::uint64_t> words = packed(codec, s);
      ASSERT_TRUE(codec.unpack(words.data()) == s);
      seen.insert(words);
      ++count;
    }
  }
  EXPECT_GT(count, 1u);
  EXPECT_EQ(seen.size(), count);
}

TEST(StateCodec, EveryCompletableStateOfTheShippedAndSmallTrussesRoundTrips) {
  expect_every_completable_state_round_trips<1>(
      io::read_truss_file(std::filesystem::path(TRUSSPLAN_DATA_DIR) / "nasa-102.json"));
  expect_every_completable_state_round_trips<1>(generate::hexagon(1));
  expect_every_completable_state_round_trips<2>(generate::hexagon(2));
  expect_every_completable_state_round_trips<2>(generate::parallelogram(4, 4));
}

/// Random assemblies of the 3-ring, task by task: each state on the way round-trips, and the
/// packed words tell states apart exactly as the states do.
TEST(StateCodec, TheThreeRingPacksIntoTwoWordsAndBackAlongRandomAssemblies) {
  const Structure structure = generate::hexagon(3);
  const RuleTables<4> rules(structure);
  ASSERT_EQ(rules.layout().word_count(), 3);  // 163 bits
  const StateCodec<4> codec(rules);
  EXPECT_EQ(codec.words(), 2);  // 18 octahedra of 3 bits and 55 other units: 109 bits
  std::mt19937_64 random(5);
  std::set<std::vector<std::uint64_t>> packed_states;
  std::set<Bits<4>> states;
  for (int round = 0; round < 300; ++round) {
    Bits<4> s{};
    while (true) {
      std::vector<Bits<4>> next;
      rules.for_each_successor(s, [&](int, const Bits<4>& t, unsigned) { next.push_back(t); });
      if (next.empty()) break;
      s = next[random() % next.size()];
      const std::vector<std::uint64_t> words = packed(codec, s);
      ASSERT_TRUE(codec.unpack(words.data()) == s);
      packed_states.insert(words);
      states.insert(s);
    }
  }
  EXPECT_GT(states.size(), 5000u);
  EXPECT_EQ(packed_states.size(), states.size());
}

TEST(PackedStateStore, GivesBackEachStateByIdAndRecognisesOnlyItsOwn) {
  const Structure structure = generate::hexagon(2);
  const RuleTables<2> rules(structure);
  detail::PackedStateStore<2> store{StateCodec<2>(rules)};
  EXPECT_EQ(store.memory_bytes(), 0u);
  // Past one chunk (2^18 states of two words): the states of a walk, stored over and over.
  std::vector<Bits<2>> states;
  Bits<2> s{};
  while (true) {
    std::vector<Bits<2>> next;
    rules.for_each_successor(s, [&](int, const Bits<2>& t, unsigned) { next.push_back(t); });
    if (next.empty()) break;
    s = next.front();
    states.push_back(s);
  }
  ASSERT_EQ(store.words(), 1);
  ASSERT_EQ(store.chunk_states(), std::size_t{1} << 18);
  const std::size_t count = store.chunk_states() + 7;
  const std::size_t chunk_bytes = store.chunk_states() * 8;  // one 2 MiB huge page
  EXPECT_EQ(store.bytes_to_add(count), 2 * chunk_bytes);
  for (std::size_t k = 0; k < count; ++k) {
    store.stage(states[k % states.size()]);
    store.push_back_staged();
  }
  ASSERT_EQ(store.size(), count);
  EXPECT_EQ(store.memory_bytes(), 2 * chunk_bytes);
  for (std::size_t k : {std::size_t{0}, std::size_t{1}, count / 2, count - 1}) {
    EXPECT_TRUE(store[k] == states[k % states.size()]);
    store.stage(states[k % states.size()]);
    EXPECT_TRUE(store.holds_staged(k));
    store.stage(states[(k + 1) % states.size()]);
    EXPECT_FALSE(store.holds_staged(k));
  }
}

}  // namespace
}  // namespace trussplan
