#include <gtest/gtest.h>

#include "trussplan/core/structure.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/state_graph.hpp"

namespace trussplan {
namespace {

struct Counts {
  std::uint64_t reachable;
  std::uint64_t alive;
  std::string sequences;
};

Counts count_all(const Structure& s, int threads = 1) {
  return dispatch_word_count(StateLayout(s).word_count(), [&](auto w) {
    constexpr int W = decltype(w)::value;
    const RuleTables<W> rules(s);
    EnumerationOptions options;
    options.threads = threads;
    const EnumerationSummary forward = enumerate_forward(rules, options);
    const LayeredStates<W> backward = enumerate_backward(rules, options);
    const AliveGraph<W> alive = AliveGraph<W>::build(rules, backward);
    return Counts{forward.total_states(), alive.size(), alive.count_sequences().str()};
  });
}

TEST(Enumerate, OneRingHexagonReferenceNumbers) {
  const Counts c = count_all(generate::hexagon(1));
  EXPECT_EQ(c.reachable, 45u);
  EXPECT_EQ(c.alive, 41u);
  EXPECT_EQ(c.reachable - c.alive, 4u);
  EXPECT_EQ(c.sequences, "120");
}

TEST(Enumerate, RhombusReferenceNumbers) {
  const Counts c = count_all(generate::parallelogram(3, 3));
  EXPECT_EQ(c.reachable, 112u);
  EXPECT_EQ(c.alive, 105u);
  EXPECT_EQ(c.sequences, "4040");
}

}  // namespace
}  // namespace trussplan
