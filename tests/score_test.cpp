// The assemblability score (docs/scoring.md) against an independent walk over AssemblyReplay,
// and the properties the documentation promises: 0 exactly when no complete assembly exists, 1
// exactly when no reachable state is a dead end, the mean of the per-first-piece scores (so
// monotone in each of them) and never above the assemblable first-piece fraction.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "test_files.hpp"
#include "trussplan/core/structure.hpp"
#include "trussplan/io/truss_file.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/reference_rules.hpp"
#include "trussplan/search/score.hpp"
#include "trussplan/search/state_graph.hpp"

namespace trussplan {
namespace {

/// The probability that uniformly random feasible pieces complete the truss, by recursion over
/// AssemblyReplay states (memoised by key): no rule tables, no alive graph.
class RandomWalk {
 public:
  explicit RandomWalk(const Structure& s) : s_(s), replay_(s) {}
  double run(PieceId first = kNone) {
    memo_.clear();
    if (first == kNone) return probability();
    replay_.install(first);
    const double p = probability();
    replay_.remove(first);
    return p;
  }

 private:
  double probability() {
    if (replay_.complete()) return 1.0;
    const auto it = memo_.find(replay_.key());
    if (it != memo_.end()) return it->second;
    int feasible = 0;
    double sum = 0.0;
    for (PieceId p = 0; p < static_cast<PieceId>(s_.pieces().size()); ++p) {
      if (!replay_.check(p).feasible()) continue;
      ++feasible;
      replay_.install(p);
      sum += probability();
      replay_.remove(p);
    }
    const double value = feasible == 0 ? 0.0 : sum / feasible;
    memo_.emplace(replay_.key(), value);
    return value;
  }

  const Structure& s_;
  AssemblyReplay replay_;
  std::map<std::string, double> memo_;
};

CandidateScore score(const Structure& s, std::optional<PieceId> first = std::nullopt,
                     bool dead_ends = true) {
  const CostEvaluator costs(s, default_facility());
  ScoreOptions options;
  options.terms = {CostTerm::Rotation};
  options.first_piece = first;
  options.dead_ends = dead_ends;
  return score_candidate(costs, options);
}

std::vector<Structure> small_family() {
  std::vector<Structure> out;
  out.push_back(io::read_truss_file(test::kDataDir / "hexagon-1.json"));
  out.push_back(io::read_truss_file(test::kDataDir / "rhombus-3x3.json"));
  out.push_back(generate::parallelogram(2, 3));
  out.push_back(generate::parallelogram(2, 4));  // not assemblable
  out.push_back(generate::triangle(3));
  out.push_back(generate::trimmed_hexagon(1, 1));
  out.push_back(generate::trimmed_hexagon(1, 2));  // one unit: no dead end
  for (std::uint64_t seed = 1; seed <= 4; ++seed)
    out.push_back(generate::random_hexagon_subset(2, 6, seed));
  return out;
}

TEST(Score, EqualsTheIndependentRandomWalk) {
  for (const Structure& s : small_family()) {
    const CandidateScore r = score(s);
    ASSERT_EQ(r.status, RunStatus::Complete) << s.name();
    EXPECT_NEAR(*r.score, RandomWalk(s).run(), 1e-12) << s.name();
  }
}

TEST(Score, IsZeroExactlyWhenNotAssemblableAndOneExactlyWithoutDeadEnds) {
  int zero = 0;
  int one = 0;
  for (const Structure& s : small_family()) {
    const CandidateScore r = score(s);
    SCOPED_TRACE(s.name());
    EXPECT_EQ(*r.score == 0.0, !*r.assemblable);
    EXPECT_EQ(*r.score == 1.0, *r.dead_ends == 0);
    EXPECT_EQ(*r.assemblable, *r.complete_sequences != "0");
    EXPECT_EQ(*r.assemblable, *r.assemblable_first_pieces > 0);
    EXPECT_EQ(*r.assemblable, std::isfinite(*r.optimum[index_of(CostTerm::Rotation)]));
    zero += *r.score == 0.0;
    one += *r.score == 1.0;
  }
  // The family has both ends, so neither equivalence holds vacuously.
  EXPECT_GE(zero, 2);
  EXPECT_GE(one, 1);
}

TEST(Score, IsTheMeanOfThePerFirstPieceScoresAndAtMostTheAssemblableFraction) {
  for (const Structure& s : small_family()) {
    SCOPED_TRACE(s.name());
    const CandidateScore all = score(s, std::nullopt, false);
    double sum = 0.0;
    std::uint64_t first_pieces = 0;
    std::uint64_t assemblable = 0;
    for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
      if (!AssemblyReplay(s).check(p).feasible()) continue;  // not installable first
      const CandidateScore one = score(s, p, false);
      EXPECT_NEAR(*one.score, RandomWalk(s).run(p), 1e-12);
      sum += *one.score;
      ++first_pieces;
      assemblable += *one.assemblable ? 1 : 0;
      // Monotone in each first piece: the mean moves with every one of them.
      EXPECT_LE(*one.score, 1.0);
    }
    EXPECT_EQ(*all.first_pieces, first_pieces);
    EXPECT_EQ(*all.assemblable_first_pieces, assemblable);
    EXPECT_NEAR(*all.score, sum / static_cast<double>(first_pieces), 1e-12);
    EXPECT_LE(*all.score,
              static_cast<double>(assemblable) / static_cast<double>(first_pieces) + 1e-12);
  }
}

TEST(Score, CountsAgreeWithTheEnumerationOfTheNasaTrussFamily) {
  // trimmed:2:3, 25 tasks: every count is the enumerator's (tested elsewhere against brute
  // force); here the score's bookkeeping of them: dead ends = reachable - alive.
  const CandidateScore r = score(generate::trimmed_hexagon(2, 3));
  ASSERT_EQ(r.status, RunStatus::Complete);
  EXPECT_EQ(*r.dead_ends + *r.alive_states, *r.reachable_states);
  EXPECT_NEAR(*r.dead_end_fraction,
              static_cast<double>(*r.dead_ends) / static_cast<double>(*r.reachable_states), 1e-15);
  EXPECT_GT(*r.score, 0.0);
  EXPECT_LT(*r.score, 1.0);
}

TEST(Score, PastOneStateWordComesFromCanonicalStatesAndEqualsTheWalkAndTheFullSetCounts) {
  // 25 units of the 3-ring, 35 tasks in two state words: the canonical path, as on the 3-ring.
  const Structure s = generate::random_hexagon_subset(3, 25, 2);
  ASSERT_EQ(StateLayout(s).word_count(), 2);
  const CandidateScore r = score(s);
  ASSERT_EQ(r.status, RunStatus::Complete);
  EXPECT_NEAR(*r.score, RandomWalk(s).run(), 1e-12);
  EXPECT_GT(*r.score, 0.0);
  // The full-set engines at the same width: the whole backward set, the alive graph and the
  // forward pass.
  const RuleTables<2> rules(s);
  const LayeredStates<2> backward = enumerate_backward(rules, {});
  const AliveGraph<2> alive = AliveGraph<2>::build(rules, backward, std::nullopt);
  EXPECT_EQ(*r.alive_states, alive.size());
  EXPECT_EQ(*r.reachable_states, enumerate_forward(rules, {}).total_states());
  EXPECT_EQ(*r.dead_ends, *r.reachable_states - *r.alive_states);
  EXPECT_GT(*r.dead_ends, 0u);
  EXPECT_EQ(*r.complete_sequences, alive.count_sequences().str());
  EXPECT_EQ(*r.assemblable_first_pieces, alive.layer_begin(2) - alive.layer_begin(1));
  // From one assemblable first piece the walk starts with it.
  const Bits<2> first_state = alive.state(alive.layer_begin(1));
  PieceId first = kNone;
  rules.for_each_successor(Bits<2>{}, [&](int rule, const Bits<2>& next, unsigned) {
    if (next == first_state) first = rules.rule(rule).piece;
  });
  ASSERT_NE(first, kNone);
  const CandidateScore one = score(s, first, false);
  ASSERT_EQ(one.status, RunStatus::Complete);
  EXPECT_NEAR(*one.score, RandomWalk(s).run(first), 1e-12);
  EXPECT_FALSE(one.dead_ends.has_value());  // not asked for
}

TEST(Score, PastOneStateWordTheCountsShareTheTimeAndTheOptimaRunAfterThem) {
  // The 3-ring's counts take minutes; in their share of 6 s (3 s) they stop, and the rotation
  // optimum (a fraction of a second) is still proven in the share left.
  const Structure s = generate::hexagon(3);
  const CostEvaluator costs(s, default_facility());
  ScoreOptions options;
  options.terms = {CostTerm::Rotation};
  options.budget.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(6);
  const CandidateScore r = score_candidate(costs, options);
  EXPECT_EQ(r.status, RunStatus::OutOfTime);
  EXPECT_EQ(r.stopped_in, "counts (the backward pass)");
  EXPECT_FALSE(r.score.has_value());
  EXPECT_FALSE(r.complete_sequences.has_value());
  EXPECT_EQ(*r.assemblable_first_pieces, 117u);
  EXPECT_EQ(*r.first_pieces, 163u);
  EXPECT_EQ(*r.optimum[index_of(CostTerm::Rotation)], 240.0);
}

TEST(Score, ATimeBudgetStopsACandidateAndSaysWhere) {
  const Structure s = io::read_truss_file(test::kDataDir / "nasa-102.json");
  const CostEvaluator costs(s, default_facility());
  ScoreOptions options;
  options.budget.deadline = std::chrono::steady_clock::now();
  const CandidateScore r = score_candidate(costs, options);
  EXPECT_EQ(r.status, RunStatus::OutOfTime);
  EXPECT_EQ(r.stopped_in, "backward pass");
  EXPECT_FALSE(r.score.has_value());
  ScoreOptions memory;
  memory.budget.max_memory_bytes = 1 << 20;
  const CandidateScore m = score_candidate(costs, memory);
  EXPECT_EQ(m.status, RunStatus::OutOfMemory);
}

}  // namespace
}  // namespace trussplan
