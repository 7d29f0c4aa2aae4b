// The alive state graph as a Boost.Graph compressed sparse row graph, so that BGL's algorithms
// (topological sort, DAG shortest paths, ...) can cross-check our engines. Vertex ids are the
// AliveGraph ids; each edge carries the index of its AliveGraph edge.
#pragma once

#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <utility>
#include <vector>

#include "trussplan/search/state_graph.hpp"

namespace trussplan {

struct StateEdgeProperty {
  std::size_t alive_edge = 0;  // position in AliveGraph's edge order
};

using StateCsrGraph =
    boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, StateEdgeProperty>;

template <int W>
StateCsrGraph to_boost_graph(const AliveGraph<W>& g) {
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  std::vector<StateEdgeProperty> properties;
  edges.reserve(g.transition_count());
  properties.reserve(g.transition_count());
  std::size_t index = 0;
  for (typename AliveGraph<W>::Id id = 0; id < g.size(); ++id) {
    for (const auto& e : g.out_edges(id)) {
      edges.emplace_back(id, e.target);
      properties.push_back({index++});
    }
  }
  // Edges are produced source-sorted, as the CSR constructor for sorted input requires.
  // GCC 12 reports a false -Warray-bounds inside Boost's CSR construction once it is inlined.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
  StateCsrGraph graph(boost::edges_are_sorted, edges.begin(), edges.end(), properties.begin(),
                      g.size());
#pragma GCC diagnostic pop
  return graph;
}

}  // namespace trussplan
