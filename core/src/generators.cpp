#include <algorithm>
#include <cstdlib>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "trussplan/core/structure.hpp"

namespace trussplan::generate {
namespace {

/// Cell of the large-face node with lattice coordinates (p, q) along (3,1) and (0,2).
Cell large_face_cell(int p, int q, LargeFace large) {
  const Cell top{3 * p, p + 2 * q};
  return large == LargeFace::Top ? top : top + Cell{2, 0};
}

/// Completes a large-face node set with every small-face node whose three diagonal neighbours
/// are present, then keeps what belongs to units.
Structure complete(const std::set<Cell>& large_cells, LargeFace large, std::string name,
                   std::optional<Cell> origin) {
  std::vector<Node> nodes;
  const Layer large_layer = large == LargeFace::Top ? Layer::Top : Layer::Bottom;
  const Layer small_layer = large == LargeFace::Top ? Layer::Bottom : Layer::Top;
  for (Cell c : large_cells)
    nodes.push_back({c, large_layer});
  // A small-face node sits at the large-face node + (or -) each top-to-bottom offset.
  const int sign = large == LargeFace::Top ? 1 : -1;
  std::set<Cell> small_cells;
  for (Cell c : large_cells) {
    for (Cell d : kTopToBottomOffsets)
      small_cells.insert(c + Cell{sign * d.i, sign * d.j});
  }
  for (Cell s : small_cells) {
    bool all = true;
    for (Cell d : kTopToBottomOffsets)
      all = all && large_cells.count(s - Cell{sign * d.i, sign * d.j});
    if (all) nodes.push_back({s, small_layer});
  }
  StructureOptions options;
  options.name = std::move(name);
  options.drop_unused = true;
  if (origin) {
    LatticeGeometry g;
    options.turntable_origin = std::array<double, 2>{g.x_of(*origin), g.y_of(*origin)};
    options.turntable_origin_cell = origin;
  }
  return Structure::build(std::move(nodes), std::move(options));
}

const char* face_name(LargeFace large) {
  return large == LargeFace::Top ? "top" : "bottom";
}

void require_size(bool ok, const std::string& item, const std::string& problem) {
  if (!ok) throw ModelError(item, problem);
}

/// The large-face cells of a hexagon of `rings` rings.
std::set<Cell> hexagon_cells(int rings, LargeFace large) {
  std::set<Cell> cells;
  for (int p = -rings; p <= rings; ++p) {
    for (int q = -rings; q <= rings; ++q) {
      if (std::abs(p) + std::abs(q) + std::abs(p + q) <= 2 * rings) {
        cells.insert(large_face_cell(p, q, large));
      }
    }
  }
  return cells;
}

/// A uniform index below `n` from `rng`, the same on every platform (std::uniform_int_distribution
/// is not specified exactly, std::mt19937_64 is): rejection sampling on the raw 64-bit draws.
std::size_t uniform_below(std::mt19937_64& rng, std::size_t n) {
  const std::uint64_t bound = static_cast<std::uint64_t>(n);
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % bound;
  std::uint64_t draw = rng();
  while (draw >= limit)
    draw = rng();
  return static_cast<std::size_t>(draw % bound);
}

}  // namespace

Structure hexagon(int rings, LargeFace large) {
  require_size(rings >= 1 && rings <= 60, "hexagon", "the number of rings must be 1 to 60");
  return complete(hexagon_cells(rings, large), large,
                  "hexagon-" + std::to_string(rings) + " (" + face_name(large) + " large face)",
                  large_face_cell(0, 0, large));
}

Structure trimmed_hexagon(int rings, int trimmed_corners, LargeFace large) {
  require_size(rings >= 1 && rings <= 60, "trimmed hexagon", "the number of rings must be 1 to 60");
  require_size(trimmed_corners >= 0 && trimmed_corners <= 6, "trimmed hexagon",
               "the number of trimmed corners must be 0 to 6");
  std::set<Cell> cells = hexagon_cells(rings, large);
  const int corners[6][2] = {{rings, 0},  {0, rings},  {-rings, rings},
                             {-rings, 0}, {0, -rings}, {rings, -rings}};
  for (int k = 0; k < trimmed_corners; ++k)
    cells.erase(large_face_cell(corners[k][0], corners[k][1], large));
  return complete(cells, large,
                  "hexagon-" + std::to_string(rings) + " trimmed " +
                      std::to_string(trimmed_corners) + " (" + face_name(large) + " large face)",
                  large_face_cell(0, 0, large));
}

Structure random_hexagon_subset(int rings, int units, std::uint64_t seed, LargeFace large) {
  require_size(rings >= 1 && rings <= 20, "random hexagon subset",
               "the number of rings must be 1 to 20");
  const Structure whole = hexagon(rings, large);
  const int available = static_cast<int>(whole.units().size());
  require_size(units >= 1 && units <= available, "random hexagon subset",
               "the number of units must be 1 to " + std::to_string(available) + " for " +
                   std::to_string(rings) + " rings");
  // Face-sharing neighbours of every unit (the relation is symmetric: record both ends).
  std::vector<std::vector<UnitId>> neighbours(whole.units().size());
  for (std::size_t u = 0; u < whole.units().size(); ++u) {
    if (!whole.units()[u].is_tetrahedron()) continue;
    for (const Structure::FaceNeighbour& f : whole.face_neighbours(static_cast<UnitId>(u))) {
      neighbours[u].push_back(f.unit);
      neighbours[static_cast<std::size_t>(f.unit)].push_back(static_cast<UnitId>(u));
    }
  }
  for (auto& list : neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  std::mt19937_64 rng(seed);
  std::vector<char> chosen(whole.units().size(), 0);
  std::vector<UnitId> frontier;  // sorted, so that a draw depends on the seed alone
  auto choose = [&](UnitId u) {
    chosen[static_cast<std::size_t>(u)] = 1;
    frontier.erase(std::remove(frontier.begin(), frontier.end(), u), frontier.end());
    for (UnitId n : neighbours[static_cast<std::size_t>(u)]) {
      if (!chosen[static_cast<std::size_t>(n)] &&
          std::find(frontier.begin(), frontier.end(), n) == frontier.end()) {
        frontier.insert(std::lower_bound(frontier.begin(), frontier.end(), n), n);
      }
    }
  };
  choose(static_cast<UnitId>(uniform_below(rng, whole.units().size())));
  for (int k = 1; k < units; ++k) {
    // The hexagon's face graph is connected, so the frontier is empty only once all are chosen.
    if (frontier.empty()) throw std::logic_error("random_hexagon_subset: face graph disconnected");
    choose(frontier[uniform_below(rng, frontier.size())]);
  }
  std::set<Cell> node_cells;
  std::set<std::pair<Cell, Cell>> strut_cells;
  for (std::size_t u = 0; u < whole.units().size(); ++u) {
    if (!chosen[u]) continue;
    for (NodeId n : whole.units()[u].nodes)
      node_cells.insert(whole.node(n).cell);
    for (StrutId id : whole.units()[u].struts)
      strut_cells.emplace(whole.node(whole.strut(id).a).cell, whole.node(whole.strut(id).b).cell);
  }
  std::vector<Node> nodes;
  for (Cell c : node_cells)
    nodes.push_back(whole.node(whole.node_at(c)));
  StructureOptions options;
  options.name = "hexagon-" + std::to_string(rings) + " subset of " + std::to_string(units) +
                 " units, seed " + std::to_string(seed) + " (" + face_name(large) + " large face)";
  options.struts = std::vector<std::pair<Cell, Cell>>(strut_cells.begin(), strut_cells.end());
  const Cell origin = large_face_cell(0, 0, large);
  const LatticeGeometry g;
  options.turntable_origin = std::array<double, 2>{g.x_of(origin), g.y_of(origin)};
  options.turntable_origin_cell = origin;
  return Structure::build(std::move(nodes), std::move(options));
}

Structure parallelogram(int width, int length, LargeFace large) {
  require_size(width >= 2 && width <= 200 && length >= 2 && length <= 200, "parallelogram",
               "width and length must be 2 to 200 nodes");
  std::set<Cell> cells;
  for (int p = 0; p < width; ++p) {
    for (int q = 0; q < length; ++q)
      cells.insert(large_face_cell(p, q, large));
  }
  return complete(cells, large,
                  "parallelogram-" + std::to_string(width) + "x" + std::to_string(length) + " (" +
                      face_name(large) + " large face)",
                  std::nullopt);
}

Structure triangle(int side, LargeFace large) {
  require_size(side >= 2 && side <= 200, "triangle", "the side must be 2 to 200 nodes");
  std::set<Cell> cells;
  // Oriented so that its corner triangles are tetrahedra: side 2 is one tetrahedron.
  for (int p = 0; p < side; ++p) {
    if (large == LargeFace::Top) {
      for (int q = -p; q <= 0; ++q)
        cells.insert(large_face_cell(p, q, large));
    } else {
      for (int q = 0; p + q < side; ++q)
        cells.insert(large_face_cell(p, q, large));
    }
  }
  return complete(cells, large,
                  "triangle-" + std::to_string(side) + " (" + face_name(large) + " large face)",
                  std::nullopt);
}

}  // namespace trussplan::generate
