#include <gtest/gtest.h>

#include <boost/graph/dag_shortest_paths.hpp>
#include <boost/graph/topological_sort.hpp>

#include "brute_force.hpp"
#include "trussplan/core/structure.hpp"
#include "trussplan/search/boost_graph.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/state_graph.hpp"

namespace trussplan {
namespace {

struct Counts {
  std::uint64_t reachable = 0;
  std::uint64_t edges = 0;
  std::uint64_t alive = 0;
  std::string sequences;
};

Counts count_all(const Structure& s, std::optional<PieceId> first = std::nullopt, int threads = 1) {
  return dispatch_word_count(StateLayout(s).word_count(), [&](auto w) {
    constexpr int W = decltype(w)::value;
    const RuleTables<W> rules(s);
    EnumerationOptions options;
    options.threads = threads;
    options.first_piece = first;
    const EnumerationSummary forward = enumerate_forward(rules, options);
    EXPECT_EQ(forward.status, RunStatus::Complete);
    const LayeredStates<W> backward = enumerate_backward(rules, options);
    const AliveGraph<W> alive = AliveGraph<W>::build(rules, backward, first);
    return Counts{forward.total_states(), forward.total_edges(), alive.size(),
                  alive.count_sequences().str()};
  });
}

// The worked numbers of docs/model.md section 9 (the table names this test).
TEST(Enumerate, OneRingHexagonReferenceNumbers) {
  const Counts c = count_all(generate::hexagon(1));
  EXPECT_EQ(c.reachable, 45u);
  EXPECT_EQ(c.alive, 41u);
  EXPECT_EQ(c.reachable - c.alive, 4u);
  EXPECT_EQ(c.sequences, "120");
}

// The worked numbers of docs/model.md section 9 (the table names this test).
TEST(Enumerate, RhombusReferenceNumbers) {
  const Counts c = count_all(generate::parallelogram(3, 3));
  EXPECT_EQ(c.reachable, 112u);
  EXPECT_EQ(c.alive, 105u);
  EXPECT_EQ(c.reachable - c.alive, 7u);
  EXPECT_EQ(c.sequences, "4040");
}

std::vector<Structure> small_structures() {
  std::vector<Structure> out;
  for (LargeFace face : {LargeFace::Top, LargeFace::Bottom}) {
    out.push_back(generate::hexagon(1, face));
    out.push_back(generate::parallelogram(3, 3, face));
    out.push_back(generate::parallelogram(2, 4, face));
    out.push_back(generate::parallelogram(4, 2, face));
    out.push_back(generate::parallelogram(2, 3, face));
    out.push_back(generate::triangle(3, face));
    out.push_back(generate::triangle(4, face));
  }
  return out;
}

TEST(Enumerate, AgreesWithIndependentBruteForce) {
  for (const Structure& s : small_structures()) {
    SCOPED_TRACE(s.name());
    oracle::BruteForce brute(s);
    const oracle::Totals expected = brute.run();
    const Counts c = count_all(s);
    EXPECT_EQ(c.reachable, expected.reachable.size());
    EXPECT_EQ(c.alive, expected.alive.size());
    EXPECT_EQ(c.edges, expected.edges);
    EXPECT_EQ(c.sequences, std::to_string(expected.sequences));
  }
}

template <int W>
Counts count_with_words(const Structure& s) {
  const RuleTables<W> rules(s);
  const EnumerationSummary forward = enumerate_forward(rules, EnumerationOptions{});
  const auto alive = AliveGraph<W>::build(rules, enumerate_backward(rules, EnumerationOptions{}));
  return Counts{forward.total_states(), forward.total_edges(), alive.size(),
                alive.count_sequences().str()};
}

TEST(Enumerate, WideStatesGiveTheSameCountsAsOneWord) {
  // Two words take the generic unit-walk path instead of the one-word vector kernel.
  for (const Structure& s : small_structures()) {
    SCOPED_TRACE(s.name());
    const Counts one = count_with_words<1>(s);
    const Counts two = count_with_words<2>(s);
    EXPECT_EQ(one.reachable, two.reachable);
    EXPECT_EQ(one.edges, two.edges);
    EXPECT_EQ(one.alive, two.alive);
    EXPECT_EQ(one.sequences, two.sequences);
  }
}

TEST(Enumerate, FirstPieceAgreesWithBruteForce) {
  const Structure s = generate::parallelogram(3, 3);
  for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
    SCOPED_TRACE(piece_label(s.piece(p)));
    oracle::BruteForce brute(s);
    const oracle::Totals expected = brute.run(p);
    const Counts c = count_all(s, p);
    EXPECT_EQ(c.reachable, expected.reachable.size());
    EXPECT_EQ(c.alive, expected.alive.size());
    EXPECT_EQ(c.sequences, std::to_string(expected.sequences));
  }
}

TEST(Enumerate, LoneTetrahedronFirstIsADeadEnd) {
  const Structure s = generate::hexagon(1);
  for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
    if (!s.piece(p).is_tetrahedron()) continue;
    EXPECT_EQ(count_all(s, p).sequences, "0") << piece_label(s.piece(p));
  }
}

/// The hexagons are symmetric under the mirror j -> -j, which maps hour h to 12 - h.
PieceId mirrored(const Structure& s, const Piece& p) {
  const UnitId u = s.unit_at(Cell{p.cell.i, -p.cell.j});
  if (u == kNone) return kNone;
  return s.piece_of(u, Hour::from_clock(12 - p.apex.clock()));
}

TEST(Enumerate, MirrorSymmetricFirstPiecesGiveEqualCounts) {
  const Structure s = generate::hexagon(1);
  int pairs = 0;
  for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
    const PieceId q = mirrored(s, s.piece(p));
    ASSERT_NE(q, kNone);
    if (q == p) continue;
    const Counts a = count_all(s, p);
    const Counts b = count_all(s, q);
    EXPECT_EQ(a.reachable, b.reachable);
    EXPECT_EQ(a.edges, b.edges);
    EXPECT_EQ(a.alive, b.alive);
    EXPECT_EQ(a.sequences, b.sequences);
    ++pairs;
  }
  EXPECT_GT(pairs, 0);
}

TEST(Enumerate, MirrorSymmetryOnTheNasaTruss) {
  const Structure s = generate::hexagon(2);
  const RuleTables<1> rules(s);
  const LayeredStates<1> backward = enumerate_backward(rules, EnumerationOptions{});
  int pairs = 0;
  for (const Piece& p : s.pieces()) {
    if (p.kind != PieceKind::HalfOctahedron || p.cell.j <= 0 || pairs == 2) continue;
    const PieceId q = mirrored(s, p);
    const PieceId pid = s.piece_of(p.unit, p.apex);
    const auto a = AliveGraph<1>::build(rules, backward, pid);
    const auto b = AliveGraph<1>::build(rules, backward, q);
    EXPECT_EQ(a.size(), b.size());
    EXPECT_EQ(a.count_sequences(), b.count_sequences());
    ++pairs;
  }
  EXPECT_EQ(pairs, 2);
}

TEST(Enumerate, ThreadCountDoesNotChangeCounts) {
  const Structure s = generate::triangle(4);
  const Counts one = count_all(s, std::nullopt, 1);
  const Counts two = count_all(s, std::nullopt, 2);
  EXPECT_EQ(one.reachable, two.reachable);
  EXPECT_EQ(one.edges, two.edges);
  EXPECT_EQ(one.alive, two.alive);
  EXPECT_EQ(one.sequences, two.sequences);
}

TEST(Enumerate, BackwardLayersAreDeterministicAcrossThreads) {
  const Structure s = generate::hexagon(2);
  const RuleTables<1> rules(s);
  EnumerationOptions one;
  EnumerationOptions two;
  two.threads = 2;
  const auto a = enumerate_backward(rules, one);
  const auto b = enumerate_backward(rules, two);
  EXPECT_EQ(a.layers, b.layers);
}

TEST(Enumerate, MemoryBudgetStopsCleanlyWithTheLayersDone) {
  const Structure s = generate::hexagon(2);
  const RuleTables<1> rules(s);
  EnumerationOptions options;
  options.budget.max_memory_bytes = 8u << 20;
  const EnumerationSummary summary = enumerate_forward(rules, options);
  EXPECT_EQ(summary.status, RunStatus::OutOfMemory);
  EXPECT_GT(summary.layers.size(), 5u);
  EXPECT_LT(summary.layers.size(), 38u);
}

TEST(Enumerate, NasaTrussSequenceCountPassesTwoToTheSixtyFour) {
  const Structure s = generate::hexagon(2);
  const RuleTables<1> rules(s);
  const auto backward = enumerate_backward(rules, EnumerationOptions{});
  const auto alive = AliveGraph<1>::build(rules, backward);
  EXPECT_TRUE(alive.feasible());
  EXPECT_GT(alive.count_sequences(), boost::multiprecision::cpp_int(1) << 64);
}

TEST(BoostGraph, TopologicalOrderAndDagShortestPathsAgreeWithLayers) {
  const Structure s = generate::parallelogram(3, 4);
  const RuleTables<1> rules(s);
  const auto backward = enumerate_backward(rules, EnumerationOptions{});
  const auto alive = AliveGraph<1>::build(rules, backward);
  const StateCsrGraph g = to_boost_graph(alive);
  ASSERT_EQ(boost::num_vertices(g), alive.size());
  ASSERT_EQ(boost::num_edges(g), alive.transition_count());

  std::vector<std::size_t> order;
  boost::topological_sort(g, std::back_inserter(order));  // reverse topological order
  std::vector<std::size_t> position(order.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    position[order[k]] = order.size() - 1 - k;
  for (auto e : boost::make_iterator_range(boost::edges(g))) {
    EXPECT_LT(position[boost::source(e, g)], position[boost::target(e, g)]);
  }

  // Every edge is one task, so the shortest path length from the empty state is the layer.
  std::vector<int> distance(alive.size());
  auto unit_weight = boost::make_static_property_map<StateCsrGraph::edge_descriptor>(1);
  boost::dag_shortest_paths(g, alive.source(),
                            boost::weight_map(unit_weight).distance_map(distance.data()));
  for (std::size_t id = 0; id < alive.size(); ++id) {
    EXPECT_EQ(distance[id], alive.layer_of(static_cast<AliveGraph<1>::Id>(id)));
  }
}

}  // namespace
}  // namespace trussplan
