#include "trussplan/core/symmetry.hpp"

#include <cmath>
#include <cstdint>
#include <optional>

namespace trussplan {
namespace {

/// One candidate map of the grid about the nodes' centroid, in integer cell arithmetic: with n
/// nodes and S the sum of their cells, a cell c is n c - S from the centroid, scaled by n.
class GridMap {
 public:
  GridMap(const Structure& structure, int rotation_sixths, bool reflects)
      : count_(static_cast<std::int64_t>(structure.nodes().size())),
        rotation_(rotation_sixths),
        reflects_(reflects) {
    for (const Node& n : structure.nodes()) {
      sum_i_ += n.cell.i;
      sum_j_ += n.cell.j;
    }
  }

  /// The image of `c`, or nothing when it falls between cells.
  std::optional<Cell> image(Cell c) const {
    std::int64_t di = count_ * c.i - sum_i_;
    std::int64_t dj = count_ * c.j - sum_j_;
    if (reflects_) dj = -dj;
    // The linear part sends the cell offsets (2,0) and (1,1) (hours 12 and 2) to those of the
    // hours rotation_ and rotation_ + 1 later: twice the image of (di, dj) is
    // (di - dj) * CLOCK[r] + 2 dj * CLOCK[r + 1], in integers.
    const Cell a = kClockOffsets[static_cast<std::size_t>(rotation_)];
    const Cell b = kClockOffsets[static_cast<std::size_t>((rotation_ + 1) % 6)];
    const std::int64_t twice_i = (di - dj) * a.i + 2 * dj * b.i + 2 * sum_i_;
    const std::int64_t twice_j = (di - dj) * a.j + 2 * dj * b.j + 2 * sum_j_;
    if (twice_i % (2 * count_) != 0 || twice_j % (2 * count_) != 0) return std::nullopt;
    return Cell{static_cast<int>(twice_i / (2 * count_)), static_cast<int>(twice_j / (2 * count_))};
  }

 private:
  std::int64_t count_;
  std::int64_t sum_i_ = 0;
  std::int64_t sum_j_ = 0;
  int rotation_;
  bool reflects_;
};

bool fill_nodes(const Structure& s, const GridMap& map, Symmetry& g) {
  for (const Node& n : s.nodes()) {
    const std::optional<Cell> c = map.image(n.cell);
    const NodeId image = c ? s.node_at(*c) : kNone;
    if (image == kNone || s.node(image).layer != n.layer) return false;
    g.node_image.push_back(image);
  }
  return true;
}

bool fill_struts(const Structure& s, Symmetry& g) {
  for (const Strut& strut : s.struts()) {
    const StrutId image = s.strut_between(g.node_image[static_cast<std::size_t>(strut.a)],
                                          g.node_image[static_cast<std::size_t>(strut.b)]);
    if (image == kNone) return false;
    g.strut_image.push_back(image);
  }
  return true;
}

bool fill_units_and_pieces(const Structure& s, const GridMap& map, Symmetry& g) {
  for (const Unit& u : s.units()) {
    const std::optional<Cell> c = map.image(u.cell);
    const UnitId image = c ? s.unit_at(*c) : kNone;
    if (image == kNone || s.unit(image).kind != u.kind) return false;
    if (u.kind == UnitKind::Pentahedron && s.unit(image).apex != g.image(u.apex)) return false;
    g.unit_image.push_back(image);
  }
  for (const Piece& p : s.pieces()) {
    const PieceId image = s.piece_of(g.unit_image[static_cast<std::size_t>(p.unit)],
                                     p.is_tetrahedron() ? Hour{} : g.image(p.apex));
    if (image == kNone || s.piece(image).kind != p.kind) return false;
    g.piece_image.push_back(image);
  }
  return true;
}

/// Whether the centroid of the nodes' projections is the turntable axis.
bool centroid_is_turntable_axis(const Structure& s) {
  double x = 0.0;
  double y = 0.0;
  for (const Node& n : s.nodes()) {
    x += s.geometry().x_of(n.cell);
    y += s.geometry().y_of(n.cell);
  }
  const double count = static_cast<double>(s.nodes().size());
  const double tolerance = 1e-9 * s.geometry().strut_length;
  return std::abs(x / count - s.turntable_origin()[0]) <= tolerance &&
         std::abs(y / count - s.turntable_origin()[1]) <= tolerance;
}

}  // namespace

std::vector<Symmetry> vertical_symmetries(const Structure& structure) {
  std::vector<Symmetry> out;
  const bool axis_at_centroid = centroid_is_turntable_axis(structure);
  for (const bool reflects : {false, true}) {
    for (int rotation = 0; rotation < 6; ++rotation) {
      const GridMap map(structure, rotation, reflects);
      Symmetry g;
      g.rotation_sixths = rotation;
      g.reflects = reflects;
      g.fixes_turntable_axis = axis_at_centroid;
      if (fill_nodes(structure, map, g) && fill_struts(structure, g) &&
          fill_units_and_pieces(structure, map, g)) {
        out.push_back(std::move(g));
      }
    }
  }
  return out;
}

}  // namespace trussplan
