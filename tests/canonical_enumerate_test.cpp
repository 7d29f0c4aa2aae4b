// Enumeration on canonical states (search/canonical_enumerate.hpp) against the direct engines:
// the backward set and the alive graph, state by state. Per layer, the orbit-weighted counts of
// completable and alive states and the paths into the alive states must equal the direct ones, on
// every shipped truss and on generated ones up to the 2-ring, and so must the reachable states
// and the score; a wrong orbit size, a wrong image or a canonical form that is not the least
// image changes them.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <random>
#include <string>
#include <string_view>

#include "test_files.hpp"
#include "trussplan/core/structure.hpp"
#include "trussplan/core/symmetry.hpp"
#include "trussplan/io/truss_file.hpp"
#include "trussplan/search/canonical_enumerate.hpp"
#include "trussplan/search/canonical_form.hpp"
#include "trussplan/search/reference_rules.hpp"
#include "trussplan/search/score.hpp"
#include "trussplan/search/state_graph.hpp"
#include "trussplan/search/state_symmetry.hpp"

namespace trussplan {
namespace {

using boost::multiprecision::cpp_int;

/// The direct counts per layer: the whole backward set and the alive graph.
struct DirectCounts {
  std::vector<std::uint64_t> completable;
  std::vector<std::uint64_t> alive;
  std::vector<cpp_int> alive_paths;  // paths from the empty state into the layer's alive states
  std::uint64_t alive_edges = 0;
  cpp_int sequences;
  std::vector<LayerCounts> reachable;  // the forward pass's layers
};

template <int W>
DirectCounts direct_counts(const RuleTables<W>& rules, std::optional<PieceId> first) {
  EnumerationOptions options;
  options.first_piece = first;
  const LayeredStates<W> backward = enumerate_backward(rules, options);
  const AliveGraph<W> alive = AliveGraph<W>::build(rules, backward, first);
  DirectCounts d;
  for (const auto& layer : backward.layers)
    d.completable.push_back(layer.size());
  const std::size_t layers = d.completable.size();
  d.alive.assign(layers, 0);
  d.alive_paths.assign(layers, 0);
  std::vector<cpp_int> paths(alive.size());
  if (alive.size() > 0) paths[alive.source()] = 1;
  for (std::size_t id = 0; id < alive.size(); ++id) {
    const auto i = static_cast<typename AliveGraph<W>::Id>(id);
    const auto k = static_cast<std::size_t>(alive.layer_of(i));
    ++d.alive[k];
    d.alive_paths[k] += paths[id];
    for (const auto& e : alive.out_edges(i))
      paths[e.target] += paths[id];
  }
  d.alive_edges = alive.edge_count();
  d.sequences = alive.count_sequences();
  d.reachable = enumerate_forward(rules, options).layers;
  return d;
}

template <int W>
void expect_canonical_counts_equal_direct(const Structure& s, std::optional<PieceId> first,
                                          int threads = 1) {
  const RuleTables<W> rules(s);
  const DirectCounts d = direct_counts(rules, first);
  EnumerationOptions options;
  options.first_piece = first;
  options.threads = threads;
  const std::vector<Symmetry> group = enumeration_symmetries(rules, first);
  CanonicalPasses passes;
  passes.reachable = true;
  const CanonicalEnumeration c = enumerate_canonical(rules, group, options, passes);
  ASSERT_EQ(c.status, RunStatus::Complete);
  ASSERT_TRUE(c.reachable_counted());
  EXPECT_EQ(c.symmetries, static_cast<int>(group.size()));
  ASSERT_EQ(c.completable.size(), d.completable.size());
  std::uint64_t canonical = 0;
  for (std::size_t k = 0; k < d.completable.size(); ++k) {
    SCOPED_TRACE("layer " + std::to_string(k));
    EXPECT_EQ(c.completable[k], d.completable[k]);
    EXPECT_EQ(c.alive[k], d.alive[k]);
    EXPECT_EQ(c.alive_paths[k], d.alive_paths[k]);
    canonical += c.canonical_completable[k].value();
  }
  EXPECT_EQ(c.alive_edges, d.alive_edges);
  EXPECT_EQ(c.sequences(), d.sequences);
  ASSERT_EQ(c.forward->layers.size(), d.reachable.size());
  for (std::size_t k = 0; k < d.reachable.size(); ++k) {
    SCOPED_TRACE("reachable layer " + std::to_string(k));
    EXPECT_EQ(c.forward->layers[k].states, d.reachable[k].states);
    EXPECT_EQ(c.forward->layers[k].edges, d.reachable[k].edges);
  }
  // Each orbit is stored once: at least a group's worth fewer states, but none lost.
  EXPECT_GE(canonical * group.size(), c.completable_states());
  EXPECT_LE(canonical, c.completable_states());
}

std::vector<Structure> shipped_and_generated() {
  std::vector<Structure> out;
  for (const auto& entry : std::filesystem::directory_iterator(test::kDataDir)) {
    if (entry.path().extension() == ".json") out.push_back(io::read_truss_file(entry.path()));
  }
  for (LargeFace face : {LargeFace::Top, LargeFace::Bottom}) {
    out.push_back(generate::hexagon(1, face));
    out.push_back(generate::hexagon(2, face));
    out.push_back(generate::parallelogram(3, 3, face));
    out.push_back(generate::parallelogram(2, 5, face));
    out.push_back(generate::triangle(3, face));
    out.push_back(generate::triangle(4, face));
  }
  out.push_back(generate::trimmed_hexagon(2, 1));
  out.push_back(generate::random_hexagon_subset(2, 20, 7));
  return out;
}

TEST(CanonicalEnumerate, OrbitWeightedCountsEqualTheDirectOnesPerLayer) {
  for (const Structure& s : shipped_and_generated()) {
    SCOPED_TRACE(s.name());
    dispatch_word_count(StateLayout(s).word_count(), [&](auto w) {
      expect_canonical_counts_equal_direct<decltype(w)::value>(s, std::nullopt);
    });
  }
}

TEST(CanonicalEnumerate, TheNasaTrussIsStoredInASixthOfTheStates) {
  const Structure s = generate::hexagon(2);
  const RuleTables<1> rules(s);
  const CanonicalEnumeration c =
      enumerate_canonical(rules, enumeration_symmetries(rules, std::nullopt), {});
  EXPECT_EQ(c.symmetries, 6);
  EXPECT_EQ(c.completable_states(), 449'703u);
  EXPECT_EQ(c.alive_states(), 239'958u);
  EXPECT_EQ(c.sequences(), cpp_int("381465599990283852926870400"));
  std::uint64_t stored = 0;
  for (const auto& n : c.canonical_completable)
    stored += *n;
  EXPECT_LT(stored, 449'703u / 5);
}

TEST(CanonicalEnumerate, FirstPiecesCanonicaliseByTheSymmetriesThatKeepThem) {
  for (const Structure& s : {generate::hexagon(1), generate::parallelogram(3, 3)}) {
    SCOPED_TRACE(s.name());
    for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
      SCOPED_TRACE(piece_label(s.piece(p)));
      expect_canonical_counts_equal_direct<1>(s, p);
    }
  }
}

TEST(CanonicalEnumerate, WiderStatesAndMoreThreadsGiveTheSameCounts) {
  // Four words are the 3-ring's (the vector kernel's widest); sixteen take the unit walk.
  expect_canonical_counts_equal_direct<4>(generate::hexagon(1), std::nullopt);
  expect_canonical_counts_equal_direct<16>(generate::parallelogram(3, 3), std::nullopt);
  expect_canonical_counts_equal_direct<1>(generate::triangle(4), std::nullopt, 2);
}

TEST(CanonicalEnumerate, TheIdentityAloneStoresEveryState) {
  const Structure s = generate::parallelogram(3, 3);
  const RuleTables<1> rules(s);
  const CanonicalEnumeration c = enumerate_canonical(rules, {vertical_symmetries(s).front()}, {});
  for (std::size_t k = 0; k < c.completable.size(); ++k)
    EXPECT_EQ(c.canonical_completable[k], c.completable[k]);
  EXPECT_EQ(c.sequences(), 4040);
}

TEST(CanonicalEnumerate, AStopReportsTheLayersTheBackwardPassFinished) {
  const Structure s = generate::hexagon(2);
  const RuleTables<1> rules(s);
  EnumerationOptions options;
  options.budget.deadline = std::chrono::steady_clock::now();
  const CanonicalEnumeration c =
      enumerate_canonical(rules, enumeration_symmetries(rules, std::nullopt), options);
  EXPECT_EQ(c.status, RunStatus::OutOfTime);
  EXPECT_EQ(c.stopped_in, "the backward pass");
  EXPECT_EQ(c.completable.back(), 1u);
  EXPECT_FALSE(c.completable.front().has_value());
  for (const auto& a : c.alive)
    EXPECT_FALSE(a.has_value());
  EXPECT_EQ(c.sequences(), 0);
}

/// Enumeration options whose run is asked to stop (through the budget's interrupt flag) when a
/// pass begins the phase of that name ("alive 3/7": the alive pass's step out of layer 3).
class StopAtPhase : public ProgressObserver {
 public:
  explicit StopAtPhase(std::string phase) : phase_(std::move(phase)) {
    options.budget.interrupt = &stop;
    options.progress = this;
  }
  void begin(std::string_view phase, std::uint64_t) override {
    if (phase == phase_) stop = true;
  }
  void advance(std::uint64_t) override {}
  void end() override {}

  std::atomic<bool> stop{false};
  EnumerationOptions options;

 private:
  std::string phase_;
};

TEST(CanonicalEnumerate, AStopInTheAlivePassReportsTheBackwardLayersAndTheAliveOnesBelow) {
  // Four state words, as the 3-ring has: the layout the canonical passes run on in the command.
  const Structure s = generate::hexagon(1);
  const RuleTables<4> rules(s);
  const std::vector<Symmetry> group = enumeration_symmetries(rules, std::nullopt);
  const CanonicalEnumeration whole = enumerate_canonical(rules, group, {});
  ASSERT_EQ(whole.status, RunStatus::Complete);
  const int tasks = rules.task_count();
  const int stop_at = 3;
  ASSERT_LT(stop_at, tasks);
  StopAtPhase stopping("alive " + std::to_string(stop_at) + "/" + std::to_string(tasks));
  const CanonicalEnumeration c = enumerate_canonical(rules, group, stopping.options);
  EXPECT_TRUE(stopping.stop.load());
  EXPECT_EQ(c.status, RunStatus::Interrupted);
  EXPECT_EQ(c.stopped_in, "the alive pass");
  EXPECT_FALSE(c.alive_counted());
  EXPECT_EQ(c.symmetries, whole.symmetries);
  // The backward pass finished: every layer, as the run that was not stopped counted it.
  ASSERT_EQ(c.completable.size(), whole.completable.size());
  for (std::size_t k = 0; k < c.completable.size(); ++k) {
    SCOPED_TRACE("layer " + std::to_string(k));
    ASSERT_TRUE(c.completable[k].has_value());
    EXPECT_EQ(c.completable[k], whole.completable[k]);
    EXPECT_EQ(c.canonical_completable[k], whole.canonical_completable[k]);
  }
  EXPECT_EQ(c.completable_states(), whole.completable_states());
  // The alive pass finished the layers up to the one it was leaving: those are the whole run's,
  // the ones above are not counted, nor the edges and sequences (0, as the header says).
  ASSERT_EQ(c.alive.size(), whole.alive.size());
  for (std::size_t k = 0; k < c.alive.size(); ++k) {
    SCOPED_TRACE("layer " + std::to_string(k));
    if (k <= static_cast<std::size_t>(stop_at)) {
      ASSERT_TRUE(c.alive[k].has_value());
      EXPECT_EQ(c.alive[k], whole.alive[k]);
      EXPECT_EQ(c.alive_paths[k], whole.alive_paths[k]);
    } else {
      EXPECT_FALSE(c.alive[k].has_value());
      EXPECT_FALSE(c.alive_paths[k].has_value());
    }
  }
  EXPECT_EQ(c.alive_edges, 0u);
  EXPECT_EQ(c.sequences(), 0);
  EXPECT_GT(whole.sequences(), 0);
}

TEST(CanonicalForm, ImagesAndNeighboursAgreeWithTheStateSymmetries) {
  const Structure s = generate::hexagon(2);
  const RuleTables<1> rules(s);
  const std::vector<Symmetry> group = vertical_symmetries(s);
  // With byte tables, and past their cap (the 18-ring's), bit by bit.
  const CanonicalForm<1> tables(rules, group);
  const CanonicalForm<1> bits(rules, group, 0);
  ASSERT_TRUE(tables.uses_byte_tables());
  ASSERT_FALSE(bits.uses_byte_tables());
  for (const CanonicalForm<1>* form_of : {&tables, &bits}) {
    const CanonicalForm<1>& form = *form_of;
    std::mt19937_64 random(13);
    for (int walk = 0; walk < 50; ++walk) {
      Bits<1> state;
      for (int step = 0; step < 30; ++step) {
        CanonicalForm<1>::Images images;
        form.images(state, images);
        Bits<1> least = state;
        int fixing = 0;
        for (std::size_t g = 0; g < group.size(); ++g) {
          const Bits<1> image = StateSymmetry<1>(rules, group[g]).image(state);
          EXPECT_EQ(images[g], image);
          if (image < least) least = image;
        }
        for (std::size_t g = 0; g < group.size(); ++g)
          fixing += images[g] == least ? 1 : 0;
        const CanonicalForm<1>::Canonical c = form.canonical(images);
        EXPECT_EQ(c.state, least);
        EXPECT_EQ(c.orbit * fixing, static_cast<int>(group.size()));
        std::vector<std::pair<int, Bits<1>>> next;
        rules.for_each_successor(state, [&](int rule, const Bits<1>& n, unsigned) {
          next.push_back({rule, n});
        });
        for (const auto& [rule, n] : next)
          EXPECT_EQ(form.neighbour(images, rule).state, form(n).state);
        if (next.empty()) break;
        state = next[random() % next.size()].second;
      }
    }
  }
}

/// The score of the full-set engines: the walk over the alive graph (score.cpp), on one word.
double full_set_score(const Structure& s, std::optional<PieceId> first) {
  EXPECT_EQ(StateLayout(s).word_count(), 1);
  const CostEvaluator costs(s, default_facility());
  ScoreOptions options;
  options.terms = {};
  options.dead_ends = false;
  options.first_piece = first;
  return score_candidate(costs, options).score.value();
}

template <int W>
CanonicalEnumeration with_score(const Structure& s, std::optional<PieceId> first,
                                const EnumerationOptions& base = {}) {
  const RuleTables<W> rules(s);
  EnumerationOptions options = base;
  options.first_piece = first;
  CanonicalPasses passes;
  passes.completion_probability = true;
  return enumerate_canonical(rules, enumeration_symmetries(rules, first), options, passes);
}

template <int W>
double canonical_score(const Structure& s, std::optional<PieceId> first, int threads = 1) {
  EnumerationOptions options;
  options.threads = threads;
  const CanonicalEnumeration c = with_score<W>(s, first, options);
  EXPECT_EQ(c.status, RunStatus::Complete);
  return c.completion_probability.value();
}

TEST(CanonicalEnumerate, TheScoreOnCanonicalStatesIsTheFullSetEnginesOne) {
  std::vector<Structure> trusses = shipped_and_generated();
  trusses.push_back(generate::parallelogram(2, 4));  // not assemblable: 0
  int strictly_between = 0;
  for (const Structure& s : trusses) {
    SCOPED_TRACE(s.name());
    const double direct = full_set_score(s, std::nullopt);
    EXPECT_NEAR(canonical_score<1>(s, std::nullopt), direct, 1e-12);
    strictly_between += direct > 0.0 && direct < 1.0;
  }
  EXPECT_GE(strictly_between, 10);
  EXPECT_EQ(canonical_score<1>(generate::parallelogram(2, 4), std::nullopt), 0.0);
}

TEST(CanonicalEnumerate, TheScoreFromEachFirstPieceWiderStatesAndMoreThreads) {
  for (const Structure& s : {generate::hexagon(1), generate::parallelogram(3, 3)}) {
    SCOPED_TRACE(s.name());
    for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
      if (!AssemblyReplay(s).check(p).feasible()) continue;  // not installable first
      SCOPED_TRACE(piece_label(s.piece(p)));
      EXPECT_NEAR(canonical_score<1>(s, p), full_set_score(s, p), 1e-12);
    }
  }
  const Structure hexagon = generate::hexagon(1);
  EXPECT_NEAR(canonical_score<4>(hexagon, std::nullopt), full_set_score(hexagon, std::nullopt),
              1e-12);
  const Structure triangle = generate::triangle(4);
  EXPECT_NEAR(canonical_score<1>(triangle, std::nullopt, 2), full_set_score(triangle, std::nullopt),
              1e-12);
}

TEST(CanonicalEnumerate, AStopInTheReachablePassKeepsTheCountsBeforeItAndItsFinishedLayers) {
  const Structure s = generate::hexagon(1);
  const RuleTables<4> rules(s);
  const DirectCounts d = direct_counts(rules, std::nullopt);
  const int tasks = rules.task_count();
  StopAtPhase stopping("reachable 3/" + std::to_string(tasks));
  CanonicalPasses passes;
  passes.reachable = true;
  const CanonicalEnumeration c = enumerate_canonical(
      rules, enumeration_symmetries(rules, std::nullopt), stopping.options, passes);
  EXPECT_TRUE(stopping.stop.load());
  EXPECT_EQ(c.status, RunStatus::Interrupted);
  EXPECT_EQ(c.stopped_in, "the reachable pass");
  EXPECT_FALSE(c.reachable_counted());
  // The alive pass had finished: its counts stand.
  EXPECT_TRUE(c.alive_counted());
  EXPECT_EQ(c.sequences(), d.sequences);
  // The layers the reachable pass finished (0 to 2), as the direct forward pass counts them.
  ASSERT_EQ(c.forward->layers.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(c.forward->layers[k].states, d.reachable[k].states);
    EXPECT_EQ(c.forward->layers[k].edges, d.reachable[k].edges);
  }
}

TEST(CanonicalEnumerate, AStopInTheScorePassReportsTheBackwardLayersAndNoAliveOne) {
  const Structure s = generate::hexagon(2);
  const int tasks = s.task_count();
  StopAtPhase stopping("score 10/" + std::to_string(tasks));
  const CanonicalEnumeration c = with_score<1>(s, std::nullopt, stopping.options);
  EXPECT_TRUE(stopping.stop.load());
  EXPECT_EQ(c.status, RunStatus::Interrupted);
  EXPECT_EQ(c.stopped_in, "the score pass");
  EXPECT_FALSE(c.completion_probability.has_value());
  EXPECT_EQ(c.completable_states(), 449'703u);
  for (const auto& a : c.alive)
    EXPECT_FALSE(a.has_value());
}

}  // namespace
}  // namespace trussplan
