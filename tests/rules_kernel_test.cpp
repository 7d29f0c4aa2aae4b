// The vector rule kernel against the per-unit walk: the same successors and predecessors, with
// the same direction masks, at random reachable states of trusses of one to four state words,
// for the kernel of every instruction set this processor runs. States up to
// RuleTables::kKernelWords words run the kernel; the same structure's tables at 16 words run the
// walk.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <tuple>

#include "successor_frontier.hpp"  // search/src
#include "trussplan/core/structure.hpp"
#include "trussplan/search/rules.hpp"

namespace trussplan {
namespace {

constexpr int kWalkWords = 16;
static_assert(kWalkWords > RuleTables<kWalkWords>::kKernelWords);

template <int W>
Bits<kWalkWords> widen(const Bits<W>& s) {
  Bits<kWalkWords> out;
  for (int k = 0; k < W; ++k)
    out.w[static_cast<std::size_t>(k)] = s.w[static_cast<std::size_t>(k)];
  return out;
}

using Moves = std::vector<std::tuple<int, Bits<kWalkWords>, unsigned>>;

template <int W>
void expect_kernel_equals_walk(const Structure& s, RuleKernel instruction_set) {
  SCOPED_TRACE(s.name() + " on the " + to_string(instruction_set) + " kernel");
  const RuleTables<W> kernel(s, instruction_set);
  ASSERT_EQ(kernel.kernel(), instruction_set);
  const RuleTables<W> baseline(s, RuleKernel::Baseline);
  const RuleTables<kWalkWords> walk(s);
  std::mt19937_64 random(7);
  int states = 0;
  for (int run = 0; run < 60; ++run) {
    Bits<W> state{};
    while (true) {
      Moves a, b, c, d;
      kernel.for_each_successor(state, [&](int r, const Bits<W>& n, unsigned dirs) {
        a.emplace_back(r, widen(n), dirs);
      });
      walk.for_each_successor(widen(state), [&](int r, const Bits<kWalkWords>& n, unsigned dirs) {
        b.emplace_back(r, n, dirs);
      });
      kernel.for_each_predecessor(state, [&](int r, const Bits<W>& n, unsigned dirs) {
        c.emplace_back(r, widen(n), dirs);
      });
      walk.for_each_predecessor(widen(state), [&](int r, const Bits<kWalkWords>& n, unsigned dirs) {
        d.emplace_back(r, n, dirs);
      });
      const auto by_rule = [](const auto& x, const auto& y) {
        return std::get<0>(x) < std::get<0>(y);
      };
      // Engines see successors in the kernel's block order, and plans depend on it: every
      // instruction set gives the same order.
      Moves in_baseline_order;
      baseline.for_each_successor(state, [&](int r, const Bits<W>& n, unsigned dirs) {
        in_baseline_order.emplace_back(r, widen(n), dirs);
      });
      ASSERT_EQ(a, in_baseline_order);
      for (Moves* m : {&a, &b, &c, &d})
        std::sort(m->begin(), m->end(), by_rule);
      ASSERT_EQ(a, b);
      ASSERT_EQ(c, d);
      ++states;
      if (a.empty()) break;
      // Mostly forward, sometimes a removal, so that states off the usual paths are met too.
      if (!c.empty() && random() % 8 == 0) {
        const auto& back = c[random() % c.size()];
        for (int k = 0; k < W; ++k)
          state.w[k] = std::get<1>(back).w[k];
        continue;
      }
      const auto& next = a[random() % a.size()];
      for (int k = 0; k < W; ++k)
        state.w[k] = std::get<1>(next).w[k];
      if (state == kernel.complete_state()) break;
    }
  }
  EXPECT_GT(states, 1000);
}

TEST(RuleKernel, EqualsTheWalkOnOneToFourWordStates) {
  std::vector<int> widths;
  // Layouts of 3 words (the 3-ring hexagon) run 4-word tables on 3 of them (Blocks::words); the
  // 7x7 parallelogram's fills all 4.
  std::vector<int> layout_words;
  for (const Structure& s :
       {generate::hexagon(2), generate::parallelogram(4, 4), generate::parallelogram(5, 5),
        generate::hexagon(3), generate::hexagon(3, LargeFace::Bottom),
        generate::parallelogram(7, 7)}) {
    layout_words.push_back(StateLayout(s).word_count());
    dispatch_word_count(StateLayout(s).word_count(), [&](auto words) {
      constexpr int W = decltype(words)::value;
      for (RuleKernel k : kAllRuleKernels) {
        if (rule_kernel_supported(k)) expect_kernel_equals_walk<W>(s, k);
      }
      widths.push_back(W);
    });
  }
  for (int w : {1, 2, 4})
    EXPECT_NE(std::find(widths.begin(), widths.end(), w), widths.end()) << w << " words untested";
  for (int w : {3, 4}) {
    EXPECT_NE(std::find(layout_words.begin(), layout_words.end(), w), layout_words.end())
        << "no " << w << "-word layout";
  }
}

/// A dive's successors, kept up to date task by task (successor_frontier.hpp), against the walk
/// over every unit: the same tasks, directions and order at every state of random assemblies.
template <int W>
void expect_frontier_equals_walk(const Structure& s) {
  SCOPED_TRACE(s.name());
  using Steps = std::vector<std::tuple<int, Bits<W>, unsigned>>;
  const RuleTables<W> rules(s);
  std::mt19937_64 random(11);
  int states = 0;
  for (int run = 0; run < 40; ++run) {
    Steps first;
    rules.for_each_successor(
        Bits<W>{}, [&](int r, const Bits<W>& n, unsigned dirs) { first.emplace_back(r, n, dirs); });
    const int pick = std::get<0>(first[random() % first.size()]);
    detail::SuccessorFrontier<W> frontier(rules, rules.rule(pick).adds);
    while (true) {
      Steps kept, walked;
      frontier.for_each_successor(
          [&](int r, const Bits<W>& n, unsigned dirs) { kept.emplace_back(r, n, dirs); });
      rules.for_each_successor(frontier.state(), [&](int r, const Bits<W>& n, unsigned dirs) {
        walked.emplace_back(r, n, dirs);
      });
      ASSERT_EQ(kept, walked);
      ++states;
      if (kept.empty()) break;
      const auto& [rule, next, dirs] = kept[random() % kept.size()];
      frontier.install(rule, next);
    }
  }
  EXPECT_GT(states, 1000);
}

TEST(SuccessorFrontier, EqualsTheWalkAlongRandomAssemblies) {
  // Past RuleTables::kKernelWords the frontier keeps its own list; up to it, the kernel's walk.
  expect_frontier_equals_walk<8>(generate::hexagon(4));
  expect_frontier_equals_walk<16>(generate::parallelogram(12, 9));
  expect_frontier_equals_walk<16>(generate::hexagon(3));
  expect_frontier_equals_walk<4>(generate::hexagon(3));
}

}  // namespace
}  // namespace trussplan
