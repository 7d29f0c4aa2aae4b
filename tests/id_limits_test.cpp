// The tables that hand out 32-bit ids never wrap (issue 18): past its limit a table refuses the
// entry with std::length_error and keeps what it has, and the engine in front of it stops as out of
// memory first. The real limits (2^31 - 1 A* nodes, 2^32 - 1 states) take hours and tens of
// gigabytes to reach, so these set small ones, through the same parameter the engines pass on
// (Budget::max_ids). planner_test and repair_test stop the engines themselves this way.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <stdexcept>

#include "node_table.hpp"  // search/src
#include "trussplan/core/structure.hpp"
#include "trussplan/search/completion_oracle.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/state_graph.hpp"
#include "trussplan/search/state_set.hpp"

namespace trussplan {
namespace {

/// A distinct non-empty one-word state for each k.
Bits<1> state_number(std::uint64_t k) {
  Bits<1> s{};
  s.w[0] = k + 1;
  return s;
}

TEST(IdLimits, TheRegistryRefusesAStatePastItsLimitAndKeepsItsIds) {
  EXPECT_EQ(StateRegistry<1>{}.id_limit(), std::size_t{std::numeric_limits<std::uint32_t>::max()});
  StateRegistry<1> registry(100);
  for (std::uint64_t k = 0; k < 100; ++k)
    ASSERT_EQ(registry.intern(state_number(k)), k);
  EXPECT_THROW(registry.intern(state_number(100)), std::length_error);
  // A state it holds is still found; the refused one was not added.
  EXPECT_EQ(registry.intern(state_number(42)), 42u);
  EXPECT_EQ(registry.size(), 100u);
  EXPECT_EQ(registry.find(state_number(100)), StateRegistry<1>::kAbsent);
  for (std::uint64_t k = 0; k < 100; ++k) {
    EXPECT_EQ(registry.find(state_number(k)), k);
    EXPECT_EQ(registry.state(static_cast<std::uint32_t>(k)), state_number(k));
  }
}

// A budget poll must see the peak before it happens: the doubled hash table is allocated while
// the old one is still held, and nodes come in chunks of whole 2 MiB huge pages.
TEST(IdLimits, TheNodeTableForeseesItsPeakWhileGrowing) {
  using Table = detail::NodeTable<std::uint64_t>;
  Table table(0);  // 2^16 slots
  const std::size_t slots = std::size_t{1} << 16;
  const std::size_t chunk = std::size_t{2} << 20;  // 2^18 eight-byte nodes
  EXPECT_EQ(table.memory_bytes(), slots * sizeof(std::uint64_t));
  EXPECT_EQ(table.bytes_to_add(0), 0u);
  EXPECT_EQ(table.bytes_to_add(1), chunk);
  EXPECT_EQ(table.bytes_to_add(slots / 2), chunk);
  EXPECT_EQ(table.bytes_to_add(slots / 2 + 1), chunk + 2 * slots * sizeof(std::uint64_t));
  for (std::uint64_t key = 0; key < slots / 2; ++key)
    table.find_or_add(key * 0x9e3779b97f4a7c15ULL, key,
                      [&](Table::Id, std::uint64_t k) { return k == key; });
  const std::size_t before = table.memory_bytes();
  EXPECT_EQ(table.bytes_to_add(0), 0u);
  EXPECT_EQ(table.bytes_to_add(1), 2 * slots * sizeof(std::uint64_t));
  table.find_or_add(~std::uint64_t{0}, 7, [](Table::Id, std::uint64_t) { return false; });
  EXPECT_EQ(table.memory_bytes(), before + slots * sizeof(std::uint64_t));  // the old one freed
}

TEST(IdLimits, TheNodeTableRefusesANodePastItsLimitAndKeepsItsIds) {
  using Table = detail::NodeTable<std::uint64_t>;
  EXPECT_EQ(Table(0).id_limit(), std::size_t{std::numeric_limits<std::int32_t>::max()});
  Table table(0, 100);
  const auto same_as = [](std::uint64_t key) {
    return [key](Table::Id, const std::uint64_t& node) { return node == key; };
  };
  for (std::uint64_t k = 0; k < 100; ++k)
    ASSERT_EQ(table.find_or_add(k * 0x9e3779b97f4a7c15ULL, k, same_as(k)),
              std::make_pair(static_cast<Table::Id>(k), true));
  EXPECT_THROW(table.find_or_add(100 * 0x9e3779b97f4a7c15ULL, 100, same_as(100)),
               std::length_error);
  EXPECT_EQ(table.size(), 100u);
  for (std::uint64_t k = 0; k < 100; ++k) {
    EXPECT_EQ(table.find_or_add(k * 0x9e3779b97f4a7c15ULL, k, same_as(k)),
              std::make_pair(static_cast<Table::Id>(k), false));
    EXPECT_EQ(table[static_cast<Table::Id>(k)], k);
  }
}

TEST(IdLimits, TheAliveGraphStopsAsOutOfMemoryBeforeItsRegistryIsFull) {
  const Structure s = generate::parallelogram(3, 3);
  const RuleTables<1> rules(s);
  const LayeredStates<1> backward = enumerate_backward(rules, EnumerationOptions{});
  CompletionOracle<1> oracle(rules, backward);
  const AliveGraph<1> full = AliveGraph<1>::build(rules, oracle);
  ASSERT_EQ(full.status(), RunStatus::Complete);
  Budget budget;
  budget.max_ids = full.size() / 2;
  const AliveGraph<1> stopped = AliveGraph<1>::build(rules, oracle, std::nullopt, budget);
  EXPECT_EQ(stopped.status(), RunStatus::OutOfMemory);
  EXPECT_FALSE(stopped.feasible());
  // Just enough ids: complete, the same graph.
  budget.max_ids = full.size() + rules.rules().size();
  const AliveGraph<1> enough = AliveGraph<1>::build(rules, oracle, std::nullopt, budget);
  EXPECT_EQ(enough.status(), RunStatus::Complete);
  EXPECT_EQ(enough.size(), full.size());
  EXPECT_EQ(enough.goal(), full.goal());
}

}  // namespace
}  // namespace trussplan
