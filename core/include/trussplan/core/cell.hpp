// Cells, clock hours and lattice geometry of a two-layer tetrahedral truss.
//
// The truss is drawn on a hexagonal grid mapped onto a rectangular array (docs/model.md sections
// 1-2): a cell is an integer pair (i, j) with i + j even; line i runs "down" the drawing (+X), column j "right" (+Y).
// The residue of i modulo 3 says what a cell holds:
//   i = 0 (mod 3): a top node (z = h) and the centre of a tetrahedron-up,
//   i = 2 (mod 3): a bottom node (z = 0) and the centre of a tetrahedron-down,
//   i = 1 (mod 3): the centre of an octahedron or of a peripheral pentahedron.
// Clock hours 2, 4, ..., 12 name both the six nodes of an octahedron and the six approach
// directions; CLOCK[h] is the cell offset of hour h.
#pragma once

#include <array>
#include <compare>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>

namespace trussplan {

/// Mathematical residue: mod(-1, 3) == 2.
constexpr int floor_mod(int value, int modulus) {
  const int r = value % modulus;
  return r < 0 ? r + modulus : r;
}

struct Cell {
  int i = 0;
  int j = 0;

  friend constexpr auto operator<=>(const Cell&, const Cell&) = default;
  constexpr Cell operator+(Cell o) const { return {i + o.i, j + o.j}; }
  constexpr Cell operator-(Cell o) const { return {i - o.i, j - o.j}; }
  constexpr Cell operator-() const { return {-i, -j}; }

  /// True when (i, j) is a cell of the grid at all (i + j even).
  constexpr bool on_grid() const { return floor_mod(i + j, 2) == 0; }
};

std::string to_string(Cell c);  // "(i,j)"
std::ostream& operator<<(std::ostream& os, Cell c);

/// What a grid cell can hold, by the residue of its line index.
enum class CellRole : std::uint8_t { TopNode, BottomNode, Octahedral };

constexpr CellRole role_of(Cell c) {
  switch (floor_mod(c.i, 3)) {
    case 0:
      return CellRole::TopNode;
    case 2:
      return CellRole::BottomNode;
    default:
      return CellRole::Octahedral;
  }
}

enum class Layer : std::uint8_t { Bottom, Top };
const char* to_string(Layer layer);

/// A clock hour 2, 4, ..., 12. Stored as its index 0..5 (12 -> 0, 2 -> 1, ..., 10 -> 5) so that
/// hour arithmetic is index arithmetic modulo 6.
class Hour {
 public:
  constexpr Hour() = default;
  /// From an index 0..5 (12 o'clock is 0).
  static constexpr Hour from_index(int index) { return Hour(floor_mod(index, 6)); }
  /// From a clock value; any even integer is reduced modulo 12 (0 and 12 are the same hour).
  static constexpr Hour from_clock(int clock) { return Hour(floor_mod(clock / 2, 6)); }
  static constexpr bool is_clock_value(int clock) {
    return clock >= 1 && clock <= 12 && clock % 2 == 0;
  }

  constexpr int index() const { return index_; }
  constexpr int clock() const { return index_ == 0 ? 12 : 2 * index_; }
  /// The hour `hours` clock hours later (hours must be even): Hour(10) + 4 == Hour(2).
  constexpr Hour plus(int hours) const { return from_index(index_ + hours / 2); }
  constexpr Hour opposite() const { return plus(6); }
  /// Heading of this direction in degrees, measured from +X toward +Y: 30 * clock mod 360.
  constexpr int heading_degrees() const { return (30 * clock()) % 360; }

  friend constexpr auto operator<=>(const Hour&, const Hour&) = default;

 private:
  constexpr explicit Hour(int index) : index_(static_cast<std::uint8_t>(index)) {}
  std::uint8_t index_ = 0;
};

std::string to_string(Hour h);  // "12", "2", ...

/// All six hours in clock order 12, 2, 4, 6, 8, 10.
constexpr std::array<Hour, 6> kAllHours = {Hour::from_index(0), Hour::from_index(1),
                                           Hour::from_index(2), Hour::from_index(3),
                                           Hour::from_index(4), Hour::from_index(5)};

/// CLOCK[h]: the cell offset of the octahedron node (and direction) at hour h, by hour index.
constexpr std::array<Cell, 6> kClockOffsets = {Cell{2, 0},  Cell{1, 1},   Cell{-1, 1},
                                               Cell{-2, 0}, Cell{-1, -1}, Cell{1, -1}};
constexpr Cell clock_offset(Hour h) {
  return kClockOffsets[static_cast<std::size_t>(h.index())];
}

/// Cell offsets between nodes of the same layer that are one strut apart.
constexpr std::array<Cell, 6> kSameLayerStrutOffsets = {Cell{0, 2},  Cell{0, -2}, Cell{3, 1},
                                                        Cell{3, -1}, Cell{-3, 1}, Cell{-3, -1}};
/// Cell offsets from a top node to the three bottom nodes one diagonal strut away.
constexpr std::array<Cell, 3> kTopToBottomOffsets = {Cell{2, 0}, Cell{-1, 1}, Cell{-1, -1}};

/// Geometry of the lattice: strut length a and layer depth h (regular tetrahedra by default).
struct LatticeGeometry {
  double strut_length = 2.0;
  double depth = 0.0;  // 0 means the regular depth a * sqrt(2/3)

  double effective_depth() const;
  /// Projected position of a cell: X = i*a/(2*sqrt(3)), Y = j*a/2.
  double x_of(Cell c) const;
  double y_of(Cell c) const;
};

}  // namespace trussplan

template <>
struct std::hash<trussplan::Cell> {
  std::size_t operator()(const trussplan::Cell& c) const noexcept {
    return std::hash<std::uint64_t>{}(
        (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.i)) << 32) |
        static_cast<std::uint32_t>(c.j));
  }
};
