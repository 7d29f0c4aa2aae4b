// The immutable truss model handed to every engine.
//
// A Structure is built once from a set of nodes (and optionally an explicit subset of the struts
// the nodes allow) and then never changes. Units (tetrahedra, octahedra, peripheral pentahedra)
// are always derived from the nodes and struts, following docs/model.md sections 1-3; they
// are never read from input. Pieces are what one assembly task installs: a tetrahedron, a
// peripheral pentahedron, or one half P_m of an octahedron (six per octahedron, two of which
// build it).
#pragma once

#include <cstdint>
#include <numeric>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "trussplan/core/cell.hpp"

namespace trussplan {

using NodeId = std::int32_t;
using StrutId = std::int32_t;
using UnitId = std::int32_t;
using PieceId = std::int32_t;
inline constexpr std::int32_t kNone = -1;

/// A problem with the model itself, naming the offending item ("node (1,0)") and the problem.
/// Readers add the file name; the model never sees files.
class ModelError : public std::runtime_error {
 public:
  ModelError(std::string item, std::string problem);
  const std::string& item() const { return item_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string item_;
  std::string problem_;
};

struct Node {
  Cell cell;
  Layer layer = Layer::Top;

  friend auto operator<=>(const Node&, const Node&) = default;
};
std::string to_string(const Node& n);  // "top (0,0)"

/// A strut between two nodes; `a < b` always.
struct Strut {
  NodeId a = kNone;
  NodeId b = kNone;

  friend auto operator<=>(const Strut&, const Strut&) = default;
};

enum class UnitKind : std::uint8_t { TetrahedronUp, TetrahedronDown, Octahedron, Pentahedron };
const char* to_string(UnitKind kind);

struct Unit {
  UnitKind kind = UnitKind::TetrahedronUp;
  Cell cell;
  /// For a peripheral pentahedron P_m, the apex hour m (the missing node is at hour m+6).
  Hour apex;
  std::vector<NodeId> nodes;    // sorted
  std::vector<StrutId> struts;  // sorted

  bool is_tetrahedron() const {
    return kind == UnitKind::TetrahedronUp || kind == UnitKind::TetrahedronDown;
  }
  /// Octahedra and peripheral pentahedra live in octahedral cells and have lateral faces by hour.
  bool is_octahedral() const { return !is_tetrahedron(); }
};
std::string unit_label(const Unit& u);  // "T^(0,0)", "Tv(2,0)", "O(1,1)", "P8(1,1)"

enum class PieceKind : std::uint8_t {
  TetrahedronUp,
  TetrahedronDown,
  PeripheralPentahedron,
  HalfOctahedron
};

/// One installable piece: a task installs exactly one piece.
struct Piece {
  PieceKind kind = PieceKind::TetrahedronUp;
  UnitId unit = kNone;
  Cell cell;
  /// Apex hour m of a pentahedron or half P_m; unused for tetrahedra.
  Hour apex;
  std::vector<NodeId> nodes;    // sorted
  std::vector<StrutId> struts;  // sorted

  bool is_tetrahedron() const {
    return kind == PieceKind::TetrahedronUp || kind == PieceKind::TetrahedronDown;
  }
  /// P_m pieces (halves and peripheral pentahedra) can only be approached from hour m+6.
  bool is_pentahedral() const { return !is_tetrahedron(); }
};
/// "T^(0,0)", "Tv(2,0)", "P8(1,1)" (peripheral or half alike: the cell tells which).
std::string piece_label(const Piece& p);

enum class LargeFace : std::uint8_t { Top, Bottom };

/// The optional inputs of a structure besides its nodes.
struct StructureOptions {
  std::string name;
  std::string notes;
  LatticeGeometry geometry;
  /// Explicit subset of struts, as pairs of node cells; empty optional = every lattice strut.
  std::optional<std::vector<std::pair<Cell, Cell>>> struts;
  /// Turntable axis in the truss plane (metres, X and Y); empty = centroid of node projections.
  std::optional<std::array<double, 2>> turntable_origin;
  /// The cell the origin was given as, when it was given as a cell (kept for lossless output).
  std::optional<Cell> turntable_origin_cell;
  /// Drop nodes and struts that belong to no unit instead of rejecting them (for generators).
  bool drop_unused = false;
};

class Structure {
 public:
  /// Builds and validates. Throws ModelError naming the first offending item: a node off the
  /// lattice or in the wrong layer, a duplicate node or strut, a strut that is not one strut
  /// length or that names an absent node, a node or strut in no unit, a disconnected structure.
  static Structure build(std::vector<Node> nodes, StructureOptions options = {});

  const std::string& name() const { return name_; }
  const std::string& notes() const { return notes_; }
  const LatticeGeometry& geometry() const { return geometry_; }

  std::span<const Node> nodes() const { return nodes_; }
  std::span<const Strut> struts() const { return struts_; }
  std::span<const Unit> units() const { return units_; }
  std::span<const Piece> pieces() const { return pieces_; }
  const Node& node(NodeId id) const { return nodes_[static_cast<std::size_t>(id)]; }
  const Strut& strut(StrutId id) const { return struts_[static_cast<std::size_t>(id)]; }
  const Unit& unit(UnitId id) const { return units_[static_cast<std::size_t>(id)]; }
  const Piece& piece(PieceId id) const { return pieces_[static_cast<std::size_t>(id)]; }
  /// Every strut's id, 0 to struts().size() - 1: the whole truss as a list of installed struts.
  std::vector<StrutId> strut_ids() const {
    std::vector<StrutId> ids(struts_.size());
    std::iota(ids.begin(), ids.end(), StrutId{0});
    return ids;
  }

  /// True when the struts are exactly the lattice struts between the nodes (no explicit subset).
  bool has_all_lattice_struts() const { return all_lattice_struts_; }

  NodeId node_at(Cell c) const;                     // kNone when absent
  UnitId unit_at(Cell c) const;                     // kNone when absent
  StrutId strut_between(NodeId a, NodeId b) const;  // kNone when absent
  /// The piece of `unit` with apex `apex` (tetrahedra: apex ignored); kNone when absent.
  PieceId piece_of(UnitId unit, Hour apex = {}) const;
  /// The pieces of the complete truss in an order that installs them as a state (every
  /// tetrahedron, pentahedron and first half P12 of an octahedron, then the second halves P6).
  std::vector<PieceId> complete_piece_list() const;

  /// For an octahedral unit: the tetrahedron across its lateral face at `hour`, if present
  /// (the one centred at cell + CLOCK[hour]). kNone for tetrahedra or when absent.
  UnitId tetrahedron_at_hour(UnitId octahedral_unit, Hour hour) const;
  /// For a tetrahedron: the octahedral units across its lateral faces, with the tetrahedron's hour
  /// as seen from each (0-3 entries).
  struct FaceNeighbour {
    UnitId unit;
    Hour hour;
  };
  std::span<const FaceNeighbour> face_neighbours(UnitId tetrahedron) const;

  /// Number of tasks of a complete assembly: one per tetrahedron and pentahedron, two per
  /// octahedron.
  int task_count() const;
  int count_units(UnitKind kind) const;

  /// Turntable axis (X, Y) in metres in the truss plane.
  std::array<double, 2> turntable_origin() const { return origin_; }
  const std::optional<Cell>& turntable_origin_cell() const { return origin_cell_; }
  bool turntable_origin_given() const { return origin_given_; }
  std::array<double, 3> position(NodeId id) const;

  /// Re-derives everything from nodes and struts and compares; throws std::logic_error on the
  /// first mismatch. Tests call it on every generated shape.
  void check_invariants() const;

 private:
  Structure() = default;

  std::string name_;
  std::string notes_;
  LatticeGeometry geometry_;
  std::vector<Node> nodes_;
  std::vector<Strut> struts_;
  std::vector<Unit> units_;
  std::vector<Piece> pieces_;
  bool all_lattice_struts_ = true;
  std::array<double, 2> origin_{0.0, 0.0};
  std::optional<Cell> origin_cell_;
  bool origin_given_ = false;

  std::unordered_map<Cell, NodeId> node_by_cell_;
  std::unordered_map<Cell, UnitId> unit_by_cell_;
  std::unordered_map<std::uint64_t, StrutId> strut_by_nodes_;
  std::vector<std::array<UnitId, 6>> tetrahedron_by_hour_;   // per unit
  std::vector<std::vector<FaceNeighbour>> face_neighbours_;  // per unit
  std::vector<std::array<PieceId, 6>> pieces_by_unit_;       // per unit, by apex hour index
};

/// Generated shapes. Each builds its large face on `large` (top by default), puts a node of the
/// other layer wherever all three of its diagonal neighbours exist, and keeps only the nodes and
/// struts that belong to some unit. Throws ModelError for sizes that give no structure.
namespace generate {
/// Large-face nodes within `rings` strut steps of the centre node; origin at the centre node.
Structure hexagon(int rings, LargeFace large = LargeFace::Top);
/// A rhombus of `width` x `length` large-face nodes along the lattice axes (0,2) and (3,1).
Structure parallelogram(int width, int length, LargeFace large = LargeFace::Top);
/// An equilateral triangle with `side` large-face nodes along each edge.
Structure triangle(int side, LargeFace large = LargeFace::Top);
/// hexagon(rings) without the large-face nodes at `trimmed_corners` (0 to 6) of its six corners,
/// taken in the order (rings,0), (0,rings), (-rings,rings), (-rings,0), (0,-rings), (rings,-rings)
/// of the lattice coordinates along (3,1) and (0,2): the first `trimmed_corners` corners of that
/// cyclic order, so that trimmed corners are adjacent. The units that needed a trimmed node go
/// with it (so does a small-face node left without its three neighbours); origin at the centre
/// node as for hexagon().
Structure trimmed_hexagon(int rings, int trimmed_corners, LargeFace large = LargeFace::Top);
/// A random connected subset of `units` of hexagon(rings)'s units, drawn with std::mt19937_64
/// seeded with `seed` (the same arguments give the same structure on every platform). Two units
/// are connected when they share a lateral face (a tetrahedron and an octahedron or pentahedron
/// across it). The subset grows from a uniformly drawn unit by adding, `units` - 1 times, a
/// uniformly drawn unit among those that share a face with the subset and are not in it. The
/// structure is the nodes and struts of the chosen units; Structure::build derives its units
/// again, which gives the chosen ones and any unit whose nodes and struts all lie in them (an
/// octahedron whose six tetrahedra were chosen, for example). Origin at the hexagon's centre.
Structure random_hexagon_subset(int rings, int units, std::uint64_t seed,
                                LargeFace large = LargeFace::Top);
}  // namespace generate

}  // namespace trussplan
