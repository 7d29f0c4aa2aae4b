#include <cstdlib>
#include <set>
#include <string>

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

}  // namespace

Structure hexagon(int rings, LargeFace large) {
  require_size(rings >= 1 && rings <= 60, "hexagon", "the number of rings must be 1 to 60");
  std::set<Cell> cells;
  for (int p = -rings; p <= rings; ++p) {
    for (int q = -rings; q <= rings; ++q) {
      if (std::abs(p) + std::abs(q) + std::abs(p + q) <= 2 * rings) {
        cells.insert(large_face_cell(p, q, large));
      }
    }
  }
  return complete(cells, large,
                  "hexagon-" + std::to_string(rings) + " (" + face_name(large) + " large face)",
                  large_face_cell(0, 0, large));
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
